#include "dynamics_client/output/sonar_fan_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dynamics_client/output/image_codec.h"
#include "dynamics_client/output/side_scan_waterfall.h"

namespace bathyray {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kSingleBeamHalfWidthRad = 0.5 * std::numbers::pi / 180.0;

void CheckImage(const PolarImage& image, const FanStyle& style) {
  if (image.rows == 0 || image.bins == 0 || !(image.bin_size_m > 0.0)) {
    throw std::invalid_argument("sonar image: empty (rows " + std::to_string(image.rows) +
                                ", bins " + std::to_string(image.bins) + ")");
  }
  if (image.levels_db.size() != static_cast<size_t>(image.rows) * image.bins) {
    throw std::invalid_argument("sonar image: " + std::to_string(image.levels_db.size()) +
                                " levels for " + std::to_string(image.rows) + " x " +
                                std::to_string(image.bins) + " cells");
  }
  if (image.rows > 1 && !(image.angle_step_rad > 0.0)) {
    throw std::invalid_argument("sonar image: angle step must be > 0");
  }
  if (style.range_px == 0 || style.range_px > 8192 || !(style.max_db > style.min_db)) {
    throw std::invalid_argument("sonar image style: range_px 1..8192 and max_db > min_db");
  }
}

// Draws every pixel from its range and angle; row_of(angle) is the row or -1.
template <typename RowOf>
FanPicture Draw(const PolarImage& image, const FanStyle& style, uint32_t width, uint32_t height,
                double apex_x_px, double apex_y_px, RowOf row_of) {
  const DbGreyScale grey(style.min_db, style.max_db - style.min_db, 8, DbGreyScale::Fraction::kDivide);
  const double max_range_m = image.bins * image.bin_size_m;
  const double metres_per_px = max_range_m / style.range_px;
  FanPicture picture;
  picture.width = width;
  picture.height = height;
  picture.grey.assign(static_cast<size_t>(width) * height, 0);
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const double right_m = (x + 0.5 - apex_x_px) * metres_per_px;
      const double up_m = (apex_y_px - (y + 0.5)) * metres_per_px;
      const double range_m = std::hypot(right_m, up_m);
      if (range_m >= max_range_m) continue;
      const int row = row_of(std::atan2(right_m, up_m));
      if (row < 0) continue;
      uint8_t& pixel = picture.grey[static_cast<size_t>(y) * width + x];
      const size_t bin = std::min<size_t>(static_cast<size_t>(range_m / image.bin_size_m), image.bins - 1);
      pixel = static_cast<uint8_t>(grey(image.levels_db[static_cast<size_t>(row) * image.bins + bin]));
      if (style.ring_spacing_m > 0.0) {
        const double to_ring = std::remainder(range_m, style.ring_spacing_m);
        if (range_m > 0.5 * style.ring_spacing_m && std::abs(to_ring) < 0.5 * metres_per_px) pixel = 255;
      }
    }
  }
  return picture;
}

}  // namespace

PolarImage FanImageOf(const v1::ImagingSonarResult& result) {
  PolarImage image;
  image.rows = static_cast<uint32_t>(result.bearings_rad_size());
  image.first_angle_rad = image.rows > 0 ? result.bearings_rad(0) : 0.0;
  image.angle_step_rad =
      image.rows > 1 ? (result.bearings_rad(image.rows - 1) - image.first_angle_rad) / (image.rows - 1) : 0.0;
  image.bins = result.bin_count();
  image.bin_size_m = result.bin_size_m();
  image.levels_db = std::span<const float>(result.image_db().data(), result.image_db_size());
  return image;
}

FanStyle FanStyleOf(const v1::SonarSignalSpec& signal, double ring_spacing_m) {
  FanStyle style;
  if (signal.quantisation_max_db() > signal.quantisation_min_db()) {
    style.min_db = signal.quantisation_min_db();
    style.max_db = signal.quantisation_max_db();
  }
  style.ring_spacing_m = ring_spacing_m;
  return style;
}

void WriteFanPng(const FanPicture& picture, const std::string& path) {
  WritePngFile(path, ImageView{picture.grey.data(), picture.width, picture.height, PixelFormat::kGray8});
}

FanPicture DrawFan(const PolarImage& image, const FanStyle& style) {
  CheckImage(image, style);
  const double step = image.rows > 1 ? image.angle_step_rad : 0.0;
  const double lo = image.first_angle_rad - 0.5 * step;
  const double hi = image.first_angle_rad + (image.rows - 0.5) * step;
  if (!(hi - lo < std::numbers::pi + 1e-9)) {
    throw std::invalid_argument("sonar fan: its beams span more than 180 deg");
  }
  // Left and right extents of the fan, in units of the range.
  const double left = lo < -std::numbers::pi / 2 ? 1.0 : std::max(0.0, -std::sin(lo));
  const double right = hi > std::numbers::pi / 2 ? 1.0 : std::max(0.0, std::sin(hi));
  const auto left_px = static_cast<uint32_t>(std::ceil(left * style.range_px));
  const auto right_px = static_cast<uint32_t>(std::ceil(right * style.range_px));
  const uint32_t width = std::max<uint32_t>(1, left_px + right_px);
  const uint32_t height = style.range_px;
  return Draw(image, style, width, height, left_px, height, [&](double angle) {
    // One beam: drawn 1 deg wide.
    if (image.rows == 1) return std::abs(angle - image.first_angle_rad) <= kSingleBeamHalfWidthRad ? 0 : -1;
    const double i = std::round((angle - image.first_angle_rad) / step);
    return i < 0.0 || i >= image.rows ? -1 : static_cast<int>(i);
  });
}

FanPicture DrawScan(const PolarImage& image, const FanStyle& style) {
  CheckImage(image, style);
  const uint32_t side = 2 * style.range_px;
  return Draw(image, style, side, side, style.range_px, style.range_px, [&](double angle) {
    if (image.rows == 1) return 0;
    const double i = std::round((angle - image.first_angle_rad) / image.angle_step_rad);
    const double wrapped = i - image.rows * std::floor(i / image.rows);
    return static_cast<int>(wrapped) % static_cast<int>(image.rows);
  });
}

ScanImage::ScanImage(double first_angle_rad, double step_rad, uint32_t bins, double bin_size_m)
    : first_rad_(first_angle_rad), step_rad_(step_rad), bins_(bins), bin_size_m_(bin_size_m) {
  if (!(step_rad > 0.0) || bins == 0 || !(bin_size_m > 0.0)) {
    throw std::invalid_argument("scan image: step_rad > 0, bins >= 1 and bin_size_m > 0 needed");
  }
  // A step written with few digits (0.015707963 for 0.9 deg) makes a turn a hair over a
  // whole number of steps: that is not one more row.
  rows_ = static_cast<uint32_t>(std::ceil(kTwoPi / step_rad - 1e-4));
  levels_db_.assign(static_cast<size_t>(rows_) * bins_, std::numeric_limits<float>::quiet_NaN());
}

bool ScanImage::AddPing(double head_angle_rad, std::span<const float> levels_db) {
  if (levels_db.size() != bins_) return false;
  const double i = std::round((head_angle_rad - first_rad_) / step_rad_);
  const auto row = static_cast<size_t>(i - rows_ * std::floor(i / rows_)) % rows_;
  std::copy(levels_db.begin(), levels_db.end(), levels_db_.begin() + static_cast<long>(row * bins_));
  ++pings_;
  return true;
}

PolarImage ScanImage::View() const {
  PolarImage image;
  image.first_angle_rad = first_rad_;
  image.angle_step_rad = step_rad_;
  image.rows = rows_;
  image.bins = bins_;
  image.bin_size_m = bin_size_m_;
  image.levels_db = levels_db_;
  return image;
}

}  // namespace bathyray
