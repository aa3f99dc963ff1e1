// Reader for object meshes (wrecks, rocks, pipes, targets): Wavefront .obj, Stanford .ply
// (ASCII and binary) and .off, chosen by the file name's extension (case-insensitive).
//
// The mesh is returned in the object's own frame O, coordinates as in the file (metres);
// placing it in the world is AppendTransformed's job. Polygons are triangulated in their
// own plane (quads along the better diagonal, larger convex or concave polygons by a
// constrained Delaunay triangulation; a self-crossing or degenerate polygon is fanned), and
// every triangle keeps the winding of the polygon it came from, so an outward-oriented
// closed mesh stays outward.
// Every point of the file becomes a vertex, in file order.
// Thread safety: pure function.
#pragma once

#include <cstdint>
#include <string_view>

#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// content: the whole file (binary PLY included); file_name selects the format and is used
// in error messages.
// Throws SceneError for: an unsupported extension (the message lists .obj, .ply, .off); an
// empty file or one without faces; for OBJ and OFF, with the line: a non-numeric or
// non-finite coordinate, a face with fewer than 3 vertices or an index out of range, an
// unknown OBJ statement, a bad OFF header, an OFF colour outside 0..255 (or 0..1), a file
// with fewer vertices or faces than its OFF header declares; for PLY: a bad header (with its line), a truncated or malformed
// body (with the line for ASCII PLY); and any file CGAL's reader refuses.
TriangleMesh ParseObjectMesh(std::string_view content, std::string_view file_name);

// What ParseObjectMesh would build, counted by the same scan that checks the file before
// CGAL reads it; nothing is allocated in proportion to the mesh, so the scene's memory
// can be admitted first (scene_memory_estimate.h). A polygon of k corners becomes k - 2
// triangles, so triangles <= corners - 2 * polygons. Throws what ParseObjectMesh throws
// for a malformed file (the scan's errors).
struct ObjectMeshSize {
  uint64_t points = 0;
  uint64_t polygons = 0;
  uint64_t corners = 0;  // summed over polygons (PLY: over every list of the face element)
};
ObjectMeshSize MeasureObjectMesh(std::string_view content, std::string_view file_name);

}  // namespace bathyray
