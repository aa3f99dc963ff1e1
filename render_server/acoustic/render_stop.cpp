#include "render_server/acoustic/render_stop.h"

namespace bathyray {
namespace {

thread_local const RenderStopCondition* current_stop = nullptr;

}  // namespace

ScopedRenderStop::ScopedRenderStop(const RenderStopCondition& condition) {
  current_stop = &condition;
}

ScopedRenderStop::~ScopedRenderStop() { current_stop = nullptr; }

void CheckRenderStop() {
  const RenderStopCondition* stop = current_stop;
  if (stop == nullptr) return;
  if (stop->cancelled != nullptr && stop->cancelled->load(std::memory_order_relaxed)) {
    throw RenderStopped(false, "request cancelled");
  }
  if (stop->deadline != RenderStopCondition::Clock::time_point::max() &&
      RenderStopCondition::Clock::now() >= stop->deadline) {
    throw RenderStopped(true, "deadline exceeded");
  }
}

}  // namespace bathyray
