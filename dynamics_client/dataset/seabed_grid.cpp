#include "dynamics_client/dataset/seabed_grid.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "proto/number_text.h"

namespace bathyray {
namespace {

void AppendFixed4(double value, std::string* out) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, 4);
  std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  if (text == "-0.0000") text = "0.0000";
  out->append(text);
}

std::string Header(const SeabedGrid& grid) {
  std::string header = "ncols " + std::to_string(grid.cols) + "\nnrows " + std::to_string(grid.rows) + "\nxllcenter ";
  header += ExactNumber(grid.y0_m);
  header += "\nyllcenter ";
  header += ExactNumber(grid.x0_m);
  header += "\ncellsize ";
  header += ExactNumber(grid.cell_size_m);
  header += "\n";
  return header;
}

// Header, then the rows from the north edge down, append(node, text) writing each value.
template <typename AppendValue>
std::string GridText(const SeabedGrid& grid, std::size_t bytes_per_value, AppendValue append) {
  std::string text = Header(grid);
  text.reserve(text.size() + static_cast<std::size_t>(grid.rows) * grid.cols * bytes_per_value);
  for (int i = grid.rows - 1; i >= 0; --i) {
    for (int j = 0; j < grid.cols; ++j) {
      if (j > 0) text += ' ';
      append(static_cast<std::size_t>(i) * grid.cols + j, &text);
    }
    text += '\n';
  }
  return text;
}

}  // namespace

double SeabedGrid::DepthAt(double north_m, double east_m) const {
  const double u_cells = std::clamp((north_m - x0_m) / cell_size_m, 0.0, static_cast<double>(rows - 1));
  const double v_cells = std::clamp((east_m - y0_m) / cell_size_m, 0.0, static_cast<double>(cols - 1));
  const int i = std::min(static_cast<int>(u_cells), std::max(rows - 2, 0));
  const int j = std::min(static_cast<int>(v_cells), std::max(cols - 2, 0));
  const double u = u_cells - i;
  const double v = v_cells - j;
  if (rows == 1 || cols == 1) return Depth(i, j);
  const double z_sw = Depth(i, j);
  const double z_se = Depth(i, j + 1);
  const double z_nw = Depth(i + 1, j);
  const double z_ne = Depth(i + 1, j + 1);
  // The server's triangles (NW, SW, NE) for u >= v and (NE, SW, SE) for v > u.
  if (u >= v) return z_sw + u * (z_nw - z_sw) + v * (z_ne - z_nw);
  return z_sw + v * (z_se - z_sw) + u * (z_ne - z_se);
}

double SeabedGrid::MaxDepthInRect(double x_lo_m, double x_hi_m, double y_lo_m, double y_hi_m) const {
  const double x_lo = std::clamp(std::min(x_lo_m, x_hi_m), x0_m, x_max_m());
  const double x_hi = std::clamp(std::max(x_lo_m, x_hi_m), x0_m, x_max_m());
  const double y_lo = std::clamp(std::min(y_lo_m, y_hi_m), y0_m, y_max_m());
  const double y_hi = std::clamp(std::max(y_lo_m, y_hi_m), y0_m, y_max_m());
  const double h = cell_size_m;
  double max_depth = -INFINITY;
  const auto consider = [&](double x, double y) { max_depth = std::max(max_depth, DepthAt(x, y)); };
  consider(x_lo, y_lo);
  consider(x_lo, y_hi);
  consider(x_hi, y_lo);
  consider(x_hi, y_hi);
  const int i_lo = static_cast<int>(std::ceil((x_lo - x0_m) / h));
  const int i_hi = static_cast<int>(std::floor((x_hi - x0_m) / h));
  const int j_lo = static_cast<int>(std::ceil((y_lo - y0_m) / h));
  const int j_hi = static_cast<int>(std::floor((y_hi - y0_m) / h));
  for (int i = std::max(i_lo, 0); i <= std::min(i_hi, rows - 1); ++i) {
    for (int j = std::max(j_lo, 0); j <= std::min(j_hi, cols - 1); ++j) max_depth = std::max(max_depth, Depth(i, j));
  }
  // Each edge holds one coordinate fixed (f cells, fraction t within its cell) and runs
  // along the other: it crosses the grid lines at whole cells and the SW-NE diagonals
  // (U - V = integer in cell units) at t past them.
  const auto edge = [&](double fixed_m, double fixed_origin_m, double lo_m, double hi_m, double free_origin_m,
                        int free_nodes, bool fixed_is_north) {
    const double f = (fixed_m - fixed_origin_m) / h;
    const double t = f - std::floor(f);
    const int k_lo = std::max(static_cast<int>(std::floor((lo_m - free_origin_m) / h)) - 1, 0);
    const int k_hi = std::min(static_cast<int>(std::ceil((hi_m - free_origin_m) / h)) + 1, free_nodes - 1);
    for (int k = k_lo; k <= k_hi; ++k) {
      for (double free_m : {free_origin_m + k * h, free_origin_m + (k + t) * h}) {
        if (free_m < lo_m || free_m > hi_m) continue;
        if (fixed_is_north) {
          consider(fixed_m, free_m);
        } else {
          consider(free_m, fixed_m);
        }
      }
    }
  };
  for (double x : {x_lo, x_hi}) edge(x, x0_m, y_lo, y_hi, y0_m, cols, true);
  for (double y : {y_lo, y_hi}) edge(y, y0_m, x_lo, x_hi, x0_m, rows, false);
  return max_depth;
}

double SeabedGrid::MinDepthAlongSegment(double x0, double y0, double x1, double y1) const {
  // In cell units U (north), V (east) the triangle edges are U = integer, V = integer and
  // the diagonals U - V = integer; DepthAt is linear between consecutive crossings.
  const double u0 = (x0 - x0_m) / cell_size_m, u1 = (x1 - x0_m) / cell_size_m;
  const double v0 = (y0 - y0_m) / cell_size_m, v1 = (y1 - y0_m) / cell_size_m;
  double min_depth = std::min(DepthAt(x0, y0), DepthAt(x1, y1));
  const auto crossings = [&](double a0, double a1) {
    if (a0 == a1) return;
    const double lo = std::min(a0, a1), hi = std::max(a0, a1);
    for (double k = std::ceil(lo); k <= hi; k += 1.0) {
      const double t = (k - a0) / (a1 - a0);
      min_depth = std::min(min_depth, DepthAt(x0 + t * (x1 - x0), y0 + t * (y1 - y0)));
    }
  };
  crossings(u0, u1);
  crossings(v0, v1);
  crossings(u0 - v0, u1 - v1);
  return min_depth;
}

void SeabedGrid::Quantise() {
  // Divide (not multiply by 1e-4, which is inexact) so whole metres stay exact.
  const double per_m = 1.0 / kSeabedDepthQuantumM;
  for (double& depth : depth_m) depth = std::round(depth * per_m) / per_m;
}

std::string EsriAsciiElevation(const SeabedGrid& grid) {
  return GridText(grid, 10, [&](std::size_t n, std::string* text) { AppendFixed4(-grid.depth_m[n], text); });
}

std::string EsriAsciiMaterialCodes(const SeabedGrid& grid) {
  return GridText(grid, 2, [&](std::size_t n, std::string* text) { *text += std::to_string(grid.material_code[n]); });
}

}  // namespace bathyray
