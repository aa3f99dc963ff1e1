#include "render_server/scene/scene_memory_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <string_view>

#include "proto/scene_upload.h"
#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/gdal_raster.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/png_heightmap.h"
#include "render_server/scene/scene.h"
#include "render_server/scene/scene_error.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

// Bytes per element of what a build allocates. Sizes of our own types are exact; CGAL's
// and Embree's were measured (Embree: scene.h; CGAL 5.5's 2-D Delaunay triangulation with
// an info field: about 150 B per vertex with its ~2 faces per vertex, rounded up).
struct ElementBytes {
  // TriangleMesh: Eigen::Vector3f per vertex, 3 x uint32 per triangle.
  double mesh_vertex = 12, mesh_triangle = 12;
  // Embree's copies (vertex buffer, index buffer), its BVH, and its extra while building.
  double embree_vertex = 12, embree_triangle = 12 + kEmbreeBvhBytesPerTriangle, embree_build_triangle = 40;
  // Tiled geometry (x, y, z, nx, ny, nz floats): seabed vertices are shared, object
  // vertices split per face; indices of up to kLodLevels (3) levels of detail.
  double camera_seabed_vertex = 24, camera_object_triangle = 3 * 24, camera_triangle_indices = 3 * 12;
  // Readers: the elevation grid (float) and the mesh builder's vertex index per cell.
  double grid_cell = 4 + 4;
  // GDAL rasters, beyond grid_cell: each cell centre as 3 doubles on its way through PROJ.
  double gdal_cell = 24;
  // Soundings: the list, its distinct copy, sort order, CGAL's points and triangulation.
  double sounding = 32 + 32 + 4 + 24 + 150;
  // Object meshes: CGAL's polygon soup (Point_3 of doubles; a std::vector per polygon
  // with its heap block; std::size_t per corner).
  double soup_point = 24, soup_polygon = 24 + 16, soup_corner = 8;
  // Material map: int16 class per cell, read through a float grid.
  double material_cell = 2 + 4;
};
constexpr ElementBytes kSceneBytes;
constexpr double kSceneFixedBytes = 4 << 10;
constexpr double kMeshFixedBytes = 512;
// libpng's and zlib's state and OpenCV's decoder buffers, per decode (measured: ~35 KiB).
constexpr double kPngDecoderBytes = 128 << 10;

// What one file contributes: peak parse buffers and the meshes it yields.
struct FilePart {
  double parse_bytes = 0;
  double vertices = 0, triangles = 0;
  bool seabed = true;
  std::string shape;
};

std::string Count(double n) { return std::to_string(static_cast<uint64_t>(n)); }

std::string GridShape(const GridSize& size) {
  return std::to_string(size.rows) + " x " + std::to_string(size.cols) + " cells";
}

FilePart GridPart(const GridSize& size, double decoded_bytes_per_cell) {
  FilePart part;
  const double cells = static_cast<double>(size.rows) * static_cast<double>(size.cols);
  part.parse_bytes = cells * (kSceneBytes.grid_cell + decoded_bytes_per_cell);
  part.vertices = cells;
  part.triangles = 2.0 * std::max(0.0, static_cast<double>(size.rows) - 1) *
                   std::max(0.0, static_cast<double>(size.cols) - 1);
  part.shape = GridShape(size);
  return part;
}

FilePart TerrainPart(const v1::Terrain& terrain) {
  const v1::SceneFile& file = terrain.file();
  const std::string extension = LowercaseExtension(file.name());
  const std::string_view content = file.content();
  FilePart part;
  if (ReadsTerrainWithGdal(terrain)) {
    // The window at its level, from the header; GDAL's block cache on top.
    std::optional<RasterWindow> window;
    try {
      window = MeasureGdalRaster(content, terrain);
    } catch (const SceneError&) {
      // The reader says what is wrong, before it allocates.
    }
    if (window) {
      part = GridPart(GridSize{window->rows, window->cols}, kSceneBytes.gdal_cell);
      part.parse_bytes += static_cast<double>(kGdalCacheBytes);
      part.shape = window->description;
    }
  } else if (extension == ".png") {
    if (const std::optional<GridSize> size = PeekPngHeightmapSize(content)) {
      // The decoder gets a copy of the critical chunks; 8- or 16-bit counts per pixel.
      const bool sixteen_bit = content.size() > 24 && static_cast<unsigned char>(content[24]) == 16;
      part = GridPart(*size, sixteen_bit ? 2.0 : 1.0);
      part.parse_bytes += static_cast<double>(content.size()) + kPngDecoderBytes;
    }
  } else if (extension == ".asc") {
    if (std::optional<GridSize> size = PeekEsriAsciiGridSize(content)) {
      // A value takes at least two bytes ("0 "): a short file cannot fill a huge header,
      // it fails on its missing rows. So the grid is bounded by both.
      const double max_cells = static_cast<double>(content.size()) / 2.0 + 1.0;
      const double cells = static_cast<double>(size->rows) * static_cast<double>(size->cols);
      part = GridPart(*size, 0.0);
      if (cells > max_cells) {
        part.parse_bytes *= max_cells / cells;
        part.vertices = max_cells;
        part.triangles = 2.0 * max_cells;
      }
      // The row being read holds a token (string_view) per value, up to twice ncols.
      part.parse_bytes += 32.0 * static_cast<double>(std::min<int64_t>(size->cols, content.size() / 2 + 1));
    }
  } else if (extension == ".xyz" || extension == ".csv") {
    // One sounding per line at most, and a line of one takes at least 6 bytes ("0 0 0\n").
    const double lines = static_cast<double>(std::count(content.begin(), content.end(), '\n')) + 1.0;
    const double soundings = std::min(lines, static_cast<double>(content.size()) / 6.0 + 1.0);
    part.parse_bytes = soundings * kSceneBytes.sounding;
    part.vertices = soundings;
    part.triangles = 2.0 * soundings;
    part.shape = Count(soundings) + " soundings";
  }
  return part;
}

FilePart ObjectPart(const v1::SceneFile& file) {
  const ObjectMeshSize size = MeasureObjectMesh(file.content(), file.name());
  FilePart part;
  part.seabed = false;
  const double corners = static_cast<double>(size.corners);
  const double polygons = static_cast<double>(size.polygons);
  const double points = static_cast<double>(size.points);
  // The readers hand CGAL a copy of the text; the mesh is placed as a second copy.
  part.parse_bytes = static_cast<double>(file.content().size()) + points * kSceneBytes.soup_point +
                     polygons * kSceneBytes.soup_polygon + corners * kSceneBytes.soup_corner;
  part.vertices = points;
  part.triangles = std::max(0.0, corners - 2.0 * polygons);
  part.parse_bytes += part.vertices * kSceneBytes.mesh_vertex + part.triangles * kSceneBytes.mesh_triangle;
  part.shape = Count(points) + " vertices, " + Count(polygons) + " faces";
  return part;
}

}  // namespace

uint64_t SaturatedBytes(double bytes) {
  constexpr double kMax = 9.2e18;
  if (!(bytes < kMax)) return static_cast<uint64_t>(kMax);
  return bytes <= 0.0 ? 0 : static_cast<uint64_t>(std::ceil(bytes));
}

SceneMemoryEstimate EstimateSceneMemory(const v1::SceneDescription& scene, int camera_contexts) {
  const ElementBytes& b = kSceneBytes;
  // The pool's tiled geometry and each context's copy of it; none without contexts.
  const double camera_copies = camera_contexts > 0 ? 1.0 + camera_contexts : 0.0;
  // The store works on its own copy of the description, files inline.
  double parse_peak = static_cast<double>(scene.ByteSizeLong());
  double meshes = 0, embree = 0, embree_build = 0, camera = 0;
  double vertices = 0, triangles = 0;
  double largest = -1;
  SceneMemoryEstimate estimate;

  const auto add = [&](const FilePart& part, const std::string& file_name, double extra_mesh_copies) {
    const double mesh = part.vertices * b.mesh_vertex + part.triangles * b.mesh_triangle;
    meshes += mesh * (1.0 + extra_mesh_copies);
    embree += part.vertices * b.embree_vertex + part.triangles * b.embree_triangle;
    embree_build += part.triangles * b.embree_build_triangle;
    camera += camera_copies * (part.triangles * b.camera_triangle_indices +
                               (part.seabed ? part.vertices * b.camera_seabed_vertex
                                            : part.triangles * b.camera_object_triangle));
    vertices += part.vertices;
    triangles += part.triangles;
    const double total = part.parse_bytes + mesh * (2.0 + extra_mesh_copies) + part.triangles * b.embree_triangle;
    if (total > largest) {
      largest = total;
      estimate.largest_file = file_name;
      estimate.largest_shape = part.shape;
    }
    // Parse buffers of one file are gone before the next file is read.
    parse_peak = std::max(parse_peak, static_cast<double>(scene.ByteSizeLong()) + part.parse_bytes);
  };

  const v1::Terrain& terrain = scene.terrain();
  FilePart seabed = TerrainPart(terrain);
  double split_copies = 0.0;
  if (terrain.has_material_map()) {
    const v1::SceneFile& map_file = terrain.material_map().file();
    // Splitting copies the seabed into one mesh per material group; a vertex on a border
    // between groups is copied into each, at most once per group.
    const std::set<std::string> groups(terrain.material_map().materials().begin(),
                                       terrain.material_map().materials().end());
    split_copies = std::max<double>(1.0, static_cast<double>(groups.size()));
    if (const std::optional<GridSize> size = PeekEsriAsciiGridSize(map_file.content())) {
      const double cells = std::min(static_cast<double>(size->rows) * static_cast<double>(size->cols),
                                    static_cast<double>(map_file.content().size()) / 2.0 + 1.0);
      seabed.parse_bytes += cells * b.material_cell;
    }
  }
  add(seabed, terrain.file().name(), split_copies);
  for (const v1::SceneObject& object : scene.objects()) add(ObjectPart(object.mesh()), object.mesh().name(), 0.0);

  // The scene's fixed parts: its info, names, Embree's geometry objects.
  const double fixed = kSceneFixedBytes + kMeshFixedBytes * (1.0 + split_copies + scene.objects_size());
  // Peak: the largest file's parse buffers, every mesh, Embree while it builds.
  estimate.build_bytes = SaturatedBytes(fixed + parse_peak + meshes + embree + embree_build);
  estimate.camera_bytes = SaturatedBytes(camera);
  estimate.held_bytes = SaturatedBytes(fixed + meshes + embree + camera);
  estimate.vertices = SaturatedBytes(vertices);
  estimate.triangles = SaturatedBytes(triangles);
  return estimate;
}

std::string FormatBytes(uint64_t bytes) {
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 6) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  if (unit == 0) {
    std::snprintf(text, sizeof(text), "%llu B", static_cast<unsigned long long>(bytes));
  } else {
    std::snprintf(text, sizeof(text), value < 100.0 ? "%.1f %s" : "%.0f %s", value, kUnits[unit]);
  }
  return text;
}

}  // namespace bathyray
