#include "dynamics_client/transport/embedded_render_service.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "proto/render_service_module.h"
#include "proto/sibling_tool.h"

namespace bathyray {
namespace {

std::string JoinLines(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text.append("\n  ").append(item);
  return text;
}

}  // namespace

std::vector<std::string> RenderServiceModuleCandidates() {
  if (const char* env = std::getenv(kRenderServiceModuleEnv); env != nullptr && env[0] != '\0') {
    return {env};
  }
  std::vector<std::string> paths;
  const std::filesystem::path exe_dir = ExecutableDir();
  if (!exe_dir.empty()) {
    paths.push_back((exe_dir / kRenderServiceModuleFile).string());
    paths.push_back((exe_dir / ".." / "lib" / "bathyray" / kRenderServiceModuleFile).lexically_normal().string());
  }
  const std::string build_path =
      (std::filesystem::path(BATHYRAY_RENDER_SERVICE_MODULE_DIR) / kRenderServiceModuleFile).string();
  if (paths.empty() || paths.front() != build_path) paths.push_back(build_path);
  return paths;
}

EmbeddedRenderService::EmbeddedRenderService(const std::string& scene_budget_name) {
  const std::vector<std::string> candidates = RenderServiceModuleCandidates();
  void* handle = nullptr;
  std::string load_error;
  for (const std::string& path : candidates) {
    if (access(path.c_str(), F_OK) != 0) continue;
    handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* message = dlerror();
      load_error = message != nullptr ? message : path + ": cannot be loaded";
      break;
    }
    module_path_ = path;
    break;
  }
  if (handle == nullptr) {
    if (!load_error.empty()) {
      throw std::runtime_error("the embedded render service " + std::string(kRenderServiceModuleFile) +
                               " cannot be loaded: " + load_error +
                               "; pass --server HOST:PORT to render on a render_server instead");
    }
    throw std::runtime_error(
        std::string("the embedded render service needs ") + kRenderServiceModuleFile +
        ", which is not installed (looked for:" + JoinLines(candidates) + "\n; set " +
        kRenderServiceModuleEnv + " to its path), or pass --server HOST:PORT to render on a "
        "render_server instead");
  }
  const auto api_fn =
      reinterpret_cast<BathyrayRenderServiceApiFn>(dlsym(handle, kRenderServiceModuleSymbol));
  if (api_fn == nullptr) {
    throw std::runtime_error(module_path_ + " is not a render service module (no " +
                             kRenderServiceModuleSymbol + "); pass --server HOST:PORT instead");
  }
  api_ = api_fn();
  if (api_ == nullptr || api_->abi_version != kRenderServiceModuleAbi) {
    throw std::runtime_error(module_path_ + " has module ABI " +
                             std::to_string(api_ == nullptr ? 0 : api_->abi_version) + ", this client needs " +
                             std::to_string(kRenderServiceModuleAbi) + ": install matching builds");
  }
  EmbeddedServiceOptions options;
  options.scene_budget_name = scene_budget_name.c_str();
  char error[1024] = {0};
  service_ = api_->start(&options, error, sizeof error);
  if (service_ == nullptr) throw std::runtime_error(error[0] != '\0' ? error : "embedded render service failed to start");
}

EmbeddedRenderService::~EmbeddedRenderService() {
  if (service_ != nullptr) api_->stop(service_);
}

std::shared_ptr<grpc::Channel> EmbeddedRenderService::Channel() const {
  std::shared_ptr<grpc::Channel> channel;
  api_->channel(service_, &channel);
  return channel;
}

std::pair<double, int> EmbeddedRenderService::WorkerBusy() const {
  double busy_seconds = 0.0;
  int threads = 0;
  api_->worker_busy(service_, &busy_seconds, &threads);
  return {busy_seconds, threads};
}

}  // namespace bathyray
