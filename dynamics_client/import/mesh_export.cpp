#include "dynamics_client/import/mesh_export.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "proto/number_text.h"

namespace bathyray {

TriangleMesh TransformedMesh(const TriangleMesh& mesh, const Eigen::Matrix3d& R, double scale) {
  TriangleMesh out;
  out.triangles = mesh.triangles;
  out.vertices_m.reserve(mesh.vertices_m.size());
  for (const Eigen::Vector3f& v : mesh.vertices_m) {
    out.vertices_m.push_back((scale * (R * v.cast<double>())).cast<float>());
  }
  return out;
}

TriangleMesh ScaledMesh(const TriangleMesh& mesh, const Eigen::Vector3d& scale) {
  TriangleMesh out;
  out.triangles = mesh.triangles;
  out.vertices_m.reserve(mesh.vertices_m.size());
  for (const Eigen::Vector3f& v : mesh.vertices_m) {
    out.vertices_m.push_back(v.cast<double>().cwiseProduct(scale).cast<float>());
  }
  // A mirroring scale (odd number of negative factors) flips the winding back.
  if (scale.x() * scale.y() * scale.z() < 0.0) {
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  }
  return out;
}

std::string ObjText(const TriangleMesh& mesh, const std::string& comment) {
  std::string out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  for (const Eigen::Vector3f& v : mesh.vertices_m) {
    out += "v " + ExactNumber(v.x()) + " " + ExactNumber(v.y()) + " " + ExactNumber(v.z()) + "\n";
  }
  for (const auto& t : mesh.triangles) {
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  }
  return out;
}

ElevationGrid RasteriseTopography(const TriangleMesh& mesh_W, double cell_size_m,
                                  int max_cells_per_axis) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
    throw std::runtime_error("grid cell size must be > 0 m, got " + ExactNumber(cell_size_m));
  }
  const Eigen::AlignedBox3d box = Bounds(mesh_W);
  if (box.isEmpty()) throw std::runtime_error("the topography has no vertices");
  const double extent_n = box.max().x() - box.min().x();
  const double extent_e = box.max().y() - box.min().y();
  const double rows_d = std::max(1.0, std::ceil(extent_n / cell_size_m - 1e-9));
  const double cols_d = std::max(1.0, std::ceil(extent_e / cell_size_m - 1e-9));
  if (rows_d > max_cells_per_axis || cols_d > max_cells_per_axis) {
    throw std::runtime_error("a grid of " + ExactNumber(cell_size_m) + " m cells over " +
                             ExactNumber(extent_n) + " m x " + ExactNumber(extent_e) +
                             " m needs more than " + std::to_string(max_cells_per_axis) +
                             " cells per axis");
  }
  ElevationGrid grid;
  grid.rows = static_cast<int>(rows_d);
  grid.cols = static_cast<int>(cols_d);
  grid.cell_size_m = cell_size_m;
  grid.north_of_row0_m = box.min().x() + (grid.rows - 0.5) * cell_size_m;
  grid.east_of_col0_m = box.min().y() + 0.5 * cell_size_m;
  std::vector<double> z(static_cast<size_t>(grid.rows) * static_cast<size_t>(grid.cols),
                        std::numeric_limits<double>::infinity());
  for (const auto& t : mesh_W.triangles) {
    const Eigen::Vector3d a = mesh_W.vertices_m[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh_W.vertices_m[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh_W.vertices_m[t[2]].cast<double>();
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    const double scale = std::max({(b - a).head<2>().squaredNorm(), (c - a).head<2>().squaredNorm(), 1e-300});
    if (std::abs(det) < 1e-12 * scale) continue;  // vertical: no area seen from above
    const double n_min = std::min({a.x(), b.x(), c.x()}), n_max = std::max({a.x(), b.x(), c.x()});
    const double e_min = std::min({a.y(), b.y(), c.y()}), e_max = std::max({a.y(), b.y(), c.y()});
    const int r0 = std::max(0, static_cast<int>(std::ceil((grid.north_of_row0_m - n_max) / cell_size_m - 1e-9)));
    const int r1 = std::min(grid.rows - 1, static_cast<int>(std::floor((grid.north_of_row0_m - n_min) / cell_size_m + 1e-9)));
    const int c0 = std::max(0, static_cast<int>(std::ceil((e_min - grid.east_of_col0_m) / cell_size_m - 1e-9)));
    const int c1 = std::min(grid.cols - 1, static_cast<int>(std::floor((e_max - grid.east_of_col0_m) / cell_size_m + 1e-9)));
    for (int r = r0; r <= r1; ++r) {
      const double pn = grid.north_of_row0_m - r * cell_size_m;
      for (int col = c0; col <= c1; ++col) {
        const double pe = grid.east_of_col0_m + col * cell_size_m;
        const double l1 = ((pn - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (pe - a.y())) / det;
        const double l2 = ((b.x() - a.x()) * (pe - a.y()) - (pn - a.x()) * (b.y() - a.y())) / det;
        const double l0 = 1.0 - l1 - l2;
        constexpr double kEps = -1e-9;
        if (l0 < kEps || l1 < kEps || l2 < kEps) continue;
        const double zz = l0 * a.z() + l1 * b.z() + l2 * c.z();
        double& cell = z[static_cast<size_t>(r) * static_cast<size_t>(grid.cols) + static_cast<size_t>(col)];
        cell = std::min(cell, zz);
      }
    }
  }
  grid.elevation_m.resize(z.size());
  for (size_t i = 0; i < z.size(); ++i) {
    grid.elevation_m[i] = std::isfinite(z[i]) ? static_cast<float>(-z[i])
                                              : std::numeric_limits<float>::quiet_NaN();
  }
  return grid;
}

std::string EsriAsciiText(const ElevationGrid& grid) {
  double nodata = -9999.0;
  for (float v : grid.elevation_m) {
    if (v == nodata) nodata = -99999.5;
  }
  std::string out;
  out += "ncols " + std::to_string(grid.cols) + "\n";
  out += "nrows " + std::to_string(grid.rows) + "\n";
  out += "xllcorner " + ExactNumber(grid.east_of_col0_m - 0.5 * grid.cell_size_m) + "\n";
  out += "yllcorner " +
         ExactNumber(grid.north_of_row0_m - (grid.rows - 0.5) * grid.cell_size_m) + "\n";
  out += "cellsize " + ExactNumber(grid.cell_size_m) + "\n";
  out += "NODATA_value " + ExactNumber(nodata) + "\n";
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const float v = grid.elevation_m[static_cast<size_t>(r) * static_cast<size_t>(grid.cols) +
                                       static_cast<size_t>(c)];
      if (c > 0) out += ' ';
      out += std::isnan(v) ? ExactNumber(nodata) : ExactNumber(v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace bathyray
