// Frames in flight over several RenderStream calls ("lanes") on one channel, robust
// to a lost server and spread over every server of a farm.
//
// The channel balances calls with gRPC's round_robin policy, so each lane's stream
// lands on one server and the lanes together cover all of them. Send() never waits
// for the network: lane threads take queued requests, lowest sequence first, and
// keep up to window/lanes of them in flight each; a reader per lane files results by
// sequence until the caller takes them, so a caller that takes frames in sequence
// order gets every frame once, in order.
//
// When a stream breaks (server killed, drained, network gone), the frames in flight
// on it go back to the queue and are sent again on the other lanes (so elsewhere);
// the broken lane opens a new stream after a backoff, which round_robin puts on a
// server that is up. Lanes also end their streams gracefully every stream_lifetime,
// so a server that comes back takes work again. A frame is sent at most
// max_attempts times; a frame unanswered past frame_timeout since it was first
// queued fails with DEADLINE_EXCEEDED (and the server is told the same deadline).
//
// Scenes travel by hash: when a server answers a frame with missing_scene_id, the
// lane uploads the scene bundle on the same stream (same server) and sends the
// frame again.
//
// Thread safety: all public members may be called from one producer thread; the
// internal threads synchronise through one mutex.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bathyray/v1/render_service.pb.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

// A scene as the lanes upload it: its id and its bundle in chunks.
struct SceneBundle {
  std::string scene_id;
  std::vector<v1::SceneUploadChunk> chunks;
};

struct FrameStreamOptions {
  // Frames queued or in flight before Send() blocks (when block_when_full) or fails
  // the frame with RESOURCE_EXHAUSTED (when not: real-time pacing never waits).
  size_t window = 64;
  bool block_when_full = true;
  // Concurrent streams; 0: the connection's suggestion (two per server).
  size_t lanes = 0;
  // A frame unanswered this long after it was queued fails with DEADLINE_EXCEEDED.
  std::chrono::milliseconds frame_timeout{60000};
  // Wait before opening a new stream after one broke.
  std::chrono::milliseconds reconnect_backoff{250};
  // A lane ends its stream gracefully after this long and opens a new one, so load
  // spreads again over servers that came back (the first streams live 250 ms, then
  // twice as long each time up to this). 0: never.
  std::chrono::milliseconds stream_lifetime{5000};
  // Sends of one frame (the first and the re-sends after broken streams).
  int max_attempts = 5;
  // Uploaded to a server that lacks the frames' scene. Null: frames fail NOT_FOUND.
  std::shared_ptr<const SceneBundle> scene;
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
  // Gives up on every frame not yet answered: drops the queue and cancels the open
  // streams, so the destructor returns at once (a run that was interrupted). Frames
  // not taken are lost; no call but the destructor may follow.
  void Abort();
  // Frames queued or in flight.
  size_t outstanding() const;
  // Streams opened again after one broke.
  uint64_t reconnects() const;
  // Frames sent again after the stream they were on broke.
  uint64_t resent() const;
  // Scene bundles uploaded to servers that lacked the scene.
  uint64_t uploads() const;
  size_t lanes() const { return lanes_.size(); }

 private:
  struct Pending {
    v1::RenderRequest request;
    Clock::time_point queued;
    int attempts = 0;
  };
  struct InFlight {
    Pending pending;
    size_t lane = 0;
    // Position among what the lane wrote on its current stream.
    uint64_t write_index = 0;
  };
  struct ArrivedResult {
    v1::RenderResult result;
    Clock::time_point arrival;
  };
  struct Lane {
    size_t index = 0;
    std::unique_ptr<grpc::ClientContext> context;  // of the open stream, for cancel
    size_t in_flight = 0;
    uint64_t writes = 0;
    // write_index of the latest upload on this stream (0: none yet), uploads made.
    uint64_t upload_write_index = 0;
    int uploads_on_stream = 0;
    bool upload_wanted = false;
    bool reader_done = false;
    // This stream's lifetime: short at first, doubling up to stream_lifetime. A new
    // channel sends every early call to the first server that connects; short first
    // streams spread the lanes over all servers within about a second.
    std::chrono::milliseconds lifetime{0};
    std::thread thread;
  };

  void LaneLoop(Lane* lane);
  // One stream's life; returns whether it broke (rather than ended gracefully).
  bool RunStream(Lane* lane, std::unique_lock<std::mutex>& lock);
  void FileResult(Lane* lane, v1::RenderResult result);
  // Puts the lane's in-flight frames back in the queue (or fails those out of attempts).
  void RequeueInFlight(Lane* lane, int status_code, const std::string& message);
  void FileLocked(uint64_t sequence, v1::RenderResult result);
  void FailLocked(uint64_t sequence, int status_code, const std::string& message);
  void ExpireTimedOutLocked();

  RenderConnection& connection_;
  const FrameStreamOptions options_;
  size_t lane_window_ = 1;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<uint64_t, Pending> queue_;  // by sequence: re-sent frames keep their place
  std::map<uint64_t, InFlight> in_flight_;
  std::map<uint64_t, ArrivedResult> arrived_;
  uint64_t reconnects_ = 0;
  uint64_t resent_ = 0;
  uint64_t uploads_ = 0;
  bool stopping_ = false;
  bool aborted_ = false;
  std::vector<std::unique_ptr<Lane>> lanes_;
};

}  // namespace bathyray
