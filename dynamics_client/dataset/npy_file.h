// 2-D float32 arrays in NumPy's .npy format, version 1.0 (numpy.lib.format): the magic
// "\x93NUMPY", version 1 0, a little-endian uint16 header length, and the header dict
// "{'descr': '<f4', 'fortran_order': False, 'shape': (rows, cols), }" padded with spaces
// and a final '\n' so that the data starts at a multiple of 64 bytes; then rows x cols
// little-endian float32 in C (row-major) order. The header is the one numpy >= 1.24
// np.save writes (21 - digits(rows) spare spaces for growing the first axis), so the files
// are byte-identical to np.save(path, a.astype('<f4')).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bathyray {

struct NpyFloat32Array {
  uint64_t rows = 0;
  uint64_t cols = 0;
  std::vector<float> data;  // row-major, rows * cols
};

// The complete header (magic to '\n') of a rows x cols '<f4' C-order array.
std::string NpyFloat32Header(uint64_t rows, uint64_t cols);

// Writes (truncates) path. data holds rows * cols values, row-major. Throws
// std::runtime_error if the file cannot be written.
void WriteNpyFloat32(const std::string& path, const float* data, uint64_t rows, uint64_t cols);

// Reads a file of exactly that form: version 1.0 or 2.0, descr '<f4', fortran_order
// False, a 2-D shape, and exactly rows * cols * 4 data bytes. Throws std::runtime_error
// naming the path and the offending part otherwise.
NpyFloat32Array ReadNpyFloat32(const std::string& path);

}  // namespace bathyray
