#include "dynamics_client/mission/rendered_sensor_tracks.h"

#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/mission/run_clock.h"
#include "dynamics_client/sensors/sensor_requests.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"

namespace bathyray {
namespace {

// A stuck frame keeps its content but carries the time it was (re)delivered.
void Restamp(double t_s, v1::RenderResult* result) {
  switch (result->sensor_case()) {
    case v1::RenderResult::kEchoSounder:
      result->mutable_echo_sounder()->set_t_s(t_s);
      break;
    case v1::RenderResult::kSideScan:
      result->mutable_side_scan()->set_t_s(t_s);
      break;
    case v1::RenderResult::kMultibeam:
      result->mutable_multibeam()->set_t_s(t_s);
      break;
    case v1::RenderResult::kCamera:
      result->mutable_camera()->set_t_s(t_s);
      break;
    case v1::RenderResult::kFls:
      result->mutable_fls()->set_t_s(t_s);
      break;
    case v1::RenderResult::kScanningSonar:
      result->mutable_scanning_sonar()->set_t_s(t_s);
      break;
    default:
      break;
  }
}

// A failed frame carries no sensor message: give it the sensor's kind and the frame's
// time, so its log row is where it belongs.
void StampFailedFrame(const v1::SensorConfig& config, double t_s, v1::RenderResult* result) {
  switch (config.spec_case()) {
    case v1::SensorConfig::kEchoSounder:
      result->mutable_echo_sounder()->set_t_s(t_s);
      break;
    case v1::SensorConfig::kSideScan:
      result->mutable_side_scan()->set_t_s(t_s);
      break;
    case v1::SensorConfig::kMultibeam:
      result->mutable_multibeam()->set_t_s(t_s);
      break;
    case v1::SensorConfig::kCamera:
      result->mutable_camera()->set_t_s(t_s);
      break;
    case v1::SensorConfig::kFls:
      result->mutable_fls()->set_t_s(t_s);
      break;
    case v1::SensorConfig::kMsis:
    case v1::SensorConfig::kProfiler:
      result->mutable_scanning_sonar()->set_t_s(t_s);
      break;
    default:
      break;
  }
}

}  // namespace

size_t RenderedSensorTracks::Add(const v1::SensorConfig& config, uint64_t seed, double start_s,
                                 double frame_deadline_s, std::unique_ptr<SensorLog> log) {
  Track track;
  track.config = &config;
  track.seed = seed;
  track.error_prefix = config.name() + ": ";
  track.deadline_s = frame_deadline_s > 0.0 ? frame_deadline_s : 1.0 / config.rate_hz();
  track.log = std::move(log);
  track.start_s = start_s;
  track.next_time_s = start_s;
  tracks_.push_back(std::move(track));
  return tracks_.size() - 1;
}

void RenderedSensorTracks::RequestDue(double t_s, double duration_s, const VehicleState& state,
                                      const std::string& scene_id, bool server_down,
                                      uint64_t* sequence, FrameStream* stream) {
  for (Track& track : tracks_) {
    while (IsDue(track.next_time_s, t_s, duration_s)) {
      RequestFrame(track, (*sequence)++, t_s, state, scene_id, server_down, stream);
      ++track.next_frame;
      track.next_time_s =
          track.start_s + static_cast<double>(track.next_frame) / track.config->rate_hz();
    }
  }
}

void RenderedSensorTracks::RequestFrame(Track& track, uint64_t seq, double t_s,
                                        const VehicleState& state, const std::string& scene_id,
                                        bool server_down, FrameStream* stream) {
  track.pending.push_back({seq, t_s, {}});
  ToProto(MakeTransform(state.p_WB_W_m, state.q_WB), &track.pending.back().X_WB);
  if (track.fault == v1::SENSOR_FAULT_STUCK && track.has_last_good) {
    v1::RenderResult stuck = track.last_good;
    stuck.set_sequence(seq);
    Restamp(t_s, &stuck);
    stuck_results_[seq] = std::move(stuck);
  } else if (track.fault == v1::SENSOR_FAULT_DROPOUT) {
    stream->Fail(seq, grpc::StatusCode::UNAVAILABLE,
                 "sensor dropout (scheduled fault); frame not rendered");
    ++frames_faulted_;
  } else if (server_down) {
    stream->Fail(seq, grpc::StatusCode::UNAVAILABLE,
                 "render server lost (scheduled fault); frame not rendered");
    ++frames_faulted_;
  } else {
    v1::FrameContext context;
    context.set_scene_id(scene_id);
    ToProto(MakeTransform(state.p_WB_W_m, state.q_WB), context.mutable_vehicle_pose_ned());
    context.set_seed(MixSeed(track.seed, track.next_frame));
    context.set_t_s(t_s);
    v1::RenderRequest request;
    request.set_sequence(seq);
    FillSensorRequest(*track.config, context, &request, track.next_frame);
    stream->Send(std::move(request));
  }
}

void RenderedSensorTracks::Collect(FrameStream* stream, const Pacer& pacer, bool wait,
                                   RunSummary* run) {
  FrameStream::Clock::time_point arrival;
  for (Track& track : tracks_) {
    while (!track.pending.empty()) {
      const Track::Pending& front = track.pending.front();
      v1::RenderResult& result = scratch_result_;
      if (auto stuck = stuck_results_.find(front.sequence); stuck != stuck_results_.end()) {
        result = std::move(stuck->second);
        stuck_results_.erase(stuck);
        arrival = FrameStream::Clock::now();
      } else if (wait) {
        stream->Take(front.sequence, &result, &arrival);
      } else if (!stream->TryTake(front.sequence, &result, &arrival)) {
        break;
      }
      LogFrame(track, front, pacer.IsLate(front.t_s, track.deadline_s, arrival), result, run);
      track.pending.pop_front();
    }
  }
}

void RenderedSensorTracks::LogFrame(Track& track, const Track::Pending& frame, bool late,
                                v1::RenderResult& result, RunSummary* run) {
  if (result.sensor_case() == v1::RenderResult::SENSOR_NOT_SET) {
    StampFailedFrame(*track.config, frame.t_s, &result);
  }
  if (result.status_code() != 0) {
    CountFailedFrame(frame.sequence, track.error_prefix, result.status_message(), run);
  } else {
    ++run->frames_ok;
    if (track.fault != v1::SENSOR_FAULT_STUCK) {
      track.last_good = result;
      track.has_last_good = true;
    }
  }
  if (late) ++run->frames_late;
  track.log->AddWithVehiclePose(result, late, frame.X_WB);
  if (control_ != nullptr) {
    control_->OnFrame(track.config->name(), frame.t_s, frame.sequence, late, result);
  }
}

}  // namespace bathyray
