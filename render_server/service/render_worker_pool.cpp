#include "render_server/service/render_worker_pool.h"

#include <algorithm>
#include <chrono>

namespace bathyray {

RenderWorkerPool::RenderWorkerPool(int threads, size_t max_queued)
    : max_queued_(std::max<size_t>(1, max_queued)) {
  const int n = threads > 0 ? threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  workers_.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

RenderWorkerPool::~RenderWorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

bool RenderWorkerPool::TrySubmit(Task task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() >= max_queued_) return false;
    queue_.push_back(std::move(task));
  }
  work_ready_.notify_one();
  return true;
}

bool RenderWorkerPool::Submit(Task task, const std::function<bool()>& give_up) {
  {
    std::unique_lock lock(mutex_);
    while (!stopping_ && queue_.size() >= max_queued_) {
      if (give_up()) return false;
      room_ready_.wait_for(lock, std::chrono::milliseconds(50));
    }
    if (stopping_) return false;
    queue_.push_back(std::move(task));
  }
  work_ready_.notify_one();
  return true;
}

size_t RenderWorkerPool::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

size_t RenderWorkerPool::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

double RenderWorkerPool::busy_seconds() const {
  return static_cast<double>(busy_ns_.load(std::memory_order_relaxed)) * 1e-9;
}

void RenderWorkerPool::WorkerLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, nothing left
    Task task = std::move(queue_.front());
    queue_.pop_front();
    ++running_;
    lock.unlock();
    room_ready_.notify_one();
    const auto started = std::chrono::steady_clock::now();
    task();  // tasks catch their own exceptions (the service's Guard)
    busy_ns_.fetch_add(static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                 std::chrono::steady_clock::now() - started)
                                                 .count()),
                       std::memory_order_relaxed);
    task = nullptr;
    lock.lock();
    --running_;
  }
}

}  // namespace bathyray
