// Imaging-sonar pictures the way operators see them: a polar image (rows = beam or head
// angles, equally spaced; columns = range bins) drawn into a Cartesian grey image, one
// pixel = max range / range_px metres.
//   FLS fan (a sector of less than 360 deg): the apex at the bottom centre, the centre
//     beam straight up, starboard (positive bearings) to the right.
//   Scan (MSIS / profiler, ScanImage): the head at the image centre, head angle 0 up,
//     positive angles clockwise (to the right), a full circle whatever the sector.
// A pixel takes the row of the nearest angle (a fan of one beam is drawn 1 deg wide) and the bin its range falls in; pixels
// outside the angles or beyond the last bin, and rows never filled (NaN), are black.
// Grey levels: DbGreyScale over [min_db, max_db] (8-bit, kDivide); with ring_spacing_m
// > 0, range rings every ring_spacing_m are drawn white over the picture.
// Thread safety: plain data; one writer per object.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bathyray/v1/imaging_sonar.pb.h"
#include "bathyray/v1/sonar.pb.h"

namespace bathyray {

struct PolarImage {
  double first_angle_rad = 0.0;
  double angle_step_rad = 0.0;  // > 0 when more than one row
  uint32_t rows = 0;
  uint32_t bins = 0;
  double bin_size_m = 0.0;
  // rows x bins, row-major; NaN where nothing was measured.
  std::span<const float> levels_db;
};

struct FanPicture {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> grey;  // height rows of width pixels, top-down
};

struct FanStyle {
  uint32_t range_px = 512;  // pixels from the apex to the last bin
  double min_db = 40.0;
  double max_db = 200.0;    // > min_db
  double ring_spacing_m = 0.0;
};

// The FLS frame's image (a view of result's levels: result must outlive it).
PolarImage FanImageOf(const v1::ImagingSonarResult& result);

// Levels shown over the signal's quantisation range, 40 .. 200 dB when it is empty.
FanStyle FanStyleOf(const v1::SonarSignalSpec& signal, double ring_spacing_m = 0.0);

// An 8-bit grey PNG (image_codec.h's default compression); throws as WritePngFile.
void WriteFanPng(const FanPicture& picture, const std::string& path);

// The FLS fan (rows over less than pi in total; throws std::invalid_argument for an
// empty image, levels that do not hold rows x bins values, or a bad style).
FanPicture DrawFan(const PolarImage& image, const FanStyle& style);

// The scan disc: rows are head angles first_angle + i step over a whole turn (the
// row of angle a is round((a - first) / step) modulo rows). Throws as DrawFan.
FanPicture DrawScan(const PolarImage& image, const FanStyle& style);

// A scanning head's pings gathered into a polar image of one row per head step over a
// whole turn (ceil(2 pi / step - 1e-4) rows): each ping overwrites the row of its head angle, so
// the picture is what the last turn saw, each row from where the vehicle was then.
class ScanImage {
 public:
  // Throws std::invalid_argument unless step_rad > 0, bins >= 1 and bin_size_m > 0.
  ScanImage(double first_angle_rad, double step_rad, uint32_t bins, double bin_size_m);
  // Levels of one ping; a ping with another bin count is ignored (returns false).
  bool AddPing(double head_angle_rad, std::span<const float> levels_db);
  PolarImage View() const;
  uint64_t pings() const { return pings_; }

 private:
  double first_rad_;
  double step_rad_;
  uint32_t rows_;
  uint32_t bins_;
  double bin_size_m_;
  uint64_t pings_ = 0;
  std::vector<float> levels_db_;
};

}  // namespace bathyray
