// Frames in flight over the RenderStream RPC, robust to a lost server.
//
// Send() never waits for the network: a session thread opens the stream and writes the
// queued requests; a reader thread files results by sequence until the caller takes
// them (so nothing is held once taken). When the stream breaks (server killed,
// network gone), every frame in flight on it fails with the stream's status and is
// recorded as such; queued frames wait, and the session opens a new stream after a
// backoff, so a run survives a server that goes away and uses it again when it
// returns. A frame unanswered past its timeout fails with DEADLINE_EXCEEDED.
//
// Thread safety: all public members may be called from one producer thread; the
// internal threads synchronise through one mutex.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "bathyray/v1/render_service.pb.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

struct FrameStreamOptions {
  // Frames queued or in flight before Send() blocks (when block_when_full) or fails
  // the frame with RESOURCE_EXHAUSTED (when not: real-time pacing never waits).
  size_t window = 64;
  bool block_when_full = true;
  // A frame sent but unanswered for this long fails with DEADLINE_EXCEEDED.
  std::chrono::milliseconds frame_timeout{60000};
  // Wait before opening a new stream after one broke.
  std::chrono::milliseconds reconnect_backoff{250};
};

class FrameStream {
 public:
  using Clock = std::chrono::steady_clock;

  FrameStream(RenderConnection& connection, FrameStreamOptions options);
  // Fails what is still outstanding and stops the threads.
  ~FrameStream();
  FrameStream(const FrameStream&) = delete;
  FrameStream& operator=(const FrameStream&) = delete;

  // Queues one request; its sequence must not be in use.
  void Send(v1::RenderRequest request);
  // Files a result for `sequence` without sending anything (a frame that could not be
  // sent, e.g. during a scheduled server outage); it is taken like any other.
  void Fail(uint64_t sequence, int status_code, const std::string& message);
  // Moves the result of `sequence` into *result when it has arrived. *arrival is
  // when it did.
  bool TryTake(uint64_t sequence, v1::RenderResult* result, Clock::time_point* arrival);
  // Whether the result of `sequence` is in (TryTake would succeed).
  bool Arrived(uint64_t sequence) const;
  // Waits for the result of `sequence` (a frame that was sent or failed).
  void Take(uint64_t sequence, v1::RenderResult* result, Clock::time_point* arrival);
  // Frames queued or in flight.
  size_t outstanding() const;
  // Streams opened after the first (each after a break).
  uint64_t reconnects() const;

 private:
  struct ArrivedResult {
    v1::RenderResult result;
    Clock::time_point arrival;
  };
  void SessionLoop();
  void FileResult(v1::RenderResult result);
  void FailInFlight(int status_code, const std::string& message);
  void ExpireTimedOut();

  RenderConnection& connection_;
  const FrameStreamOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<v1::RenderRequest> queue_;
  // Sent on the current stream, unanswered: sequence -> time sent.
  std::map<uint64_t, Clock::time_point> in_flight_;
  std::map<uint64_t, ArrivedResult> arrived_;
  uint64_t streams_opened_ = 0;
  bool stopping_ = false;
  std::unique_ptr<grpc::ClientContext> context_;  // of the open stream, for cancel
  std::thread session_;
};

}  // namespace bathyray
