#include "dynamics_client/ui/bathymetry_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

BathymetryMap RasteriseSeabed(const std::vector<SceneMesh>& meshes, int max_cells_per_side) {
  if (max_cells_per_side < 2) {
    throw std::invalid_argument("bathymetry map: max_cells_per_side must be >= 2, got " +
                                std::to_string(max_cells_per_side));
  }
  double n0 = std::numeric_limits<double>::infinity(), n1 = -n0, e0 = n0, e1 = -n0;
  for (const SceneMesh& mesh : meshes) {
    if (mesh.object_id != 0) continue;
    for (const Eigen::Vector3f& v : mesh.mesh_W.vertices_m) {
      n0 = std::min(n0, double{v.x()});
      n1 = std::max(n1, double{v.x()});
      e0 = std::min(e0, double{v.y()});
      e1 = std::max(e1, double{v.y()});
    }
  }
  if (!(n1 > n0) || !(e1 > e0)) {
    throw std::invalid_argument("bathymetry map: the scene has no seabed with a north/east extent");
  }
  BathymetryMap map;
  map.cell_m = std::max(n1 - n0, e1 - e0) / max_cells_per_side;
  map.rows = std::max(1, static_cast<int>(std::ceil((n1 - n0) / map.cell_m - 1e-9)));
  map.cols = std::max(1, static_cast<int>(std::ceil((e1 - e0) / map.cell_m - 1e-9)));
  map.north_min_m = n0;
  map.east_min_m = e0;
  map.north_max_m = n0 + map.rows * map.cell_m;
  map.east_max_m = e0 + map.cols * map.cell_m;
  map.depth_m.assign(static_cast<size_t>(map.rows) * static_cast<size_t>(map.cols),
                     std::numeric_limits<float>::quiet_NaN());

  for (const SceneMesh& mesh : meshes) {
    const auto& v = mesh.mesh_W.vertices_m;
    for (const auto& tri : mesh.mesh_W.triangles) {
      const Eigen::Vector3d a = v[tri[0]].cast<double>(), b = v[tri[1]].cast<double>(),
                            c = v[tri[2]].cast<double>();
      // Barycentric coordinates on the north/east plane.
      const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (std::abs(det) < 1e-12) continue;  // vertical or degenerate: seen edge-on
      const double lo_n = std::min({a.x(), b.x(), c.x()}), hi_n = std::max({a.x(), b.x(), c.x()});
      const double lo_e = std::min({a.y(), b.y(), c.y()}), hi_e = std::max({a.y(), b.y(), c.y()});
      const int i0 = std::max(0, static_cast<int>(std::ceil((lo_n - n0) / map.cell_m - 0.5)));
      const int i1 = std::min(map.rows - 1, static_cast<int>(std::floor((hi_n - n0) / map.cell_m - 0.5)));
      const int j0 = std::max(0, static_cast<int>(std::ceil((lo_e - e0) / map.cell_m - 0.5)));
      const int j1 = std::min(map.cols - 1, static_cast<int>(std::floor((hi_e - e0) / map.cell_m - 0.5)));
      for (int i = i0; i <= i1; ++i) {
        const double pn = n0 + (i + 0.5) * map.cell_m;
        for (int j = j0; j <= j1; ++j) {
          const double pe = e0 + (j + 0.5) * map.cell_m;
          const double wb = ((pn - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (pe - a.y())) / det;
          const double wc = ((b.x() - a.x()) * (pe - a.y()) - (pn - a.x()) * (b.y() - a.y())) / det;
          const double wa = 1.0 - wb - wc;
          constexpr double kEdge = -1e-9;
          if (wa < kEdge || wb < kEdge || wc < kEdge) continue;
          const float z = static_cast<float>(wa * a.z() + wb * b.z() + wc * c.z());
          float& cell = map.depth_m[static_cast<size_t>(i) * static_cast<size_t>(map.cols) +
                                    static_cast<size_t>(j)];
          if (std::isnan(cell) || z < cell) cell = z;
        }
      }
    }
  }
  map.depth_min_m = std::numeric_limits<double>::infinity();
  map.depth_max_m = -map.depth_min_m;
  for (float d : map.depth_m) {
    if (std::isnan(d)) continue;
    map.depth_min_m = std::min(map.depth_min_m, double{d});
    map.depth_max_m = std::max(map.depth_max_m, double{d});
  }
  if (!std::isfinite(map.depth_min_m)) {
    throw std::invalid_argument("bathymetry map: no cell centre lies on the seabed");
  }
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
