// How much memory a scene will take, computed from its files' headers and counts before
// anything is parsed or built, so that the scene store can admit it (or refuse it with a
// precise message) first and allocate second. One table of bytes per element serves
// every loader: grids (.asc, .png + sidecar, GDAL rasters' windows), soundings (.xyz, .csv), object meshes
// (.obj, .ply, .off) and material maps.
//
// What is counted, per element (see kSceneBytes in the .cpp for the numbers):
//   parse buffers   decoded PNG, elevation grid, sounding lists, CGAL's Delaunay
//                   triangulation or polygon soup, the text copies the readers make;
//   meshes          vertices and triangles in W (and the seabed's per-material split);
//   Embree          its copies of the buffers, the BVH, and the extra it needs while
//                   building (kEmbreeBvhBytesPerTriangle, scene.h);
//   camera          the tiled geometry with normals and levels of detail, and one copy
//                   of it per OpenGL context (llvmpipe keeps buffer data in host memory).
// The counts are upper bounds: a grid is counted as if every cell had data, soundings as
// if every line held one, an object as if every polygon corner made a triangle. So the
// estimate is >= what the build allocates (tests/render_server/scene/
// scene_memory_estimate_test.cpp and the fuzz target fuzz_scene_memory_estimate check
// it, and that it stays within a stated factor for full files).
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>

#include "bathyray/v1/scene.pb.h"

namespace bathyray {

struct SceneMemoryEstimate {
  // Peak bytes while the scene is parsed and built (the description's copy included).
  uint64_t build_bytes = 0;
  // Bytes held once built: meshes, Embree (BVH included) and the camera's geometry.
  uint64_t held_bytes = 0;
  // The camera's share of held_bytes (built on the first camera frame).
  uint64_t camera_bytes = 0;
  // Upper bounds of the built scene's size.
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  // The file that needs the most, and what it holds ("10000 x 10000 cells"), for messages.
  std::string largest_file;
  std::string largest_shape;
};

// scene: resolved (every file has its content) and valid (ValidateSceneDescription).
// camera_contexts: the OpenGL contexts that may each hold a copy of the camera geometry
// (0 counts none: a process that renders no camera frames).
// Reads headers and counts elements (object meshes are scanned as their reader scans
// them); throws SceneError for an object mesh that its scan refuses, and nothing else: a
// terrain whose header cannot be read is estimated from its size, and its reader says
// what is wrong with it.
SceneMemoryEstimate EstimateSceneMemory(const v1::SceneDescription& scene, int camera_contexts);

// bytes rounded up to a whole number, saturating at 9.2e18 (also for NaN): estimates
// of absurd inputs stay comparable with a budget.
uint64_t SaturatedBytes(double bytes);

// "14.2 GiB", "812 MiB", "4.0 KiB", "512 B": binary units, three significant digits.
std::string FormatBytes(uint64_t bytes);

}  // namespace bathyray
