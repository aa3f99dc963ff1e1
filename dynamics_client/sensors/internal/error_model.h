// Sensor error model (SubSim's plug-in error models; NEPTUNE §VI.A: the model output
// sampled at the sensor rate, limited to its range, at its resolution, plus noise and
// bias). One ErrorModel serves one measured quantity of 1..kMaxComponents components
// (e.g. the three accelerometer axes); see ErrorModelSpec in internal_sensors.proto for
// the equations and their order:
//   white noise, constant bias, bias random walk (variance sigma^2 t), global voltage
//   gain (constant + drift), quantisation, range clamp or invalid, stuck-at
//   malfunction, dropouts.
// Noise, random walk and events (dropout, stuck onset) draw from three independent
// SplitMix64 streams derived from the seed, so changing one parameter does not change
// the draws of the others, and the same seed gives the same sequence on every platform.
//
// No heap allocation; not thread-safe (one model per sensor per thread).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "bathyray/v1/internal_sensors.pb.h"
#include "proto/random.h"

namespace bathyray {

class ErrorModel {
 public:
  static constexpr int kMaxComponents = 4;

  // Throws std::invalid_argument naming `field` (e.g. "imu.accelerometer") with the
  // offending sub-field and value when the spec is invalid, or when components is not
  // in [1, kMaxComponents].
  ErrorModel(const v1::ErrorModelSpec& spec, int components, uint64_t seed,
             std::string_view field);

  // Checks a spec without building a model; same errors as the constructor.
  static void Validate(const v1::ErrorModelSpec& spec, std::string_view field);

  // Applies the model in place to values (size == components) sampled at t_s.
  // Returns false when the sample is dropped or out of range in INVALID mode; the
  // values are then unspecified. Throws std::invalid_argument when t_s is not finite or
  // earlier than the previous sample, or values has the wrong size.
  bool Apply(double t_s, std::span<double> values);

  // One-component form: the reading, or nothing when dropped/invalid.
  std::optional<double> Apply(double true_value, double t_s);

  // Scheduled faults on top of the spec: every sample dropped / the last output held.
  void ForceDropout(bool on) { forced_dropout_ = on; }
  void ForceStuck(bool on);

  int components() const { return components_; }
  // True while a stuck-at malfunction (spec or forced) holds the output.
  bool stuck() const { return stuck_ || forced_stuck_; }
  // Current bias random walk of component k (for tests and logs).
  double bias_random_walk(int k) const { return walk_[static_cast<size_t>(k)]; }

 private:
  v1::ErrorModelSpec spec_;
  int components_;
  double gain_ = 1.0;
  SplitMix64 noise_rng_;
  SplitMix64 walk_rng_;
  SplitMix64 event_rng_;
  std::array<double, kMaxComponents> walk_{};
  std::array<double, kMaxComponents> last_output_{};
  std::array<double, kMaxComponents> held_{};
  bool has_output_ = false;
  bool has_sample_ = false;
  double last_t_s_ = 0.0;
  bool stuck_ = false;
  bool stuck_over_ = false;
  double stuck_since_s_ = 0.0;
  bool forced_dropout_ = false;
  bool forced_stuck_ = false;
  bool forced_hold_pending_ = false;
};

}  // namespace bathyray
