// The internal sensors of one vehicle in a run (sensors/internal/internal_sensor.h),
// sampled by the client from the vehicle's true motion. Each is sampled at
// t = k / rate_hz, on the first step at or after that time (run_clock.h). A sensor that
// needs rays (DVL, contact) has them traced by the render service, one echo-sounder
// request per ray on the run's frame stream, and is sampled once all of them are in.
// Every sample writes one row of sensors/NAME.csv and goes to the control port. The
// DVL's altitude in bottom lock is kept for the autopilots; the contact sensor's
// collisions are counted for the vehicle summary.
//
// Sequence numbers: one per ray, taken from the run's counter as requested. Ray r of
// sample k is seeded MixSeed(MixSeed(seed, k), r).
//
// Not thread safe; one set per vehicle, called from the run's thread. The rays and
// ranges scratch is reused from sample to sample.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bathyray/v1/fault.pb.h"
#include "bathyray/v1/sensors.pb.h"
#include "dynamics_client/mission/run_summary.h"
#include "dynamics_client/output/csv_writer.h"
#include "dynamics_client/output/sensor_log.h"
#include "dynamics_client/sensors/internal/internal_sensor.h"
#include "dynamics_client/sensors/internal/ray_w.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "dynamics_client/transport/frame_stream.h"

namespace bathyray {

class ControlHook;

class InternalSensorTracks {
 public:
  // control: told every reading; null: none.
  explicit InternalSensorTracks(ControlHook* control) : control_(control) {}

  // Adds the sensor for config (an internal kind), seeded with seed, logging to
  // base_path + ".csv"; returns its index. config must outlive this. Throws as
  // MakeInternalSensor and CsvWriter.
  size_t Add(const v1::SensorConfig& config, uint64_t seed, const std::string& base_path);

  size_t size() const { return tracks_.size(); }
  const std::string& name(size_t i) const { return tracks_[i].config->name(); }

  // A scheduled fault on sensor i: dropout or stuck, or none (UNSPECIFIED).
  void SetFault(size_t i, v1::SensorFaultKind kind);

  // Whether any sensor has a sample due on the step at t_s.
  bool AnyDue(double t_s, double duration_s) const;
  // Takes every sample due at motion.t_s: sensors without rays are sampled at once;
  // the rays of the others are sent on stream (or, while server_down, a scheduled
  // outage, failed at once without being traced). stream may be null when no sensor
  // needs rays.
  void RequestDue(const TrueMotion& motion, double duration_s, const std::string& scene_id,
                  bool server_down, uint64_t* sequence, FrameStream* stream);
  // Samples, in each sensor's time order, those whose rays are all in; with wait,
  // waits for the rays of every pending sample. Every ray counts as a frame of run.
  void Collect(FrameStream* stream, bool wait, RunSummary* run);

  // The latest DVL altitude in bottom lock, m; NaN while there is none.
  double altitude_m() const { return altitude_m_; }
  // Contact samples that reported a collision, and the first one's time.
  uint64_t collisions() const { return collisions_; }
  double first_collision_t_s() const { return first_collision_t_s_; }
  // Rays failed on purpose by a scheduled render server loss.
  uint64_t frames_faulted() const { return frames_faulted_; }

  // Closes sensor i's log (throws std::runtime_error when a write failed) and returns
  // its summary.
  SensorSummary Finish(size_t i);

 private:
  struct Track {
    const v1::SensorConfig* config = nullptr;
    uint64_t seed = 0;
    std::string error_prefix;  // "NAME ray: "
    std::unique_ptr<InternalSensor> sensor;
    std::unique_ptr<CsvWriter> csv;
    uint64_t next_frame = 0;
    double next_time_s = 0.0;
    struct Pending {
      TrueMotion motion;
      uint64_t first_sequence;
      size_t ray_count;
    };
    std::deque<Pending> pending;
    int altitude_column = -1;     // DVL
    int bottom_lock_column = -1;  // DVL
    int collision_column = -1;    // contact
    uint64_t locked_samples = 0;  // DVL: samples in bottom lock
    double altitude_sum_m = 0.0;
    SensorSummary summary;
  };

  // Sends (or fails) the rays of one sample and queues it.
  void RequestRays(Track& track, const TrueMotion& motion, const std::string& scene_id,
                   bool server_down, uint64_t* sequence, FrameStream* stream);
  // Takes the rays of track's oldest pending sample (waiting for them) into ranges_m_.
  void TakeRays(const Track::Pending& sample, const Track& track, FrameStream* stream,
                RunSummary* run);
  // Draws one reading and books it: log row, control port, altitude, collisions.
  void Record(Track& track, const TrueMotion& motion,
              std::span<const std::optional<double>> ranges_m);
  void RecordAltitude(Track& track, bool valid, std::span<const double> row);

  ControlHook* control_ = nullptr;
  std::vector<Track> tracks_;
  std::vector<Ray_W> rays_;                      // scratch
  std::vector<std::optional<double>> ranges_m_;  // scratch
  v1::RenderResult scratch_result_;
  double altitude_m_ = std::numeric_limits<double>::quiet_NaN();
  uint64_t collisions_ = 0;
  double first_collision_t_s_ = 0.0;
  uint64_t frames_faulted_ = 0;
};

}  // namespace bathyray
