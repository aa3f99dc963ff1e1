// GLSL programs loaded from the shaders directory (one file per stage, shaders/NAME.vert
// and shaders/NAME.frag). Sources are read once at start-up (ShaderSources) and compiled
// in every GL context; compile and link errors are reported by file and line:
//   "shaders/water.frag:42:7: error: ..." (from Mesa's "0:42(7): error: ..." info log).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "render_server/camera/gl.h"

namespace bathyray {

class ShaderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ShaderSource {
  std::filesystem::path path;
  std::string text;
};

struct ShaderSources {
  ShaderSource water_vert, water_frag, bare_vert, bare_frag;
};

// The compiled-in default: the source tree's shaders/ folder.
std::filesystem::path DefaultShadersDir();

// Reads water.vert, water.frag, bare.vert, bare.frag from dir (empty: DefaultShadersDir()).
// Throws ShaderError naming the missing or unreadable file.
ShaderSources LoadShaderSources(const std::filesystem::path& dir);

// Rewrites Mesa/GLSL info-log lines "0:LINE(COL): msg" as "FILE:LINE:COL: msg".
std::string FormatShaderLog(const std::string& log, const std::string& file);

// Compiles and links a program in the current context; throws ShaderError with the
// formatted log on failure. defines ("#define NAME VALUE" lines) are inserted after each
// source's first line (its #version), followed by "#line 2" so that reported line
// numbers stay those of the file.
GLuint BuildProgram(const ShaderSource& vertex, const ShaderSource& fragment,
                    const std::string& defines = "");

}  // namespace bathyray
