// One of the two translation units that include CGAL (with object_mesh.cpp): CGAL stays
// out of every header so that the rest of the server compiles fast.
#include "render_server/scene/xyz_soundings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "render_server/scene/scene_error.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Each triangulation vertex carries the index of its mesh vertex.
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, Kernel>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, DataStructure>;

struct Sounding {
  double easting_m = 0.0;
  double northing_m = 0.0;
  double elevation_m = 0.0;
  int line = 0;
};

std::vector<Sounding> ReadSoundings(std::string_view content, std::string_view file_name) {
  std::vector<Sounding> soundings;
  soundings.reserve(static_cast<std::size_t>(std::count(content.begin(), content.end(), '\n')) + 1);
  LineScanner lines(content);
  std::string_view line;
  std::vector<std::string_view> tokens;
  while (lines.Next(&line)) {
    SplitTokens(StripComment(line), /*split_at_commas=*/true, &tokens);
    if (tokens.empty()) continue;
    const int line_number = lines.line_number();
    if (tokens.size() != 3) {
      throw SceneError(file_name, line_number,
                       "expected 3 values (easting northing elevation), got " + std::to_string(tokens.size()));
    }
    std::array<double, 3> values{};
    for (std::size_t i = 0; i < 3; ++i) {
      const std::optional<double> value = ParseDouble(tokens[i]);
      if (!value) {
        throw SceneError(file_name, line_number,
                         "non-numeric value " + Quoted(tokens[i]) + " (a header line must start with '#')");
      }
      if (!std::isfinite(*value)) throw SceneError(file_name, line_number, "value " + Quoted(tokens[i]) + " is not finite");
      values[i] = *value;
    }
    soundings.push_back({values[0], values[1], values[2], line_number});
  }
  return soundings;
}

// Drops repeats of a horizontal position that agree on the elevation and throws for ones
// that do not; keeps file order.
std::vector<Sounding> DistinctSoundings(const std::vector<Sounding>& soundings, std::string_view file_name) {
  std::vector<uint32_t> order(soundings.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto same_position = [&](uint32_t a, uint32_t b) {
    return soundings[a].easting_m == soundings[b].easting_m && soundings[a].northing_m == soundings[b].northing_m;
  };
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const Sounding& sa = soundings[a];
    const Sounding& sb = soundings[b];
    if (sa.easting_m != sb.easting_m) return sa.easting_m < sb.easting_m;
    if (sa.northing_m != sb.northing_m) return sa.northing_m < sb.northing_m;
    return a < b;
  });
  std::vector<bool> repeat(soundings.size(), false);
  for (std::size_t k = 1; k < order.size(); ++k) {
    const uint32_t first = order[k - 1];
    const uint32_t later = order[k];
    if (!same_position(first, later)) continue;
    if (soundings[first].elevation_m != soundings[later].elevation_m) {
      const Sounding& a = soundings[first];
      const Sounding& b = soundings[later];
      throw SceneError(file_name, b.line,
                       "sounding at easting " + FormatNumber(b.easting_m) + ", northing " + FormatNumber(b.northing_m) +
                           " has elevation " + FormatNumber(b.elevation_m) + " but line " + std::to_string(a.line) +
                           " gives " + FormatNumber(a.elevation_m) + " for the same position");
    }
    repeat[later] = true;
  }
  std::vector<Sounding> distinct;
  distinct.reserve(soundings.size());
  for (std::size_t i = 0; i < soundings.size(); ++i) {
    if (!repeat[i]) distinct.push_back(soundings[i]);
  }
  return distinct;
}

}  // namespace

TriangleMesh TriangulateXyzSoundings(std::string_view content, std::string_view file_name,
                                     const GridPlacement& placement) {
  const std::vector<Sounding> soundings = DistinctSoundings(ReadSoundings(content, file_name), file_name);
  if (soundings.empty()) throw SceneError(file_name, "empty file: no soundings");
  if (soundings.size() < 3) {
    throw SceneError(file_name, std::to_string(soundings.size()) +
                                    " distinct soundings; a seabed surface needs at least 3");
  }
  if (soundings.size() > std::numeric_limits<uint32_t>::max()) {
    throw SceneError(file_name, "too many soundings for 32-bit vertex indices");
  }

  TriangleMesh mesh;
  mesh.vertices_m.reserve(soundings.size());
  std::vector<std::pair<Kernel::Point_2, uint32_t>> points;
  points.reserve(soundings.size());
  for (const Sounding& s : soundings) {
    const uint32_t index = static_cast<uint32_t>(mesh.vertices_m.size());
    const Eigen::Vector3d p_W(s.northing_m - placement.origin_northing_m, s.easting_m - placement.origin_easting_m,
                              -s.elevation_m);
    // Finite doubles, but a vertex is a float: refuse what would become an infinite one.
    if (!(p_W.cwiseAbs().maxCoeff() <= std::numeric_limits<float>::max())) {
      throw SceneError(file_name, s.line,
                       "sounding at easting " + FormatNumber(s.easting_m) + ", northing " + FormatNumber(s.northing_m) +
                           ", elevation " + FormatNumber(s.elevation_m) +
                           " is beyond the float range of vertices from the scene origin");
    }
    mesh.vertices_m.push_back(p_W.cast<float>());
    // Triangulated in the (easting, northing) plane: counter-clockwise there is a normal up
    // in ENU, and (e, n, u) -> (n, e, -u) is a proper rotation, so it stays up in NED.
    points.emplace_back(Kernel::Point_2(s.easting_m, s.northing_m), index);
  }

  Delaunay delaunay;
  delaunay.insert(points.begin(), points.end());
  if (delaunay.dimension() < 2) {
    throw SceneError(file_name, "all " + std::to_string(soundings.size()) +
                                    " soundings lie on one line; they span no surface");
  }
  mesh.triangles.reserve(delaunay.number_of_faces());
  for (const auto face : delaunay.finite_face_handles()) {
    mesh.triangles.push_back({face->vertex(0)->info(), face->vertex(1)->info(), face->vertex(2)->info()});
  }
  return mesh;
}

}  // namespace bathyray
