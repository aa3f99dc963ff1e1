#include "dynamics_client/dataset/waterfall_image.h"

#include <cmath>
#include <stdexcept>

#include "dynamics_client/dataset/npy_file.h"
#include "dynamics_client/output/image_codec.h"

namespace bathyray {
namespace {

void CheckScale(double min_db, double max_db, int bits) {
  if (bits != 8 && bits != 16)
    throw std::invalid_argument("png bits: " + std::to_string(bits) + " (8 or 16)");
  if (!std::isfinite(min_db) || !std::isfinite(max_db) || !(min_db < max_db)) {
    throw std::invalid_argument("png dB range: min_db " + std::to_string(min_db) +
                                " must be < max_db " + std::to_string(max_db) + ", both finite");
  }
}

DbGreyScale GreyScale(double min_db, double max_db, int bits) {
  CheckScale(min_db, max_db, bits);
  return DbGreyScale(min_db, max_db - min_db, bits, DbGreyScale::Fraction::kTimesReciprocal);
}

// OpenCV's imwrite with IMWRITE_PNG_COMPRESSION 6 and IMWRITE_PNG_STRATEGY_DEFAULT, as the
// datasets were always written.
constexpr PngCompression kDatasetPng{6};

// rows x cols grey image; db_at(r, c) gives the dB of pixel (r, c).
template <typename DbAt>
void WriteGreyPng(const std::string& path, int rows, int cols, int bits, double min_db,
                  double max_db, DbAt db_at) {
  const DbGreyScale grey = GreyScale(min_db, max_db, bits);
  if (rows <= 0 || cols <= 0) throw std::invalid_argument(path + ": image has no pixels");
  const size_t count = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  const auto uw = static_cast<uint32_t>(cols), uh = static_cast<uint32_t>(rows);
  if (bits == 8) {
    std::vector<uint8_t> image(count);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        image[static_cast<size_t>(r) * uw + static_cast<size_t>(c)] =
            static_cast<uint8_t>(grey(db_at(r, c)));
      }
    }
    WritePngFile(path, {image.data(), uw, uh, PixelFormat::kGray8}, kDatasetPng);
  } else {
    std::vector<uint16_t> image(count);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        image[static_cast<size_t>(r) * uw + static_cast<size_t>(c)] = grey(db_at(r, c));
      }
    }
    WritePngFile(path, {image.data(), uw, uh, PixelFormat::kGray16}, kDatasetPng);
  }
}

int CheckedInt(uint64_t value, const char* what) {
  if (value > static_cast<uint64_t>(INT32_MAX)) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(value) +
                                " too large for an image");
  }
  return static_cast<int>(value);
}

}  // namespace

uint16_t QuantiseDb(float db, double min_db, double max_db, int bits) {
  return GreyScale(min_db, max_db, bits)(db);
}

WaterfallBuilder::WaterfallBuilder(uint32_t samples_per_channel)
    : db_(samples_per_channel), ids_(samples_per_channel) {}

void WaterfallBuilder::AddPing(std::span<const float> port_db, std::span<const float> starboard_db,
                               std::span<const uint16_t> port_ids,
                               std::span<const uint16_t> starboard_ids) {
  const uint32_t samples = samples_per_channel();
  if (port_db.size() != samples || starboard_db.size() != samples ||
      port_ids.size() != samples || starboard_ids.size() != samples) {
    throw std::invalid_argument("waterfall ping " + std::to_string(rows()) + ": sizes port_db " +
                                std::to_string(port_db.size()) + ", starboard_db " +
                                std::to_string(starboard_db.size()) + ", port_ids " +
                                std::to_string(port_ids.size()) + ", starboard_ids " +
                                std::to_string(starboard_ids.size()) + " != samples_per_channel " +
                                std::to_string(samples));
  }
  db_.AddPing(port_db, starboard_db);
  ids_.AddPing(port_ids, starboard_ids);
}

void WaterfallBuilder::WritePng(const std::string& path, int bits, double min_db,
                                double max_db) const {
  const int cols = CheckedInt(width(), "waterfall width");
  const float* db = db_.pixels().data();
  WriteGreyPng(
      path, CheckedInt(rows(), "waterfall rows"), cols, bits, min_db, max_db,
      [db, cols](int r, int c) {
        return db[static_cast<size_t>(r) * static_cast<size_t>(cols) + static_cast<size_t>(c)];
      });
}

void WaterfallBuilder::WriteMaskPng(const std::string& path) const {
  if (rows() == 0) throw std::invalid_argument(path + ": waterfall has no pings");
  WritePngFile(path, ids_.View(), kDatasetPng);
}

void WaterfallBuilder::WriteDbNpy(const std::string& path) const {
  WriteNpyFloat32(path, db_.pixels().data(), rows(), width());
}

void WriteWaterColumnPng(const std::string& path, uint32_t beams, uint32_t bins,
                         std::span<const float> db, double min_db, double max_db, int bits) {
  if (beams == 0 || bins == 0 || db.size() != uint64_t{beams} * bins) {
    throw std::invalid_argument(path + ": water column db size " + std::to_string(db.size()) +
                                " != beams " + std::to_string(beams) + " x bins " +
                                std::to_string(bins));
  }
  const float* values = db.data();
  const size_t stride = bins;
  WriteGreyPng(path, CheckedInt(bins, "water column bins"), CheckedInt(beams, "water column beams"),
               bits, min_db, max_db, [values, stride](int bin, int beam) {
                 return values[static_cast<size_t>(beam) * stride + static_cast<size_t>(bin)];
               });
}

}  // namespace bathyray
