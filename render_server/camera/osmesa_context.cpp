#include "render_server/camera/osmesa_context.h"

#include <stdexcept>

namespace bathyray {

OsMesaContext::OsMesaContext() {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context_ == nullptr) {
    throw std::runtime_error("camera: OSMesaCreateContextAttribs failed to create an OpenGL 3.3 "
                             "core context (is Mesa's llvmpipe available?)");
  }
  MakeCurrent();
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  renderer_ = renderer ? renderer : "?";
  version_ = version ? version : "?";
  Release();
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void OsMesaContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(context_, dummy_buffer_.data(), GL_UNSIGNED_BYTE, 2, 2)) {
    throw std::runtime_error("camera: OSMesaMakeCurrent failed");
  }
}

void OsMesaContext::Release() { OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0); }

}  // namespace bathyray
