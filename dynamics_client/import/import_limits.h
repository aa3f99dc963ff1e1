// Bounds on what the importers read, checked before a reader sees the bytes. The
// third-party readers hold far more than their input while parsing (Coin builds a scene
// graph of about 40 times a VRML file's size, Assimp and pugixml a few times theirs), and
// none of them can be asked beforehand how much, so the file's size is the estimate:
// a file over the bound gets an error naming it, its size and the bound.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace bathyray {

// Largest VRML, mesh or XML file an importer reads (NEPTUNE's and SubSim's own worlds
// are a few MiB at most).
inline constexpr std::size_t kMaxImportFileBytes = 64u << 20;

// Throws std::invalid_argument "FILE: N bytes; ..." when content is over the bound.
inline void CheckImportFileSize(const std::string& content, const std::string& file, const char* reader) {
  if (content.size() <= kMaxImportFileBytes) return;
  throw std::invalid_argument(file + ": " + std::to_string(content.size()) + " bytes; " + reader +
                              " holds many times its input while reading, so files of at most " +
                              std::to_string(kMaxImportFileBytes >> 20) + " MiB are imported");
}

}  // namespace bathyray
