// The rendered sensors of one vehicle in a run (echo-sounder, side-scan, multibeam,
// camera): frame k of a sensor is requested at t = start_s + k / rate_hz, on the first
// step at or after that time (run_clock.h), from the vehicle's pose then, on the run's
// frame stream; its result is written to the sensor's log (output/sensor_log.h) and
// given to the control port, in the sensor's time order, whenever it arrives.
// Scheduled faults: a dropout fails frames without rendering them, a stuck sensor
// repeats its last good frame (restamped), a render server loss fails every frame.
// A frame is late when it arrives more than its deadline after its time (real-time
// pacing only, see pacer.h).
//
// Sequence numbers: one per frame, taken from the run's counter as requested. Frame k
// is seeded MixSeed(seed, k).
//
// Not thread safe; one set per vehicle, called from the run's thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bathyray/v1/fault.pb.h"
#include "bathyray/v1/render_service.pb.h"
#include "bathyray/v1/sensors.pb.h"
#include "proto/vehicle_state.h"
#include "dynamics_client/mission/pacer.h"
#include "dynamics_client/mission/run_summary.h"
#include "dynamics_client/output/sensor_log.h"
#include "dynamics_client/transport/frame_stream.h"

namespace bathyray {

class ControlHook;

class RenderedSensorTracks {
 public:
  // control: told every frame; null: none.
  explicit RenderedSensorTracks(ControlHook* control) : control_(control) {}

  // Adds a sensor with its first frame at start_s and its log; returns its index.
  // frame_deadline_s: the scenario's (Pacing.frame_deadline_s), 0 for one frame
  // period. config must outlive this.
  size_t Add(const v1::SensorConfig& config, uint64_t seed, double start_s,
             double frame_deadline_s, std::unique_ptr<SensorLog> log);

  size_t size() const { return tracks_.size(); }
  const std::string& name(size_t i) const { return tracks_[i].config->name(); }

  // A scheduled fault on sensor i: dropout or stuck, or none (UNSPECIFIED).
  void SetFault(size_t i, v1::SensorFaultKind kind) { tracks_[i].fault = kind; }

  // Requests every frame due at t_s from the vehicle at `state`. server_down: a
  // scheduled outage; frames fail at once.
  void RequestDue(double t_s, double duration_s, const VehicleState& state,
                  const std::string& scene_id, bool server_down, uint64_t* sequence,
                  FrameStream* stream);
  // Writes every result that is in, in each sensor's time order, and counts it into
  // run; with wait, waits for all of them.
  void Collect(FrameStream* stream, const Pacer& pacer, bool wait, RunSummary* run);

  // Frames failed on purpose by scheduled faults (dropout, render server loss).
  uint64_t frames_faulted() const { return frames_faulted_; }

  // Closes sensor i's log (throws std::runtime_error when a write failed) and returns
  // its summary.
  SensorSummary Finish(size_t i) { return tracks_[i].log->Finish(); }

 private:
  struct Track {
    const v1::SensorConfig* config = nullptr;
    uint64_t seed = 0;
    std::string error_prefix;  // "NAME: "
    uint64_t next_frame = 0;
    double start_s = 0.0;
    double next_time_s = 0.0;
    double deadline_s = 0.0;  // simulated seconds a frame may take before it is late
    struct Pending {
      uint64_t sequence;
      double t_s;
      v1::Pose X_WB;  // the vehicle pose the frame was requested from
    };
    std::deque<Pending> pending;  // frames in flight, in time order
    std::unique_ptr<SensorLog> log;
    v1::SensorFaultKind fault = v1::SENSOR_FAULT_KIND_UNSPECIFIED;
    v1::RenderResult last_good;
    bool has_last_good = false;
  };

  // Requests (or fails, or repeats) one frame of track at t_s.
  void RequestFrame(Track& track, uint64_t seq, double t_s, const VehicleState& state,
                    const std::string& scene_id, bool server_down, FrameStream* stream);
  // Counts and logs one result of track's oldest frame.
  void LogFrame(Track& track, const Track::Pending& frame, bool late, v1::RenderResult& result,
            RunSummary* run);

  ControlHook* control_ = nullptr;
  std::vector<Track> tracks_;
  // Repeated frames of stuck sensors, by sequence, until collected.
  std::map<uint64_t, v1::RenderResult> stuck_results_;
  v1::RenderResult scratch_result_;
  uint64_t frames_faulted_ = 0;
};

}  // namespace bathyray
