// The server's render workers: a fixed set of threads (one per core by default) that
// run every render, fed from one bounded queue. gRPC's threads only validate, hand a
// request over and wait (unary) or go on reading (streams), so the number of renders
// at once is the number of workers however many calls are open, and the memory held
// by waiting requests is bounded by the queue.
//
// Thread safety: all members may be called from any thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace bathyray {

class RenderWorkerPool {
 public:
  using Task = std::function<void()>;

  // threads 0 means one per core. max_queued: tasks waiting for a worker (not running).
  RenderWorkerPool(int threads, size_t max_queued);
  // Runs what is queued, then joins the workers.
  ~RenderWorkerPool();
  RenderWorkerPool(const RenderWorkerPool&) = delete;
  RenderWorkerPool& operator=(const RenderWorkerPool&) = delete;

  // Queues task unless max_queued tasks are already waiting (then false: the caller
  // answers RESOURCE_EXHAUSTED).
  bool TrySubmit(Task task);
  // Queues task, waiting for room (flow control for streams). Gives up and returns
  // false when give_up() turns true; it is polled while waiting.
  bool Submit(Task task, const std::function<bool()>& give_up);

  size_t queued() const;
  size_t running() const;
  // Wall seconds the workers have spent running tasks, summed over workers, since
  // start: busy fraction over an interval = delta / (delta_wall * threads()).
  double busy_seconds() const;
  int threads() const { return static_cast<int>(workers_.size()); }
  size_t max_queued() const { return max_queued_; }

 private:
  void WorkerLoop();

  const size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable room_ready_;
  std::deque<Task> queue_;
  size_t running_ = 0;
  bool stopping_ = false;
  std::atomic<uint64_t> busy_ns_{0};
  std::vector<std::thread> workers_;
};

}  // namespace bathyray
