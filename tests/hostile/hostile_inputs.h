// Hostile scene files, generated at run time so nothing big is committed: PNG heightmaps
// whose pixels or chunks are far larger than their bytes, ESRI ASCII grids whose header
// promises more than the file holds, and sidecars that are too deep or too long.
// Every generator streams (a row or a MiB at a time), so the test process never holds
// what the file expands to.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "bathyray/v1/scene.pb.h"

namespace bathyray::hostile {

// One PNG chunk: big-endian length, type, data, CRC-32 over type and data.
std::string PngChunk(std::string_view type, std::string_view data);

// A zlib stream of `zero_bytes` zeros, deflated 1 MiB at a time at `level`.
std::string DeflatedZeros(uint64_t zero_bytes, int level);

// A 16-bit greyscale PNG of width_px x height_px, every pixel `count`: IHDR, one IDAT of
// filter-0 rows deflated row by row at level 9, IEND. `extra_chunks` (whole chunks, from
// PngChunk) go between IHDR and IDAT.
std::string UniformGrey16Png(uint32_t width_px, uint32_t height_px, uint16_t count,
                             std::string_view extra_chunks = {});

// A 16-bit greyscale PNG whose IHDR claims width_px x height_px, followed by an IDAT of
// one deflated row of zeros: a few dozen bytes claiming gigapixels.
std::string ClaimedSizePng(uint32_t width_px, uint32_t height_px);

// An ancillary chunk carrying `deflated` (a zlib stream, e.g. DeflatedZeros) as its
// compressed payload: zTXt (keyword "Comment") or iCCP (profile "bomb"), both with
// compression method 0 after the name's NUL.
std::string ZtxtChunk(std::string_view deflated);
std::string IccpChunk(std::string_view deflated);

// The sidecar the brief's heightmaps use: 1 m cells, 1 cm per count.
inline constexpr std::string_view kSidecarYaml = "cell_size_m: 1\nelevation_scale_m: 0.01\n";

// An ESRI ASCII grid header (xllcorner/yllcorner 0, cellsize 1) claiming ncols x nrows,
// followed by `data_rows` rows of ncols values "-30" (0: no row), then `trailing` as is.
std::string AsciiGrid(int64_t ncols, int64_t nrows, int64_t data_rows, std::string_view trailing = {});

// A scene whose terrain is `file_name` with `content` (and, for a .png, `sidecar`).
v1::SceneDescription TerrainScene(const std::string& file_name, std::string content,
                                  std::string sidecar = {});

}  // namespace bathyray::hostile
