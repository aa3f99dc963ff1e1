#include "dynamics_client/transport/frame_stream.h"

#include <utility>

#include <grpcpp/grpcpp.h>

namespace bathyray {

FrameStream::FrameStream(RenderConnection& connection, FrameStreamOptions options)
    : connection_(connection), options_(options) {
  session_ = std::thread([this] { SessionLoop(); });
}

FrameStream::~FrameStream() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  session_.join();
}

void FrameStream::Send(v1::RenderRequest request) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto full = [&] { return queue_.size() + in_flight_.size() >= options_.window; };
  if (full()) {
    if (!options_.block_when_full) {
      v1::RenderResult result;
      result.set_sequence(request.sequence());
      result.set_status_code(grpc::StatusCode::RESOURCE_EXHAUSTED);
      result.set_status_message("client window of " + std::to_string(options_.window) +
                                " frames in flight is full; frame not sent");
      arrived_[request.sequence()] = ArrivedResult{std::move(result), Clock::now()};
      return;
    }
    changed_.wait(lock, [&] { return !full(); });
  }
  queue_.push_back(std::move(request));
  lock.unlock();
  changed_.notify_all();
}

void FrameStream::Fail(uint64_t sequence, int status_code, const std::string& message) {
  v1::RenderResult result;
  result.set_sequence(sequence);
  result.set_status_code(status_code);
  result.set_status_message(message);
  std::lock_guard<std::mutex> lock(mutex_);
  arrived_[sequence] = ArrivedResult{std::move(result), Clock::now()};
}

bool FrameStream::TryTake(uint64_t sequence, v1::RenderResult* result,
                          Clock::time_point* arrival) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = arrived_.find(sequence);
  if (it == arrived_.end()) return false;
  *result = std::move(it->second.result);
  if (arrival) *arrival = it->second.arrival;
  arrived_.erase(it);
  return true;
}

bool FrameStream::Arrived(uint64_t sequence) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return arrived_.count(sequence) > 0;
}

void FrameStream::Take(uint64_t sequence, v1::RenderResult* result, Clock::time_point* arrival) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return arrived_.count(sequence) > 0; });
  auto it = arrived_.find(sequence);
  *result = std::move(it->second.result);
  if (arrival) *arrival = it->second.arrival;
  arrived_.erase(it);
  lock.unlock();
  changed_.notify_all();
}

size_t FrameStream::outstanding() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size() + in_flight_.size();
}

uint64_t FrameStream::reconnects() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return streams_opened_ > 0 ? streams_opened_ - 1 : 0;
}

void FrameStream::FileResult(v1::RenderResult result) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A frame already failed (timed out, stream broken) keeps its failure.
    if (in_flight_.erase(result.sequence()) == 0) return;
    const uint64_t sequence = result.sequence();
    arrived_[sequence] = ArrivedResult{std::move(result), Clock::now()};
  }
  changed_.notify_all();
}

void FrameStream::FailInFlight(int status_code, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point now = Clock::now();
    for (const auto& [sequence, sent] : in_flight_) {
      v1::RenderResult result;
      result.set_sequence(sequence);
      result.set_status_code(status_code);
      result.set_status_message(message);
      arrived_[sequence] = ArrivedResult{std::move(result), now};
    }
    in_flight_.clear();
  }
  changed_.notify_all();
}

// Called with mutex_ held: frames past their timeout fail, and the stream is
// cancelled so that a hung server is replaced by a new stream.
void FrameStream::ExpireTimedOut() {
  const Clock::time_point now = Clock::now();
  bool expired = false;
  for (auto it = in_flight_.begin(); it != in_flight_.end();) {
    if (now - it->second < options_.frame_timeout) {
      ++it;
      continue;
    }
    v1::RenderResult result;
    result.set_sequence(it->first);
    result.set_status_code(grpc::StatusCode::DEADLINE_EXCEEDED);
    result.set_status_message("no result within " +
                              std::to_string(options_.frame_timeout.count()) + " ms");
    arrived_[it->first] = ArrivedResult{std::move(result), now};
    it = in_flight_.erase(it);
    expired = true;
  }
  if (expired && context_) context_->TryCancel();
}

void FrameStream::SessionLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) break;  // stopping, nothing left to send

    context_ = std::make_unique<grpc::ClientContext>();
    ++streams_opened_;
    grpc::ClientContext* context = context_.get();
    lock.unlock();
    auto stream = connection_.stub().RenderStream(context);
    bool reader_done = false;
    std::thread reader([&] {
      v1::RenderResult result;
      while (stream->Read(&result)) FileResult(std::move(result));
      {
        std::lock_guard<std::mutex> reader_lock(mutex_);
        reader_done = true;
      }
      changed_.notify_all();
    });

    bool broken = false;
    lock.lock();
    while (true) {
      changed_.wait_for(lock, std::chrono::milliseconds(100),
                        [&] { return reader_done || stopping_ || !queue_.empty(); });
      ExpireTimedOut();
      if (reader_done) {
        broken = true;
        break;
      }
      if (queue_.empty()) {
        if (stopping_ && in_flight_.empty()) break;
        continue;
      }
      v1::RenderRequest request = std::move(queue_.front());
      queue_.pop_front();
      in_flight_[request.sequence()] = Clock::now();
      lock.unlock();
      changed_.notify_all();  // room in the window
      const bool written = stream->Write(request);
      lock.lock();
      if (!written) {
        broken = true;
        break;
      }
    }
    lock.unlock();
    if (!broken) stream->WritesDone();
    reader.join();
    const grpc::Status status = stream->Finish();
    FailInFlight(status.ok() ? grpc::StatusCode::UNAVAILABLE : status.error_code(),
                 "render stream ended before the result: " +
                     (status.ok() ? std::string("stream closed") : status.error_message()));
    lock.lock();
    context_.reset();
    if (stopping_ && broken) {
      // Nobody will wait for a new stream: fail what is still queued.
      const Clock::time_point now = Clock::now();
      for (const v1::RenderRequest& request : queue_) {
        v1::RenderResult result;
        result.set_sequence(request.sequence());
        result.set_status_code(grpc::StatusCode::UNAVAILABLE);
        result.set_status_message("render stream lost while stopping");
        arrived_[request.sequence()] = ArrivedResult{std::move(result), now};
      }
      queue_.clear();
      break;
    }
    if (broken) {
      changed_.wait_for(lock, options_.reconnect_backoff, [&] { return stopping_; });
    }
  }
}

}  // namespace bathyray
