// One OSMesa (llvmpipe) OpenGL core-profile context. A context is used by one thread at
// a time: MakeCurrent binds it to the calling thread, Release unbinds it so another
// thread may take it. Rendering goes to framebuffer objects, never to the OSMesa buffer.
//
// Throws std::runtime_error when OSMesa cannot create a GL >= 3.3 core context.
#pragma once

#include <array>
#include <string>

#include "render_server/camera/gl.h"

namespace bathyray {

class OsMesaContext {
 public:
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void MakeCurrent();
  void Release();
  // GL_RENDERER and GL_VERSION of the context (valid after the first MakeCurrent).
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }

 private:
  OSMesaContext context_ = nullptr;
  std::array<unsigned char, 4 * 4> dummy_buffer_{};  // OSMesa needs a buffer to bind
  std::string renderer_;
  std::string version_;
};

}  // namespace bathyray
