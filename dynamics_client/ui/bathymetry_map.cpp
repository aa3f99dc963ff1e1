#include "dynamics_client/ui/bathymetry_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics_client/output/image_codec.h"

namespace bathyray {

double BathymetryMap::DepthAt(double north_m, double east_m) const {
  if (rows == 0 || cols == 0) return std::numeric_limits<double>::quiet_NaN();
  const double fi = std::floor((north_m - north_min_m) / cell_m);
  const double fj = std::floor((east_m - east_min_m) / cell_m);
  if (!(fi >= 0 && fi < rows && fj >= 0 && fj < cols)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return depth_m[static_cast<size_t>(fi) * static_cast<size_t>(cols) + static_cast<size_t>(fj)];
}

BathymetryMap BathymetryMapFromProto(const v1::SeabedMap& proto) {
  BathymetryMap map;
  map.rows = static_cast<int>(proto.rows());
  map.cols = static_cast<int>(proto.cols());
  if (map.rows < 1 || map.cols < 1 ||
      static_cast<uint64_t>(proto.depth_m_size()) != uint64_t{proto.rows()} * proto.cols()) {
    throw std::invalid_argument("seabed map: " + std::to_string(proto.rows()) + " x " +
                                std::to_string(proto.cols()) + " cells but " +
                                std::to_string(proto.depth_m_size()) + " depths");
  }
  map.cell_m = proto.cell_m();
  map.north_min_m = proto.north_min_m();
  map.north_max_m = proto.north_max_m();
  map.east_min_m = proto.east_min_m();
  map.east_max_m = proto.east_max_m();
  map.depth_min_m = proto.depth_min_m();
  map.depth_max_m = proto.depth_max_m();
  map.depth_m.assign(proto.depth_m().begin(), proto.depth_m().end());
  return map;
}

std::vector<uint8_t> BathymetryPng(const BathymetryMap& map) {
  std::vector<uint8_t> rgba(static_cast<size_t>(map.rows) * static_cast<size_t>(map.cols) * 4);
  const double span_m = std::max(1e-6, map.depth_max_m - map.depth_min_m);
  // Light from the north-west, 45 degrees up, in (north, east, down) = -direction of travel.
  const Eigen::Vector3d to_light = Eigen::Vector3d(1.0, -1.0, -std::sqrt(2.0)).normalized();
  const auto depth = [&](int i, int j) {
    i = std::clamp(i, 0, map.rows - 1);
    j = std::clamp(j, 0, map.cols - 1);
    return map.depth_m[static_cast<size_t>(i) * static_cast<size_t>(map.cols) + static_cast<size_t>(j)];
  };
  for (int i = 0; i < map.rows; ++i) {
    uint8_t* row = rgba.data() + static_cast<size_t>(map.rows - 1 - i) *  // north up
                                     static_cast<size_t>(map.cols) * 4;
    for (int j = 0; j < map.cols; ++j) {
      const float d = depth(i, j);
      uint8_t* pixel = row + static_cast<size_t>(j) * 4;
      if (std::isnan(d)) {
        std::fill(pixel, pixel + 4, uint8_t{0});
        continue;
      }
      float dn = depth(i + 1, j) - depth(i - 1, j), de = depth(i, j + 1) - depth(i, j - 1);
      if (std::isnan(dn)) dn = 0.0f;
      if (std::isnan(de)) de = 0.0f;
      // Surface z = d(n, e); its upward normal in NED is (dz/dn, dz/de, -1) normalised.
      const Eigen::Vector3d normal =
          Eigen::Vector3d(dn / (2.0 * map.cell_m), de / (2.0 * map.cell_m), -1.0).normalized();
      const double shade = 0.55 + 0.45 * std::max(0.0, normal.dot(to_light));
      const double s = std::clamp((d - map.depth_min_m) / span_m, 0.0, 1.0);  // 0 shallow
      // Shallow: (200, 230, 240) RGB; deep: (10, 40, 110).
      const double r = (200.0 + s * (10.0 - 200.0)) * shade;
      const double g = (230.0 + s * (40.0 - 230.0)) * shade;
      const double b = (240.0 + s * (110.0 - 240.0)) * shade;
      pixel[0] = SaturateToU8(r);
      pixel[1] = SaturateToU8(g);
      pixel[2] = SaturateToU8(b);
      pixel[3] = 255;
    }
  }
  return EncodePng({rgba.data(), static_cast<uint32_t>(map.cols), static_cast<uint32_t>(map.rows),
                    PixelFormat::kRgba8});
}

}  // namespace bathyray
