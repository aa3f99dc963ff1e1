#include "dynamics_client/dataset/waterfall_image.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "dynamics_client/dataset/npy_file.h"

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

uint16_t Quantise(float db, double min_db, double inv_span, double top) {
  if (std::isnan(db)) return 0;
  const double t = std::clamp((static_cast<double>(db) - min_db) * inv_span, 0.0, 1.0);
  return static_cast<uint16_t>(std::lround(t * top));
}

// Fixed zlib level and strategy: OpenCV's defaults have changed between releases.
void WritePngImage(const std::string& path, const cv::Mat& image) {
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, 6, cv::IMWRITE_PNG_STRATEGY,
                                   cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, params);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

// rows x cols grey image; value(r, c) gives the dB of pixel (r, c).
template <typename DbAt>
void WriteGreyPng(const std::string& path, int rows, int cols, int bits, double min_db,
                  double max_db, DbAt db_at) {
  CheckScale(min_db, max_db, bits);
  if (rows <= 0 || cols <= 0) throw std::invalid_argument(path + ": image has no pixels");
  const double inv_span = 1.0 / (max_db - min_db);
  const double top = bits == 8 ? 255.0 : 65535.0;
  cv::Mat image(rows, cols, bits == 8 ? CV_8UC1 : CV_16UC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const uint16_t q = Quantise(db_at(r, c), min_db, inv_span, top);
      if (bits == 8) {
        image.at<uint8_t>(r, c) = static_cast<uint8_t>(q);
      } else {
        image.at<uint16_t>(r, c) = q;
      }
    }
  }
  WritePngImage(path, image);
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
  CheckScale(min_db, max_db, bits);
  return Quantise(db, min_db, 1.0 / (max_db - min_db), bits == 8 ? 255.0 : 65535.0);
}

WaterfallBuilder::WaterfallBuilder(uint32_t samples_per_channel) : samples_(samples_per_channel) {
  if (samples_ == 0 || samples_ > static_cast<uint32_t>(INT32_MAX / 2)) {
    throw std::invalid_argument("waterfall samples_per_channel: " + std::to_string(samples_) +
                                " (1..2^30)");
  }
}

void WaterfallBuilder::AddPing(std::span<const float> port_db, std::span<const float> starboard_db,
                               std::span<const uint16_t> port_ids,
                               std::span<const uint16_t> starboard_ids) {
  if (port_db.size() != samples_ || starboard_db.size() != samples_ ||
      port_ids.size() != samples_ || starboard_ids.size() != samples_) {
    throw std::invalid_argument("waterfall ping " + std::to_string(rows_) + ": sizes port_db " +
                                std::to_string(port_db.size()) + ", starboard_db " +
                                std::to_string(starboard_db.size()) + ", port_ids " +
                                std::to_string(port_ids.size()) + ", starboard_ids " +
                                std::to_string(starboard_ids.size()) + " != samples_per_channel " +
                                std::to_string(samples_));
  }
  db_.insert(db_.end(), port_db.rbegin(), port_db.rend());
  db_.insert(db_.end(), starboard_db.begin(), starboard_db.end());
  ids_.insert(ids_.end(), port_ids.rbegin(), port_ids.rend());
  ids_.insert(ids_.end(), starboard_ids.begin(), starboard_ids.end());
  ++rows_;
}

void WaterfallBuilder::WritePng(const std::string& path, int bits, double min_db,
                                double max_db) const {
  const int cols = CheckedInt(width(), "waterfall width");
  const float* db = db_.data();
  WriteGreyPng(
      path, CheckedInt(rows_, "waterfall rows"), cols, bits, min_db, max_db,
      [db, cols](int r, int c) {
        return db[static_cast<size_t>(r) * static_cast<size_t>(cols) + static_cast<size_t>(c)];
      });
}

void WaterfallBuilder::WriteMaskPng(const std::string& path) const {
  if (rows_ == 0) throw std::invalid_argument(path + ": waterfall has no pings");
  // cv::Mat over our buffer: imwrite only reads it.
  const cv::Mat image(CheckedInt(rows_, "waterfall rows"), CheckedInt(width(), "waterfall width"),
                      CV_16UC1, const_cast<uint16_t*>(ids_.data()));
  WritePngImage(path, image);
}

void WaterfallBuilder::WriteDbNpy(const std::string& path) const {
  WriteNpyFloat32(path, db_.data(), rows_, width());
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
