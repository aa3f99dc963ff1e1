// When a render should stop early: its deadline passed or its caller went away. The
// service installs a stop condition on the worker thread for the duration of one
// request (ScopedRenderStop); the renderers call CheckRenderStop() between ray batches,
// which throws RenderStopped so the request ends with DEADLINE_EXCEEDED or CANCELLED
// instead of finishing work nobody will read. Without an installed condition
// CheckRenderStop() is a no-op, so the renderers stay usable outside the service.
//
// Thread safety: the condition is per thread; cancelled() may be set from any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <stdexcept>

namespace bathyray {

struct RenderStopCondition {
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline = Clock::time_point::max();
  // Set by whoever learns the caller is gone (stream cancelled, server draining).
  const std::atomic<bool>* cancelled = nullptr;
};

class RenderStopped : public std::runtime_error {
 public:
  RenderStopped(bool deadline_exceeded, const char* what)
      : std::runtime_error(what), deadline_exceeded_(deadline_exceeded) {}
  bool deadline_exceeded() const { return deadline_exceeded_; }

 private:
  bool deadline_exceeded_;
};

// Installs `condition` on the calling thread until destroyed (not nestable).
class ScopedRenderStop {
 public:
  explicit ScopedRenderStop(const RenderStopCondition& condition);
  ~ScopedRenderStop();
  ScopedRenderStop(const ScopedRenderStop&) = delete;
  ScopedRenderStop& operator=(const ScopedRenderStop&) = delete;
};

// Throws RenderStopped when the calling thread's condition says stop.
void CheckRenderStop();

// Rays traced between two checks: a check reads the clock (~20 ns), a batch of this
// many rays takes ~100 µs, so checking costs well under 0.1 %.
inline constexpr size_t kRaysPerStopCheck = 1024;

}  // namespace bathyray
