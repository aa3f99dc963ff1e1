// The side-scan waterfall, one layout for the three that draw it: the run output
// (output/sensor_log: NAME_waterfall.png), the dataset writer (dataset/waterfall_image:
// NAME_waterfall.png, NAME_mask.png, NAME_db.npy) and the browser console's live rows
// (ui/console_model).
//
// Layout: one row per ping, time running down (top row = first ping). A row of 2 x n
// pixels holds the port channel reversed (its far range at column 0, its sample next to
// the track at column n - 1), then the starboard channel in order (next to the track at
// column n, its far range at column 2n - 1): port on the left and starboard on the right
// as seen facing along the track, nadir in the middle.
//
// Grey levels differ by purpose; each is kept exactly as its files and pages always were:
//   DbGreyScale, a fixed dB range: q = round(clamp(t, 0, 1) x top), halves away from
//     zero, NaN -> 0, top = 255 (8-bit) or 65535 (16-bit), where t is spelt
//       kDivide:          (db - min_db) / span_db         (run output, 8-bit)
//       kTimesReciprocal: (db - min_db) x (1 / span_db)   (datasets, 8- or 16-bit);
//     the two spellings differ in the last bit for some exact levels (-14 dB of -60..0 dB
//     is grey 196 divided, 195 times the reciprocal), so each output keeps its own;
//   LiveWaterfallRows, the console's: see there.
// Thread safety: plain data; one writer per object.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics_client/output/image_codec.h"

namespace bathyray {

// Fills a row of 2 x n pixels (n = row.size() / 2) in the layout above: port_at(k) and
// starboard_at(k) give the pixels of sample (or bin) k, k = 0 next to the track.
template <typename Pixel, typename PortAt, typename StarboardAt>
void FillWaterfallRow(std::span<Pixel> row, PortAt port_at, StarboardAt starboard_at) {
  const size_t n = row.size() / 2;
  for (size_t k = 0; k < n; ++k) {
    row[n - 1 - k] = port_at(k);
    row[n + k] = starboard_at(k);
  }
}

class DbGreyScale {
 public:
  enum class Fraction { kDivide, kTimesReciprocal };

  // Throws std::invalid_argument unless bits is 8 or 16, min_db is finite and span_db is
  // finite and > 0.
  DbGreyScale(double min_db, double span_db, int bits, Fraction fraction);

  uint16_t operator()(float db) const;
  int bits() const { return top_ == 255.0 ? 8 : 16; }

 private:
  double min_db_;
  double span_db_;
  double inv_span_db_;
  double top_;
  Fraction fraction_;
};

// A waterfall image of one pixel type (grey levels, object ids, dB), a row appended per
// ping; rows() x width() pixels, row-major.
template <typename Pixel>
class WaterfallImage {
 public:
  // Throws std::invalid_argument unless 1 <= samples_per_channel < 2^30 (the width fits
  // an int).
  explicit WaterfallImage(uint32_t samples_per_channel) : samples_(samples_per_channel) {
    if (samples_ == 0 || samples_ > (uint32_t{1} << 30) - 1) {
      throw std::invalid_argument("waterfall samples_per_channel: " + std::to_string(samples_) +
                                  " (1..2^30)");
    }
  }

  // Appends the ping's row: to_pixel of each sample, index 0 nearest the track. Throws
  // std::invalid_argument unless both channels hold samples_per_channel() values.
  template <typename Level, typename ToPixel>
  void AddPing(std::span<const Level> port, std::span<const Level> starboard, ToPixel to_pixel) {
    if (port.size() != samples_ || starboard.size() != samples_) {
      throw std::invalid_argument("waterfall ping " + std::to_string(rows_) + ": port " +
                                  std::to_string(port.size()) + " and starboard " +
                                  std::to_string(starboard.size()) +
                                  " samples, samples_per_channel " + std::to_string(samples_));
    }
    const size_t start = pixels_.size();
    pixels_.resize(start + width());
    FillWaterfallRow(std::span<Pixel>(pixels_.data() + start, width()),
                     [&](size_t k) { return static_cast<Pixel>(to_pixel(port[k])); },
                     [&](size_t k) { return static_cast<Pixel>(to_pixel(starboard[k])); });
    ++rows_;
  }
  void AddPing(std::span<const Pixel> port, std::span<const Pixel> starboard) {
    AddPing(port, starboard, [](Pixel p) { return p; });
  }
  // Appends a row of zeros (a failed ping).
  void AddBlankRow() {
    pixels_.resize(pixels_.size() + width(), Pixel{});
    ++rows_;
  }

  uint32_t samples_per_channel() const { return samples_; }
  uint32_t rows() const { return rows_; }
  uint32_t width() const { return 2 * samples_; }
  const std::vector<Pixel>& pixels() const { return pixels_; }
  // The image for image_codec (grey 8- or 16-bit images only).
  ImageView View() const {
    static_assert(sizeof(Pixel) <= 2, "only grey images are encoded");
    return {pixels_.data(), width(), rows_,
            sizeof(Pixel) == 1 ? PixelFormat::kGray8 : PixelFormat::kGray16};
  }

 private:
  uint32_t samples_;
  uint32_t rows_ = 0;
  std::vector<Pixel> pixels_;
};

// The browser console's rows, one per ping as it arrives: each channel max-pooled to
// bins = min(samples, max_bins) bins (bin k of a channel of n samples covers samples
// [k n / bins, max(k n / bins + 1, (k + 1) n / bins)), integer division; its finite levels
// only), grey = SaturateToU8(255 (level - lo_db) / span_db) with span_db = max(1, hi_db -
// lo_db), 0 for a bin without a finite level. lo_db and hi_db follow the pings: the 5th
// and 99.5th percentiles of a ping's finite levels (both channels), taken as they are at
// the first ping with any and smoothed by 0.1 per ping after it.
class LiveWaterfallRows {
 public:
  // The ping's row of 2 x bins grey levels, valid until the next call; empty for a ping
  // without samples. samples = the longer channel's size; max_bins >= 1.
  std::span<const uint8_t> AddPing(std::span<const float> port_db,
                                   std::span<const float> starboard_db, int max_bins);

 private:
  double lo_db_ = -1.0;
  double hi_db_ = -1.0;
  bool have_range_ = false;
  std::vector<float> scratch_;
  std::vector<uint8_t> row_;
};

}  // namespace bathyray
