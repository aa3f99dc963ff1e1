#include "dynamics_client/mission/internal_sensor_tracks.h"

#include <algorithm>

#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/mission/run_clock.h"
#include "proto/random.h"

namespace bathyray {

size_t InternalSensorTracks::Add(const v1::SensorConfig& config, uint64_t seed,
                                 const std::string& base_path) {
  Track track;
  track.config = &config;
  track.seed = seed;
  track.error_prefix = config.name() + " ray: ";
  track.sensor = MakeInternalSensor(config, seed);
  track.csv = std::make_unique<CsvWriter>(base_path + ".csv", track.sensor->CsvHeader());
  if (config.has_dvl()) {
    track.altitude_column = track.sensor->ColumnIndex("altitude_m");
    track.bottom_lock_column = track.sensor->ColumnIndex("bottom_lock");
  }
  if (config.has_contact()) track.collision_column = track.sensor->ColumnIndex("collision");
  track.summary.name = config.name();
  track.summary.kind = std::string(
      v1::SensorConfig::GetDescriptor()->FindFieldByNumber(config.spec_case())->name());
  tracks_.push_back(std::move(track));
  return tracks_.size() - 1;
}

void InternalSensorTracks::SetFault(size_t i, v1::SensorFaultKind kind) {
  InternalSensor& sensor = *tracks_[i].sensor;
  sensor.ForceDropout(kind == v1::SENSOR_FAULT_DROPOUT);
  sensor.ForceStuck(kind == v1::SENSOR_FAULT_STUCK);
}

bool InternalSensorTracks::AnyDue(double t_s, double duration_s) const {
  return std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& track) {
    return IsDue(track.next_time_s, t_s, duration_s);
  });
}

void InternalSensorTracks::RequestDue(const TrueMotion& motion, double duration_s,
                                      const std::string& scene_id, bool server_down,
                                      uint64_t* sequence, FrameStream* stream) {
  for (Track& track : tracks_) {
    while (IsDue(track.next_time_s, motion.t_s, duration_s)) {
      if (!track.sensor->NeedsRays()) {
        Record(track, motion, {});
      } else {
        RequestRays(track, motion, scene_id, server_down, sequence, stream);
      }
      ++track.next_frame;
      track.next_time_s = static_cast<double>(track.next_frame) / track.config->rate_hz();
    }
  }
}

void InternalSensorTracks::RequestRays(Track& track, const TrueMotion& motion,
                                       const std::string& scene_id, bool server_down,
                                       uint64_t* sequence, FrameStream* stream) {
  track.sensor->Rays(motion, &rays_);
  const uint64_t first = *sequence;
  for (size_t r = 0; r < rays_.size(); ++r) {
    const uint64_t seq = (*sequence)++;
    if (server_down) {
      stream->Fail(seq, grpc::StatusCode::UNAVAILABLE,
                   "render server lost (scheduled fault); ray not traced");
      ++frames_faulted_;
      continue;
    }
    v1::RenderRequest request;
    request.set_sequence(seq);
    v1::EchoSounderRequest* echo = request.mutable_echo_sounder();
    MakeEchoSounderRayRequest(rays_[r], echo->mutable_spec(),
                              echo->mutable_context()->mutable_vehicle_pose_ned());
    echo->mutable_context()->set_scene_id(scene_id);
    echo->mutable_context()->set_seed(MixSeed(MixSeed(track.seed, track.next_frame), r));
    echo->mutable_context()->set_t_s(motion.t_s);
    stream->Send(std::move(request));
  }
  track.pending.push_back({motion, first, rays_.size()});
}

void InternalSensorTracks::Collect(FrameStream* stream, bool wait, RunSummary* run) {
  for (Track& track : tracks_) {
    while (!track.pending.empty()) {
      const Track::Pending& front = track.pending.front();
      if (!wait) {
        bool all_in = true;
        for (size_t r = 0; r < front.ray_count && all_in; ++r) {
          all_in = stream->Arrived(front.first_sequence + r);
        }
        if (!all_in) break;
      }
      TakeRays(front, track, stream, run);
      Record(track, front.motion, ranges_m_);
      track.pending.pop_front();
    }
  }
}

void InternalSensorTracks::TakeRays(const Track::Pending& sample, const Track& track,
                                    FrameStream* stream, RunSummary* run) {
  FrameStream::Clock::time_point arrival;
  ranges_m_.assign(sample.ray_count, std::nullopt);
  for (size_t r = 0; r < sample.ray_count; ++r) {
    v1::RenderResult& result = scratch_result_;
    stream->Take(sample.first_sequence + r, &result, &arrival);
    if (result.status_code() == 0 && result.echo_sounder().has_return()) {
      ranges_m_[r] = result.echo_sounder().range_m();
    }
    // Rays are traced for the sensor; they count as frames of the run.
    if (result.status_code() == 0) {
      ++run->frames_ok;
    } else {
      CountFailedFrame(sample.first_sequence + r, track.error_prefix, result.status_message(),
                       run);
    }
  }
}

void InternalSensorTracks::Record(Track& track, const TrueMotion& motion,
                                  std::span<const std::optional<double>> ranges_m) {
  const bool valid = track.sensor->Sample(motion, ranges_m, track.csv.get());
  ++track.summary.frames;
  if (valid) ++track.summary.returns;
  const std::span<const double> row = track.sensor->LastRow();
  if (control_ != nullptr) {
    control_->OnReading(track.config->name(), track.sensor->CsvHeader(), row, valid);
  }
  RecordAltitude(track, valid, row);
  if (track.collision_column >= 0 && valid &&
      row[static_cast<size_t>(track.collision_column)] > 0.5) {
    if (collisions_ == 0) first_collision_t_s_ = motion.t_s;
    ++collisions_;
  }
}

void InternalSensorTracks::RecordAltitude(Track& track, bool valid,
                                          std::span<const double> row) {
  if (track.altitude_column < 0 || track.bottom_lock_column < 0) return;
  const bool locked = valid && row[static_cast<size_t>(track.bottom_lock_column)] > 0.5;
  altitude_m_ = locked ? row[static_cast<size_t>(track.altitude_column)]
                       : std::numeric_limits<double>::quiet_NaN();
  if (!locked) return;
  const double altitude = altitude_m_;
  ++track.locked_samples;
  track.altitude_sum_m += altitude;
  track.summary.min_range_m =
      track.locked_samples == 1 ? altitude : std::min(track.summary.min_range_m, altitude);
  track.summary.max_range_m = std::max(track.summary.max_range_m, altitude);
  track.summary.mean_range_m = track.altitude_sum_m / static_cast<double>(track.locked_samples);
}

SensorSummary InternalSensorTracks::Finish(size_t i) {
  tracks_[i].csv->Close();
  return tracks_[i].summary;
}

}  // namespace bathyray
