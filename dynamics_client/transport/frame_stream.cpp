#include "dynamics_client/transport/frame_stream.h"

#include <algorithm>
#include <utility>

#include <grpcpp/grpcpp.h>

namespace bathyray {
namespace {

// Upload slices carry sequences with the top bit set: never a frame's.
constexpr uint64_t kUploadSequenceBit = 1ull << 63;
// Uploads one stream may make (a scene evicted mid-run is uploaded again).
constexpr int kMaxUploadsPerStream = 3;
constexpr auto kPollInterval = std::chrono::milliseconds(100);
constexpr auto kFirstStreamLifetime = std::chrono::milliseconds(250);

}  // namespace

FrameStream::FrameStream(RenderConnection& connection, FrameStreamOptions options)
    : connection_(connection), options_(std::move(options)) {
  const size_t lanes = std::max<size_t>(1, options_.lanes > 0 ? options_.lanes
                                                             : connection_.suggested_lanes());
  lane_window_ = std::max<size_t>(1, (options_.window + lanes - 1) / lanes);
  lanes_.reserve(lanes);
  for (size_t i = 0; i < lanes; ++i) {
    lanes_.push_back(std::make_unique<Lane>());
    lanes_.back()->index = i;
    lanes_.back()->lifetime = std::min(options_.stream_lifetime, kFirstStreamLifetime);
  }
  for (auto& lane : lanes_) {
    Lane* raw = lane.get();
    lane->thread = std::thread([this, raw] { LaneLoop(raw); });
  }
}

FrameStream::~FrameStream() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (auto& lane : lanes_) lane->thread.join();
}

void FrameStream::Abort() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopping_ = true;
  aborted_ = true;
  queue_.clear();
  for (auto& lane : lanes_) {
    if (lane->context) lane->context->TryCancel();
  }
  changed_.notify_all();
}

void FrameStream::Send(v1::RenderRequest request) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto full = [&] { return queue_.size() + in_flight_.size() >= options_.window; };
  if (full()) {
    if (!options_.block_when_full) {
      FailLocked(request.sequence(), grpc::StatusCode::RESOURCE_EXHAUSTED,
                 "client window of " + std::to_string(options_.window) +
                     " frames in flight is full; frame not sent");
      return;
    }
    changed_.wait(lock, [&] { return !full(); });
  }
  const uint64_t sequence = request.sequence();
  queue_[sequence] = Pending{std::move(request), Clock::now(), 0};
  lock.unlock();
  changed_.notify_all();
}

void FrameStream::FailLocked(uint64_t sequence, int status_code, const std::string& message) {
  v1::RenderResult result;
  result.set_sequence(sequence);
  result.set_status_code(status_code);
  result.set_status_message(message);
  arrived_[sequence] = ArrivedResult{std::move(result), Clock::now()};
}

void FrameStream::Fail(uint64_t sequence, int status_code, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    FailLocked(sequence, status_code, message);
  }
  changed_.notify_all();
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
  return reconnects_;
}

uint64_t FrameStream::resent() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return resent_;
}

uint64_t FrameStream::uploads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return uploads_;
}

void FrameStream::FileLocked(uint64_t sequence, v1::RenderResult result) {
  arrived_[sequence] = ArrivedResult{std::move(result), Clock::now()};
}

void FrameStream::FileResult(Lane* lane, v1::RenderResult result) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if ((result.sequence() & kUploadSequenceBit) != 0) {
      // An upload's answer. A failed upload shows in the frames that still miss the
      // scene afterwards (they fail once the lane's uploads are used up).
      return;
    }
    auto it = in_flight_.find(result.sequence());
    // Not ours any more: it timed out, or was re-sent after this lane's stream broke.
    if (it == in_flight_.end() || it->second.lane != lane->index) return;
    InFlight& frame = it->second;
    const bool missing_scene = !result.missing_scene_id().empty() && options_.scene &&
                               result.missing_scene_id() == options_.scene->scene_id;
    bool send_again = false;
    if (missing_scene) {
      if (lane->upload_wanted || frame.write_index < lane->upload_write_index) {
        send_again = true;  // an upload is on its way, or was sent after this frame
      } else if (lane->uploads_on_stream < kMaxUploadsPerStream) {
        lane->upload_wanted = true;
        send_again = true;
      }
    }
    --lane->in_flight;
    if (send_again) {
      Pending pending = std::move(frame.pending);
      --pending.attempts;  // not a failure of the frame
      in_flight_.erase(it);
      queue_[result.sequence()] = std::move(pending);
    } else {
      const uint64_t sequence = result.sequence();
      in_flight_.erase(it);
      FileLocked(sequence, std::move(result));
    }
  }
  changed_.notify_all();
}

void FrameStream::RequeueInFlight(Lane* lane, int status_code, const std::string& message) {
  for (auto it = in_flight_.begin(); it != in_flight_.end();) {
    if (it->second.lane != lane->index) {
      ++it;
      continue;
    }
    Pending pending = std::move(it->second.pending);
    const uint64_t sequence = it->first;
    it = in_flight_.erase(it);
    if (pending.attempts >= options_.max_attempts) {
      FailLocked(sequence, status_code,
                 "render stream ended before the result, " +
                     std::to_string(pending.attempts) + " attempts: " + message);
    } else {
      queue_[sequence] = std::move(pending);
      ++resent_;
    }
  }
  lane->in_flight = 0;
}

// Called with mutex_ held: frames past their timeout fail (sent ones cancel their
// lane's stream, so that a hung server is replaced by a new stream).
void FrameStream::ExpireTimedOutLocked() {
  const Clock::time_point now = Clock::now();
  const std::string message =
      "no result within " + std::to_string(options_.frame_timeout.count()) + " ms";
  for (auto it = in_flight_.begin(); it != in_flight_.end();) {
    if (now - it->second.pending.queued < options_.frame_timeout) {
      ++it;
      continue;
    }
    Lane* lane = lanes_[it->second.lane].get();
    --lane->in_flight;
    if (lane->context) lane->context->TryCancel();
    FailLocked(it->first, grpc::StatusCode::DEADLINE_EXCEEDED, message);
    it = in_flight_.erase(it);
  }
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (now - it->second.queued < options_.frame_timeout) {
      ++it;
      continue;
    }
    FailLocked(it->first, grpc::StatusCode::DEADLINE_EXCEEDED, message + " (never answered)");
    it = queue_.erase(it);
  }
}

bool FrameStream::RunStream(Lane* lane, std::unique_lock<std::mutex>& lock) {
  lane->context = std::make_unique<grpc::ClientContext>();
  connection_.PrepareContext(lane->context.get());
  lane->writes = 0;
  lane->upload_write_index = 0;
  lane->uploads_on_stream = 0;
  lane->upload_wanted = false;
  lane->reader_done = false;
  grpc::ClientContext* context = lane->context.get();
  const Clock::time_point opened = Clock::now();
  const bool recycle = options_.stream_lifetime.count() > 0 && !connection_.embedded();
  lock.unlock();
  auto stream = connection_.stub().RenderStream(context);
  std::thread reader([&] {
    v1::RenderResult result;
    while (stream->Read(&result)) FileResult(lane, std::move(result));
    {
      std::lock_guard<std::mutex> reader_lock(mutex_);
      lane->reader_done = true;
    }
    changed_.notify_all();
  });

  bool broken = false;
  bool closing = false;  // graceful end: no new frames, then WritesDone
  uint64_t upload_sequence = kUploadSequenceBit;
  lock.lock();
  while (true) {
    changed_.wait_for(lock, kPollInterval, [&] {
      return lane->reader_done || stopping_ || lane->upload_wanted ||
             (closing && lane->in_flight == 0) ||
             (!closing && lane->in_flight < lane_window_ && !queue_.empty());
    });
    ExpireTimedOutLocked();
    if (lane->reader_done) {
      broken = true;
      break;
    }
    if (recycle && !closing && Clock::now() - opened > lane->lifetime) {
      closing = true;
      lane->lifetime = std::min(options_.stream_lifetime, 2 * lane->lifetime);
    }
    if (stopping_ && queue_.empty() && (lane->in_flight == 0 || aborted_)) break;
    if (closing && lane->in_flight == 0) break;
    if (lane->upload_wanted && options_.scene) {
      lane->upload_wanted = false;
      ++lane->uploads_on_stream;
      ++uploads_;
      lane->upload_write_index = ++lane->writes;
      const std::shared_ptr<const SceneBundle> scene = options_.scene;
      lock.unlock();
      bool written = true;
      v1::RenderRequest request;
      for (const v1::SceneUploadChunk& chunk : scene->chunks) {
        request.set_sequence(++upload_sequence);
        *request.mutable_scene_upload() = chunk;
        if (!(written = stream->Write(request))) break;
      }
      lock.lock();
      if (!written) {
        broken = true;
        break;
      }
      continue;
    }
    if (closing || lane->in_flight >= lane_window_ || queue_.empty()) continue;
    auto next = queue_.begin();
    const uint64_t sequence = next->first;
    Pending pending = std::move(next->second);
    queue_.erase(next);
    ++pending.attempts;
    // The server stops work nobody will wait for.
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        options_.frame_timeout - (Clock::now() - pending.queued));
    pending.request.set_timeout_ms(static_cast<uint32_t>(std::max<int64_t>(1, left.count())));
    v1::RenderRequest request = pending.request;  // the map entry may go while we write
    in_flight_[sequence] = InFlight{std::move(pending), lane->index, ++lane->writes};
    ++lane->in_flight;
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
  lock.lock();
  if (!status.ok()) broken = true;
  RequeueInFlight(lane, status.ok() ? grpc::StatusCode::UNAVAILABLE : status.error_code(),
                  status.ok() ? std::string("stream closed") : status.error_message());
  lane->context.reset();
  return broken;
}

void FrameStream::LaneLoop(Lane* lane) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) break;  // stopping, nothing left to send
    const bool broken = RunStream(lane, lock);
    changed_.notify_all();  // re-queued frames are for the other lanes too
    if (!broken) continue;
    ++reconnects_;
    if (stopping_) {
      // Nobody will wait for a new stream: fail what is still queued.
      for (const auto& [sequence, pending] : queue_) {
        FailLocked(sequence, grpc::StatusCode::UNAVAILABLE, "render stream lost while stopping");
      }
      queue_.clear();
      changed_.notify_all();
      break;
    }
    changed_.wait_for(lock, options_.reconnect_backoff, [&] { return stopping_; });
  }
}

}  // namespace bathyray
