// Writing imported geometry in the formats the scene loader reads: object meshes as
// Wavefront .obj (render_server/scene/object_mesh.h), terrains as ESRI ASCII grids
// (render_server/scene/esri_ascii_grid.h), and the rasterisation of a topography mesh
// into such a grid (NEPTUNE converts its VRML topography into a bathymetry grid the
// same way).
// Thread safety: pure functions.
#pragma once

#include <string>

#include <Eigen/Core>

#include "render_server/scene/elevation_grid.h"
#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// p' = R p * scale for every vertex (R a proper rotation keeps the winding).
TriangleMesh TransformedMesh(const TriangleMesh& mesh, const Eigen::Matrix3d& R, double scale);
// Per-axis scale (SubSim's Graphics Scale x y z), in the mesh's own axes.
TriangleMesh ScaledMesh(const TriangleMesh& mesh, const Eigen::Vector3d& scale);

// "v x y z" and "f i j k" lines, numbers in their shortest exact form.
std::string ObjText(const TriangleMesh& mesh, const std::string& comment);

// Samples a mesh in NED (z down) on a square grid of cell_size_m covering its horizontal
// bounds: each cell centre takes the highest surface above it (the smallest z of the
// triangles whose horizontal projection holds it), elevation = -z; cells no triangle
// covers have no data (NaN). Throws std::runtime_error when the grid would exceed
// max_cells_per_axis along either axis (naming the cell size and the extent) or when
// cell_size_m is not > 0.
ElevationGrid RasteriseTopography(const TriangleMesh& mesh_W, double cell_size_m,
                                  int max_cells_per_axis);

// The grid as an ESRI ASCII grid (xllcorner/yllcorner, NODATA_value for NaN cells).
std::string EsriAsciiText(const ElevationGrid& grid);

}  // namespace bathyray
