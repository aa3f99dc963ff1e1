// The one interface the mission runner calls for every internal sensor kind (IMU,
// inclinometer, compass, AHRS, pressure/depth, velocimeter, DVL, GPS, contact), so it
// needs no per-kind code: at each of the sensor's sample times it asks for the rays the
// sensor needs (DVL beams, contact probes), has the render server trace them, and hands
// the ranges back to Sample, which draws the reading and appends one CSV row.
//
// Every sample writes a row, a dropped or invalid one too (valid = 0, its values nan),
// so drop rates can be counted from the logs. Columns: reading_csv.h.
//
// Thread safety: one sensor per thread (Sample advances its seeded random state).
// Determinism: the same spec, seed and sequence of TrueMotion/ranges give the same rows.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "bathyray/v1/sensors.pb.h"
#include "dynamics_client/output/csv_writer.h"
#include "dynamics_client/sensors/internal/ray_w.h"
#include "dynamics_client/sensors/internal/true_motion.h"

namespace bathyray {

class InternalSensor {
 public:
  virtual ~InternalSensor() = default;

  // CSV header line of this sensor's log (reading_csv.h), e.g. "t_s,valid,ax_mps2,...".
  virtual std::string_view CsvHeader() const = 0;

  // True when Sample needs ranges along Rays() (DVL, contact).
  virtual bool NeedsRays() const { return false; }
  // Replaces *rays with the rays to trace for this motion (empty unless NeedsRays()).
  // Does not change the sensor's state.
  virtual void Rays(const TrueMotion& motion, std::vector<Ray_W>* rays) const;

  // Draws one reading at motion.t_s. ranges_m: one entry per ray of Rays(motion), in
  // order (slant range from the ray origin, m; std::nullopt when no return); empty when
  // !NeedsRays(). Writes one row to csv when csv is not null. Returns whether the
  // reading is valid. Throws std::invalid_argument when ranges_m has the wrong size or
  // t_s goes backwards.
  virtual bool Sample(const TrueMotion& motion, std::span<const std::optional<double>> ranges_m,
                      CsvWriter* csv) = 0;

  // The last row Sample produced, in CsvHeader() column order (t_s first, flags as
  // 0/1, invalid values nan); empty before the first sample.
  std::span<const double> LastRow() const { return last_row_; }
  // Index of a column of CsvHeader() (e.g. "altitude_m"), or -1.
  int ColumnIndex(std::string_view column) const;

  // Faults scheduled by the run (FEFU emergencies), on top of the error model: while
  // forced, every sample is dropped / every component holds the value it had when the
  // fault started. Switching off resumes normal sampling.
  virtual void ForceDropout(bool on) = 0;
  virtual void ForceStuck(bool on) = 0;

 protected:
  std::vector<double> last_row_;
};

// True for the SensorConfig kinds of internal_sensors.proto.
bool IsInternalSensor(const v1::SensorConfig& config);

// The sensor for config (one of the internal kinds), seeded with `seed` (derive it per
// vehicle and sensor from the run seed, e.g. MixSeed). Validates the spec and
// config.rate_hz (> 0, finite); throws std::invalid_argument naming the field path
// (e.g. "sensor 'dvl0': dvl.beam_angle_rad = 2: ...") and the offending value.
std::unique_ptr<InternalSensor> MakeInternalSensor(const v1::SensorConfig& config,
                                                   uint64_t seed);

}  // namespace bathyray
