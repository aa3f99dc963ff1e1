// The render service embedded in this process, loaded at run time from
// libbathyray_render_service.so (proto/render_service_module.h), so that the thin client
// links no renderer and a vehicle computer that only talks to a farm never needs one.
//
// The module is looked for, in order:
//   1. $BATHYRAY_RENDER_SERVICE_MODULE (the module's full path; nothing else is tried);
//   2. next to the running executable;
//   3. ../lib/bathyray/ relative to the executable (an installed layout);
//   4. the build tree's dynamics_client/ folder (tests and benchmarks run from the build).
// It stays loaded until the process exits (never dlclose'd: gRPC and Embree keep
// threads and thread-locals).
//
// Errors: std::runtime_error naming the module, where it was looked for and that
// --server HOST:PORT renders on a render_server instead; a module that cannot be
// loaded gives dlerror()'s text; one of another ABI version says so.
// Thread safety: Start once; Channel and WorkerBusy from any thread.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <grpcpp/channel.h>

namespace bathyray {

struct RenderServiceModuleApi;

class EmbeddedRenderService {
 public:
  // scene_budget_name: how the service's scene budget is named in its errors.
  explicit EmbeddedRenderService(const std::string& scene_budget_name);
  ~EmbeddedRenderService();
  EmbeddedRenderService(const EmbeddedRenderService&) = delete;
  EmbeddedRenderService& operator=(const EmbeddedRenderService&) = delete;

  std::shared_ptr<grpc::Channel> Channel() const;
  // Wall seconds the render workers spent rendering (summed) and their number.
  std::pair<double, int> WorkerBusy() const;
  const std::string& module_path() const { return module_path_; }

 private:
  const RenderServiceModuleApi* api_ = nullptr;
  void* service_ = nullptr;
  std::string module_path_;
};

// The paths tried for the module, in order (see above).
std::vector<std::string> RenderServiceModuleCandidates();

}  // namespace bathyray
