#include "render_server/camera/camera_context_pool.h"

#include <algorithm>

namespace bathyray {

CameraContextPool::CameraContextPool(ShaderSources shaders, int size)
    : shaders_(std::move(shaders)), size_(size > 0 ? size : 2) {
  renderers_.push_back(std::make_unique<CameraRenderer>(shaders_));
  gl_renderer_ = renderers_.back()->context().renderer() + ", OpenGL " +
                 renderers_.back()->context().version();
  free_.push_back(renderers_.back().get());
}

CameraContextPool::~CameraContextPool() = default;

CameraContextPool::Lease::~Lease() {
  renderer_->Release();
  pool_->Return(renderer_);
}

std::unique_ptr<CameraContextPool::Lease> CameraContextPool::Acquire() {
  CameraRenderer* renderer = nullptr;
  {
    std::unique_lock lock(mutex_);
    if (free_.empty() && static_cast<int>(renderers_.size()) < size_) {
      // Build outside the lock would let two threads race past the size check; the
      // build takes tens of milliseconds once per context, so it is done under it.
      renderers_.push_back(std::make_unique<CameraRenderer>(shaders_));
      free_.push_back(renderers_.back().get());
    }
    available_.wait(lock, [&] { return !free_.empty(); });
    renderer = free_.back();
    free_.pop_back();
  }
  try {
    renderer->MakeCurrent();
  } catch (...) {
    Return(renderer);
    throw;
  }
  return std::make_unique<Lease>(this, renderer);
}

void CameraContextPool::Return(CameraRenderer* renderer) {
  {
    std::lock_guard lock(mutex_);
    free_.push_back(renderer);
  }
  available_.notify_one();
}

std::shared_ptr<const TiledGeometry> CameraContextPool::Geometry(const Scene& scene) {
  std::lock_guard lock(geometry_mutex_);
  auto it = geometry_.find(scene.id());
  if (it != geometry_.end()) {
    geometry_order_.erase(std::find(geometry_order_.begin(), geometry_order_.end(), scene.id()));
    geometry_order_.push_back(scene.id());
    return it->second;
  }
  auto built = BuildTiledGeometry(scene);
  if (geometry_order_.size() >= kMaxCachedScenes) {
    geometry_.erase(geometry_order_.front());
    geometry_order_.erase(geometry_order_.begin());
  }
  geometry_.emplace(scene.id(), built);
  geometry_order_.push_back(scene.id());
  return built;
}

void CameraContextPool::Forget(const std::string& scene_id) {
  std::lock_guard lock(geometry_mutex_);
  if (geometry_.erase(scene_id) == 0) return;
  geometry_order_.erase(std::find(geometry_order_.begin(), geometry_order_.end(), scene_id));
}

}  // namespace bathyray
