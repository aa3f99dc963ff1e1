#include "proto/ply_header.h"

namespace bathyray {

std::string PlyVertexHeader(std::string_view format, std::string_view comment,
                            uint64_t vertex_count, std::initializer_list<PlyProperty> properties) {
  std::string header = "ply\nformat ";
  header += format;
  header += " 1.0\ncomment ";
  header += comment;
  header += "\nelement vertex ";
  header += std::to_string(vertex_count);
  header += '\n';
  for (const PlyProperty& property : properties) {
    header += "property ";
    header += property.type;
    header += ' ';
    header += property.name;
    header += '\n';
  }
  header += "end_header\n";
  return header;
}

}  // namespace bathyray
