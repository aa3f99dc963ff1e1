// The server's scene cache, content-addressed: scenes by id (the SHA-256 of their
// content, ComputeSceneId), bounded by a count and a memory budget, evicted least
// recently used first. Loading a scene whose id is held returns the held one; concurrent
// loads of the same new content wait for one build.
//
// Eviction only drops the store's reference: a request still holding the scene's
// shared_ptr keeps it alive, so bytes_held() counts what the store holds, not what the
// process holds. Memory per scene is Scene::memory_bytes() (an estimate, see scene.h).
//
// Admission: memory is promised before it is allocated. A new scene is estimated from
// its files' headers and counts (EstimateSceneMemory, scene_memory_estimate.h) and its
// build reserves that estimate; an upload being assembled reserves its bytes (Reserve).
// Held scenes, builds and uploads in progress count against the one budget together, so
// ten concurrent uploads cannot add up past it; held scenes are evicted to make room,
// reservations are not. What does not fit gets SceneStoreFull (RESOURCE_EXHAUSTED) with
// the file, its dimensions and the budget, before anything is parsed. With a
// MemoryCeiling (process_memory.h) every reservation is also checked against the
// process's own memory limit.
//
// Thread safety: all methods may be called concurrently. The eviction listener is
// called outside the store's lock, on the thread whose Load evicted.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "render_server/scene/process_memory.h"
#include "render_server/scene/scene.h"
#include "render_server/scene/scene_bundle.h"
#include "render_server/scene/scene_memory_estimate.h"

namespace bathyray {

// One scene needs more memory than the store's whole budget (RESOURCE_EXHAUSTED).
class SceneStoreFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SceneStoreOptions {
  // The OpenGL contexts that may each hold a copy of a scene's camera geometry; counted in
  // every scene's estimate.
  int camera_contexts = 0;
  // Checked with every reservation when set; must outlive the store.
  const MemoryCeiling* ceiling = nullptr;
  // How the budget is set, for messages ("--scene-cache-mb").
  std::string budget_name = "--scene-cache-mb";
};

class SceneStore {
 public:
  // terrains_dir: where scene files given by name are read ("" = none). Holds at most
  // max_scenes scenes and max_bytes of memory: held scenes (Scene::memory_bytes() plus
  // their camera geometry's estimate) and reservations together. Throws
  // std::invalid_argument when max_scenes or max_bytes is 0.
  SceneStore(std::filesystem::path terrains_dir, size_t max_scenes,
             uint64_t max_bytes = 4ull << 30, SceneStoreOptions options = {});
  ~SceneStore();

  // Bytes promised to work in progress; returned to the budget when it ends. Movable.
  class Reservation {
   public:
    Reservation() = default;
    Reservation(Reservation&& other) noexcept { *this = std::move(other); }
    Reservation& operator=(Reservation&& other) noexcept;
    ~Reservation() { Release(); }
    uint64_t bytes() const { return bytes_; }
    void Release();

   private:
    friend class SceneStore;
    Reservation(SceneStore* store, uint64_t bytes) : store_(store), bytes_(bytes) {}
    SceneStore* store_ = nullptr;
    uint64_t bytes_ = 0;
  };

  // Promises bytes to the work `what` describes, with its size (the error's start, e.g.
  // "scene_upload of 12.0 MiB needs about 24.0 MiB to assemble"), evicting
  // least recently used scenes to make room. Throws SceneStoreFull when bytes exceed the
  // whole budget, when reservations already hold too much of it, or when the memory
  // ceiling refuses.
  Reservation Reserve(uint64_t bytes, const std::string& what);

  // Resolves, validates, hashes and (if new) builds the scene, evicting least recently
  // used scenes to make room; a held scene becomes the most recently used. Throws the
  // errors of scene_builder.h, SceneError from the file parsers, SceneHashMismatch when
  // expected_id is not empty and differs from the computed id, SceneStoreFull when the
  // scene alone is larger than max_bytes.
  std::shared_ptr<const Scene> Load(v1::SceneDescription scene,
                                    const std::string& expected_id = "");

  // nullptr when the id is not held. A found scene becomes the most recently used.
  std::shared_ptr<const Scene> Find(const std::string& scene_id) const;
  // Held scenes' infos, by id. Leaves the LRU order alone.
  std::vector<v1::SceneInfo> List() const;

  // Memory of the held scenes (memory_bytes() plus their camera estimate); with
  // bytes_reserved() <= max_bytes() at all times.
  uint64_t bytes_held() const;
  // Bytes promised to uploads and builds in progress.
  uint64_t bytes_reserved() const;
  // Number of held scenes; <= max_scenes().
  size_t size() const;
  uint64_t max_bytes() const { return max_bytes_; }
  size_t max_scenes() const { return max_scenes_; }

  // Called with each evicted scene's id, after the eviction, outside the lock. Replaces
  // any earlier listener; an empty function removes it.
  void SetEvictionListener(std::function<void(const std::string& scene_id)> listener);

 private:
  struct Entry {
    std::shared_ptr<const Scene> scene;
    uint64_t bytes = 0;
    std::list<std::string>::iterator lru_position;
  };
  using SceneFuture = std::shared_future<std::shared_ptr<const Scene>>;

  // Requires mutex_. The held scene (now most recently used) or nullptr.
  std::shared_ptr<const Scene> FindLocked(const std::string& scene_id) const;
  // Estimates, admits and builds the scene registered in building_ under id, inserts it
  // (evicting to make room, the ids into *evicted_ids) and fulfils *promise with it or
  // with the error.
  std::shared_ptr<const Scene> BuildAndInsert(const v1::SceneDescription& scene,
                                              const std::string& id,
                                              std::promise<std::shared_ptr<const Scene>>* promise,
                                              std::vector<std::string>* evicted_ids);
  // Requires mutex_. Evicts least recently used scenes until bytes more fit beside the
  // held and reserved bytes (or nothing is left to evict); true when they fit.
  bool MakeRoomLocked(uint64_t bytes, std::vector<std::string>* evicted_ids);
  Reservation ReserveEvicting(uint64_t bytes, const std::string& what,
                              std::vector<std::string>* evicted_ids);
  void NotifyEvicted(const std::vector<std::string>& evicted_ids) const;

  std::filesystem::path terrains_dir_;
  size_t max_scenes_;
  uint64_t max_bytes_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> scenes_;
  // Most recently used first. Find() reorders it, hence mutable.
  mutable std::list<std::string> lru_;
  uint64_t bytes_held_ = 0;
  uint64_t bytes_reserved_ = 0;
  SceneStoreOptions options_;
  // Builds in progress, so concurrent loads of one scene share one build.
  std::map<std::string, SceneFuture> building_;
  std::function<void(const std::string&)> eviction_listener_;
};

}  // namespace bathyray
