// The render workers' OpenGL contexts: up to `size` CameraRenderers (one OSMesa context
// each), lent to one request thread at a time. The first context is created, and the
// shaders compiled in it, when the pool is built, so a broken shader fails start-up;
// the others are created on first demand. Also holds the process-wide tiled geometry of
// each scene (built once, shared by every context).
//
// Measured on a 2-core machine (bench/camera_bench.cpp): two contexts in one process
// gain little over one once tiles are culled (llvmpipe's rasteriser threads are shared
// per process), so the default size is 2 and more throughput comes from more processes.
//
// Thread safety: all methods may be called concurrently.
#pragma once

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "render_server/camera/camera_renderer.h"
#include "render_server/scene/scene.h"

namespace bathyray {

class CameraContextPool {
 public:
  // Throws ShaderError when a shader does not compile, std::runtime_error when OSMesa
  // cannot create a context. size 0 means 2.
  CameraContextPool(ShaderSources shaders, int size);
  ~CameraContextPool();

  // A renderer whose context is current on the calling thread until the lease ends.
  class Lease {
   public:
    Lease(CameraContextPool* pool, CameraRenderer* renderer) : pool_(pool), renderer_(renderer) {}
    ~Lease();
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    CameraRenderer& renderer() { return *renderer_; }

   private:
    CameraContextPool* pool_;
    CameraRenderer* renderer_;
  };

  // Blocks until a context is free.
  std::unique_ptr<Lease> Acquire();

  // The scene's tiled geometry, built on first use (concurrent callers for the same
  // scene wait for one build). Keeps the most recent kMaxCachedScenes scenes.
  std::shared_ptr<const TiledGeometry> Geometry(const Scene& scene);
  // Drops the scene's geometry (the scene store evicted it): it is freed once no frame
  // holds it, and each context frees its copy at its next frame (CameraRenderer).
  void Forget(const std::string& scene_id);

  int size() const { return size_; }
  const std::string& gl_renderer() const { return gl_renderer_; }

 private:
  void Return(CameraRenderer* renderer);

  ShaderSources shaders_;
  int size_;
  std::string gl_renderer_;
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<std::unique_ptr<CameraRenderer>> renderers_;
  std::vector<CameraRenderer*> free_;

  std::mutex geometry_mutex_;
  std::map<std::string, std::shared_ptr<const TiledGeometry>> geometry_;
  std::vector<std::string> geometry_order_;
};

inline constexpr size_t kMaxCachedScenes = 8;

}  // namespace bathyray
