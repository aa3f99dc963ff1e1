// The header of a PLY point file (one element, "vertex"), as the multibeam writers emit it:
//   ply
//   format FORMAT 1.0            ascii or binary_little_endian
//   comment COMMENT
//   element vertex COUNT
//   property TYPE NAME           one line per property, in order
//   end_header
// The caller writes the vertices after it, one per line (ascii) or packed in property
// order (binary). Thread safety: a pure function.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

namespace bathyray {

struct PlyProperty {
  std::string_view type;  // PLY scalar type: double, float, uint, ushort, uchar, ...
  std::string_view name;
};

std::string PlyVertexHeader(std::string_view format, std::string_view comment,
                            uint64_t vertex_count, std::initializer_list<PlyProperty> properties);

}  // namespace bathyray
