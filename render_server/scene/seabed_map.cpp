#include "render_server/scene/seabed_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace bathyray {

SeabedGrid RasteriseSeabed(const std::vector<SceneMesh>& meshes, int max_cells_per_side) {
  if (max_cells_per_side < 2) {
    throw std::invalid_argument("seabed map: max_cells_per_side must be >= 2, got " +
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
    throw std::invalid_argument("seabed map: the scene has no seabed with a north/east extent");
  }
  SeabedGrid map;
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
    throw std::invalid_argument("seabed map: no cell centre lies on the seabed");
  }
  return map;
}

v1::SeabedMap SeabedMapProto(const SeabedGrid& grid) {
  v1::SeabedMap map;
  map.set_rows(static_cast<uint32_t>(grid.rows));
  map.set_cols(static_cast<uint32_t>(grid.cols));
  map.set_cell_m(grid.cell_m);
  map.set_north_min_m(grid.north_min_m);
  map.set_north_max_m(grid.north_max_m);
  map.set_east_min_m(grid.east_min_m);
  map.set_east_max_m(grid.east_max_m);
  map.set_depth_min_m(grid.depth_min_m);
  map.set_depth_max_m(grid.depth_max_m);
  map.mutable_depth_m()->Add(grid.depth_m.begin(), grid.depth_m.end());
  return map;
}

}  // namespace bathyray
