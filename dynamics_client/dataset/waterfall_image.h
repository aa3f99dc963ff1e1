// Image layouts of sonar data for datasets.
//
// Side-scan waterfall: the layout of output/side_scan_waterfall.h, one row per ping, top
// row = first ping. Columns: the port samples reversed (port sample samples-1, the far
// range, at column 0; port sample 0, next to the track, at column samples-1), then the
// starboard samples in order (starboard sample 0 at column samples, far range at column
// 2 x samples - 1). Width = 2 x samples: port on the left and starboard on the right as
// seen facing along the track (with time running down the page the image is the mirror
// image of a top-down chart).
// Each pixel carries the echo level in dB and the object id of the hit (uint16: 0 seabed,
// 65535 open water, see mask_instances.h).
//
// Grey levels are linear in dB: q = round(clamp((db - min_db) x (1 / (max_db - min_db)),
// 0, 1) x (2^bits - 1)), NaN -> 0 (DbGreyScale, kTimesReciprocal). PNGs are written with
// zlib level 6 and the default strategy (output/image_codec.h: the bytes OpenCV wrote
// with IMWRITE_PNG_COMPRESSION 6, IMWRITE_PNG_STRATEGY_DEFAULT): same input, same bytes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dynamics_client/output/side_scan_waterfall.h"

namespace bathyray {

// The grey level of db in an 8- or 16-bit image (formula above). Throws
// std::invalid_argument unless bits is 8 or 16 and min_db < max_db are finite.
uint16_t QuantiseDb(float db, double min_db, double max_db, int bits);

class WaterfallBuilder {
 public:
  // Throws std::invalid_argument if samples_per_channel is 0.
  explicit WaterfallBuilder(uint32_t samples_per_channel);

  // Appends one ping as the next row. All four spans hold samples_per_channel values,
  // index 0 nearest the track. Throws std::invalid_argument otherwise.
  void AddPing(std::span<const float> port_db, std::span<const float> starboard_db,
               std::span<const uint16_t> port_ids, std::span<const uint16_t> starboard_ids);

  uint32_t samples_per_channel() const { return db_.samples_per_channel(); }
  uint32_t rows() const { return db_.rows(); }
  uint32_t width() const { return db_.width(); }
  // Row-major rows() x width().
  const std::vector<float>& db() const { return db_.pixels(); }
  const std::vector<uint16_t>& ids() const { return ids_.pixels(); }

  // Grey PNG of db (bits 8 or 16, quantised as above). Throws std::invalid_argument on
  // bad bits or range or an empty waterfall, std::runtime_error if it cannot be written.
  void WritePng(const std::string& path, int bits, double min_db, double max_db) const;
  // 16-bit PNG of the object ids (the segmentation mask).
  void WriteMaskPng(const std::string& path) const;
  // rows() x width() float32 .npy of the dB levels (npy_file.h).
  void WriteDbNpy(const std::string& path) const;

 private:
  WaterfallImage<float> db_;
  WaterfallImage<uint16_t> ids_;
};

// Multibeam water-column / intensity image: rows = range bins (top = nearest), columns =
// beams (column 0 = beam 0); db is beam-major, db[beam * bins + bin]. Quantised as above.
// Throws std::invalid_argument if db.size() != beams * bins or either is 0.
void WriteWaterColumnPng(const std::string& path, uint32_t beams, uint32_t bins,
                         std::span<const float> db, double min_db, double max_db, int bits = 8);

}  // namespace bathyray
