// The embedded render service as a run-time module. The thin dynamics_client links no
// renderer: with no --server it loads libbathyray_render_service.so (Embree, OSMesa,
// CGAL, OpenCV and the service) and talks to it through gRPC's in-process channel, the
// same RenderService stub it uses for remote servers.
//
// The module exports one C symbol, bathyray_render_service_api(), returning a table of
// functions. Both sides link the same shared libgrpc++, libprotobuf and
// libbathyray_schema.so (the generated messages), so a grpc::Channel made inside the
// module is used directly by the caller. abi_version changes whenever the table does;
// a loader refuses a module with another version.
//
// Thread safety: start and stop are called once each, from one thread; channel and
// worker_busy may be called from any thread while the service runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include <grpcpp/channel.h>

namespace bathyray {

inline constexpr uint32_t kRenderServiceModuleAbi = 1;
inline constexpr const char* kRenderServiceModuleFile = "libbathyray_render_service.so";
// Full path of the module, overriding the search (render_service_loader.h).
inline constexpr const char* kRenderServiceModuleEnv = "BATHYRAY_RENDER_SERVICE_MODULE";
inline constexpr const char* kRenderServiceModuleSymbol = "bathyray_render_service_api";

struct EmbeddedServiceOptions {
  // How the embedded service's scene budget is named in its errors.
  const char* scene_budget_name = "";
};

struct RenderServiceModuleApi {
  uint32_t abi_version;
  // Starts an in-process service; nullptr with a message in error[0..error_size) when it
  // cannot start.
  void* (*start)(const EmbeddedServiceOptions* options, char* error, size_t error_size);
  // A new in-process channel to the service.
  void (*channel)(void* service, std::shared_ptr<grpc::Channel>* channel);
  // Wall seconds the render workers spent rendering (summed) and their number.
  void (*worker_busy)(void* service, double* busy_seconds, int* threads);
  // Drains and stops the service; `service` is invalid afterwards.
  void (*stop)(void* service);
};

}  // namespace bathyray

extern "C" {
using BathyrayRenderServiceApiFn = const bathyray::RenderServiceModuleApi* (*)();
}
