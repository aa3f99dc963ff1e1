// What the libFuzzer harnesses count as a finding besides a crash, a sanitizer report, a
// hang (-timeout) or too much memory (-rss_limit_mb, -malloc_limit_mb):
//   - an exception other than the one the entry point documents (RunGuarded);
//   - an error message that does not name its source, or (for what the server sends) is
//     not UTF-8: server messages travel in proto3 string fields (RenderResult.status_message),
//     which must hold UTF-8, and the design promises that every error names the file or
//     field (CheckErrorMessage);
//   - a loader result that breaks the TriangleMesh contract: a non-finite vertex or a
//     triangle index out of range (CheckMesh).
// A finding prints one line starting "bathyray fuzz finding:" and aborts, so libFuzzer
// saves the input as a crash reproducer.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include "render_server/scene/triangle_mesh.h"

namespace bathyray::fuzz {

[[noreturn]] inline void Finding(std::string_view what) {
  std::fprintf(stderr, "bathyray fuzz finding: %.*s\n", static_cast<int>(what.size()), what.data());
  std::abort();
}

// Strict UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF), as protobuf
// checks proto3 strings.
inline bool IsUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned low = 0x80, high = 0xBF;  // allowed range of the second byte
    if (lead < 0x80) {
      ++i;
      continue;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;
      if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;
      if (lead == 0xF4) high = 0x8F;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    if (byte(i + 1) < low || byte(i + 1) > high) return false;
    for (std::size_t k = 2; k < length; ++k) {
      if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return false;
    }
    i += length;
  }
  return true;
}

// The message must start with `source` (the file name, or the field path) and, unless it
// only ever reaches a terminal (require_utf8 false), be UTF-8.
inline void CheckErrorMessage(std::string_view message, std::string_view source, bool require_utf8 = true) {
  if (require_utf8 && !IsUtf8(message)) Finding("error message is not UTF-8: " + std::string(message));
  if (message.substr(0, source.size()) != source) {
    Finding("error message does not start with '" + std::string(source) + "': " + std::string(message));
  }
}

// Runs body(); an exception of type Allowed has its message checked against source (see
// CheckErrorMessage), any other exception is a finding.
template <typename Allowed, typename Body>
void RunGuarded(std::string_view source, Body&& body, bool require_utf8 = true) {
  try {
    body();
  } catch (const Allowed& e) {
    CheckErrorMessage(e.what(), source, require_utf8);
  } catch (const std::exception& e) {
    Finding(std::string("undocumented exception ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    Finding("undocumented exception of a type not derived from std::exception");
  }
}

// The TriangleMesh contract every reader's output must meet.
inline void CheckMesh(const TriangleMesh& mesh, std::string_view who) {
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    if (!mesh.vertices_m[i].allFinite()) {
      Finding(std::string(who) + ": vertex " + std::to_string(i) + " is not finite");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const uint32_t index : mesh.triangles[t]) {
      if (index >= mesh.vertices_m.size()) {
        Finding(std::string(who) + ": triangle " + std::to_string(t) + " has vertex index " +
                std::to_string(index) + " of " + std::to_string(mesh.vertices_m.size()));
      }
    }
  }
}

}  // namespace bathyray::fuzz
