#include "render_server/scene/scene_store.h"

#include <algorithm>
#include <exception>
#include <utility>

#include "render_server/scene/scene_builder.h"

namespace bathyray {

SceneStore::SceneStore(std::filesystem::path terrains_dir, size_t max_scenes, uint64_t max_bytes,
                       SceneStoreOptions options)
    : terrains_dir_(std::move(terrains_dir)),
      max_scenes_(max_scenes),
      max_bytes_(max_bytes),
      options_(std::move(options)) {
  if (max_scenes_ == 0) throw std::invalid_argument("SceneStore: max_scenes must be >= 1, got 0");
  if (max_bytes_ == 0) throw std::invalid_argument("SceneStore: max_bytes must be >= 1, got 0");
}

SceneStore::~SceneStore() = default;

SceneStore::Reservation& SceneStore::Reservation::operator=(Reservation&& other) noexcept {
  if (this != &other) {
    Release();
    store_ = std::exchange(other.store_, nullptr);
    bytes_ = std::exchange(other.bytes_, 0);
  }
  return *this;
}

void SceneStore::Reservation::Release() {
  if (store_ == nullptr) return;
  {
    std::lock_guard lock(store_->mutex_);
    store_->bytes_reserved_ -= bytes_;
  }
  store_ = nullptr;
  bytes_ = 0;
}

bool SceneStore::MakeRoomLocked(uint64_t bytes, std::vector<std::string>* evicted_ids) {
  while (bytes_held_ + bytes_reserved_ + bytes > max_bytes_ && !lru_.empty()) {
    auto victim = scenes_.find(lru_.back());
    bytes_held_ -= victim->second.bytes;
    evicted_ids->push_back(victim->first);
    scenes_.erase(victim);
    lru_.pop_back();
  }
  return bytes_held_ + bytes_reserved_ + bytes <= max_bytes_;
}

SceneStore::Reservation SceneStore::ReserveEvicting(uint64_t bytes, const std::string& what,
                                                    std::vector<std::string>* evicted_ids) {
  if (bytes > max_bytes_) {
    throw SceneStoreFull(what + "; the scene budget is " + FormatBytes(max_bytes_) + " (" +
                         options_.budget_name + ")");
  }
  if (options_.ceiling != nullptr) {
    const std::string refused = options_.ceiling->Check(bytes, what);
    if (!refused.empty()) throw SceneStoreFull(refused);
  }
  std::lock_guard lock(mutex_);
  if (!MakeRoomLocked(bytes, evicted_ids)) {
    throw SceneStoreFull(what + ", but " + FormatBytes(bytes_reserved_) +
                         " of the scene budget of " + FormatBytes(max_bytes_) + " (" + options_.budget_name +
                         ") is promised to uploads and builds in progress; try again when they are done");
  }
  bytes_reserved_ += bytes;
  return Reservation(this, bytes);
}

SceneStore::Reservation SceneStore::Reserve(uint64_t bytes, const std::string& what) {
  std::vector<std::string> evicted_ids;
  Reservation reservation = ReserveEvicting(bytes, what, &evicted_ids);
  NotifyEvicted(evicted_ids);
  return reservation;
}

std::shared_ptr<const Scene> SceneStore::Load(v1::SceneDescription scene,
                                              const std::string& expected_id) {
  ResolveSceneFiles(terrains_dir_, &scene);
  const std::string error = ValidateSceneDescription(scene);
  if (!error.empty()) throw SceneInputError(error);
  const std::string id = ComputeSceneId(scene);
  if (!expected_id.empty() && expected_id != id) {
    throw SceneHashMismatch("scene_id", expected_id, id);
  }

  std::promise<std::shared_ptr<const Scene>> promise;
  SceneFuture pending;
  {
    std::lock_guard lock(mutex_);
    if (auto held = FindLocked(id)) return held;
    auto it = building_.find(id);
    if (it != building_.end()) {
      pending = it->second;
    } else {
      building_.emplace(id, promise.get_future().share());
    }
  }
  if (pending.valid()) return pending.get();  // rethrows the builder's error

  std::vector<std::string> evicted_ids;
  std::shared_ptr<const Scene> built = BuildAndInsert(scene, id, &promise, &evicted_ids);
  NotifyEvicted(evicted_ids);
  return built;
}

std::shared_ptr<const Scene> SceneStore::BuildAndInsert(
    const v1::SceneDescription& scene, const std::string& id,
    std::promise<std::shared_ptr<const Scene>>* promise, std::vector<std::string>* evicted_ids) {
  std::shared_ptr<const Scene> built;
  try {
    // Estimate, admit, then allocate: the build reserves its peak before it parses.
    const SceneMemoryEstimate estimate = EstimateSceneMemory(scene, options_.camera_contexts);
    const uint64_t peak_bytes = std::max(estimate.build_bytes, estimate.held_bytes);
    const std::string what = estimate.largest_file + ": " +
                             (estimate.largest_shape.empty() ? "the scene needs" : estimate.largest_shape + " need") +
                             " about " + FormatBytes(peak_bytes) + " to build";
    Reservation build = ReserveEvicting(peak_bytes, what, evicted_ids);
    built = BuildScene(scene);
    const uint64_t bytes = built->memory_bytes() + estimate.camera_bytes;
    std::lock_guard lock(mutex_);
    // The build's reservation becomes the held scene's bytes.
    bytes_reserved_ -= build.bytes_;
    build.store_ = nullptr;
    while (!lru_.empty() &&
           (bytes_held_ + bytes_reserved_ + bytes > max_bytes_ || scenes_.size() + 1 > max_scenes_)) {
      auto victim = scenes_.find(lru_.back());
      bytes_held_ -= victim->second.bytes;
      evicted_ids->push_back(victim->first);
      scenes_.erase(victim);
      lru_.pop_back();
    }
    lru_.push_front(id);
    scenes_.emplace(id, Entry{built, bytes, lru_.begin()});
    bytes_held_ += bytes;
    building_.erase(id);
  } catch (...) {
    {
      std::lock_guard lock(mutex_);
      building_.erase(id);
    }
    promise->set_exception(std::current_exception());
    throw;
  }
  promise->set_value(built);
  return built;
}

void SceneStore::NotifyEvicted(const std::vector<std::string>& evicted_ids) const {
  if (evicted_ids.empty()) return;
  std::function<void(const std::string&)> listener;
  {
    std::lock_guard lock(mutex_);
    listener = eviction_listener_;
  }
  if (!listener) return;
  for (const std::string& id : evicted_ids) listener(id);
}

std::shared_ptr<const Scene> SceneStore::FindLocked(const std::string& scene_id) const {
  auto it = scenes_.find(scene_id);
  if (it == scenes_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru_position);
  return it->second.scene;
}

std::shared_ptr<const Scene> SceneStore::Find(const std::string& scene_id) const {
  std::lock_guard lock(mutex_);
  return FindLocked(scene_id);
}

std::vector<v1::SceneInfo> SceneStore::List() const {
  std::lock_guard lock(mutex_);
  std::vector<v1::SceneInfo> infos;
  infos.reserve(scenes_.size());
  for (const auto& [id, entry] : scenes_) infos.push_back(entry.scene->info());
  return infos;
}

uint64_t SceneStore::bytes_held() const {
  std::lock_guard lock(mutex_);
  return bytes_held_;
}

uint64_t SceneStore::bytes_reserved() const {
  std::lock_guard lock(mutex_);
  return bytes_reserved_;
}

size_t SceneStore::size() const {
  std::lock_guard lock(mutex_);
  return scenes_.size();
}

void SceneStore::SetEvictionListener(std::function<void(const std::string& scene_id)> listener) {
  std::lock_guard lock(mutex_);
  eviction_listener_ = std::move(listener);
}

}  // namespace bathyray
