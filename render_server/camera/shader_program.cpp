#include "render_server/camera/shader_program.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#ifndef BATHYRAY_SHADERS_DIR
#error "BATHYRAY_SHADERS_DIR must name the source tree's shaders/ folder"
#endif

namespace bathyray {
namespace {

ShaderSource Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ShaderError("camera shaders: cannot read '" + path.string() + "'");
  std::ostringstream os;
  os << in.rdbuf();
  return {path, os.str()};
}

std::string InfoLog(GLuint object, bool program) {
  GLint length = 0;
  if (program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::vector<char> log(static_cast<size_t>(std::max(length, 1)));
  if (program) {
    glGetProgramInfoLog(object, length, nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, length, nullptr, log.data());
  }
  return std::string(log.data());
}

GLuint Compile(GLenum stage, const ShaderSource& source, const std::string& defines) {
  const GLuint shader = glCreateShader(stage);
  std::string full = source.text;
  if (!defines.empty()) {
    const size_t eol = full.find('\n');
    const size_t at = eol == std::string::npos ? full.size() : eol + 1;
    full.insert(at, defines + "#line 2\n");
  }
  const char* text = full.c_str();
  const GLint length = static_cast<GLint>(full.size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = FormatShaderLog(InfoLog(shader, false), source.path.string());
    glDeleteShader(shader);
    throw ShaderError("camera shaders: " + source.path.string() + " does not compile:\n" + log);
  }
  return shader;
}

}  // namespace

std::filesystem::path DefaultShadersDir() { return BATHYRAY_SHADERS_DIR; }

ShaderSources LoadShaderSources(const std::filesystem::path& dir_in) {
  const std::filesystem::path dir = dir_in.empty() ? DefaultShadersDir() : dir_in;
  if (!std::filesystem::is_directory(dir)) {
    throw ShaderError("camera shaders: '" + dir.string() + "' is not a directory");
  }
  return {Read(dir / "water.vert"), Read(dir / "water.frag"), Read(dir / "bare.vert"),
          Read(dir / "bare.frag")};
}

std::string FormatShaderLog(const std::string& log, const std::string& file) {
  static const std::regex kMesaLine(R"(^\s*(\d+):(\d+)\((\d+)\):\s*(.*)$)");
  std::istringstream in(log);
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::smatch m;
    if (std::regex_match(line, m, kMesaLine)) {
      out << file << ":" << m[2] << ":" << m[3] << ": " << m[4] << "\n";
    } else {
      out << file << ": " << line << "\n";
    }
  }
  return out.str();
}

GLuint BuildProgram(const ShaderSource& vertex, const ShaderSource& fragment,
                    const std::string& defines) {
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex, defines);
  GLuint fs = 0;
  try {
    fs = Compile(GL_FRAGMENT_SHADER, fragment, defines);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = InfoLog(program, true);
    glDeleteProgram(program);
    throw ShaderError("camera shaders: " + vertex.path.string() + " + " +
                      fragment.path.string() + " do not link:\n" + log);
  }
  return program;
}

}  // namespace bathyray
