// libbathyray_render_service.so: the render service loaded by dynamics_client when it
// renders in its own process (proto/render_service_module.h). Only
// bathyray_render_service_api is exported (render_service_module.map).
#include <cstdio>
#include <exception>
#include <memory>

#include "proto/render_service_module.h"
#include "render_server/service/render_server_runner.h"
#include "render_server/service/render_worker_pool.h"

namespace bathyray {
namespace {

void* Start(const EmbeddedServiceOptions* options, char* error, size_t error_size) {
  try {
    RenderServerOptions server_options;  // in-process only
    if (options != nullptr && options->scene_budget_name != nullptr &&
        options->scene_budget_name[0] != '\0') {
      server_options.scene_budget_name = options->scene_budget_name;
    }
    return new RenderServer(server_options);
  } catch (const std::exception& e) {
    if (error != nullptr && error_size > 0) std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}

void Channel(void* service, std::shared_ptr<grpc::Channel>* channel) {
  *channel = static_cast<RenderServer*>(service)->InProcessChannel();
}

void WorkerBusy(void* service, double* busy_seconds, int* threads) {
  const RenderWorkerPool& pool = static_cast<RenderServer*>(service)->service().pool();
  *busy_seconds = pool.busy_seconds();
  *threads = pool.threads();
}

void Stop(void* service) { delete static_cast<RenderServer*>(service); }

constexpr RenderServiceModuleApi kApi{kRenderServiceModuleAbi, &Start, &Channel, &WorkerBusy,
                                      &Stop};

}  // namespace
}  // namespace bathyray

extern "C" __attribute__((visibility("default"))) const bathyray::RenderServiceModuleApi*
bathyray_render_service_api() {
  return &bathyray::kApi;
}
