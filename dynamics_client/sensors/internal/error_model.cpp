#include "dynamics_client/sensors/internal/error_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dynamics_client/sensors/internal/spec_check.h"
#include "proto/number_text.h"

namespace bathyray {

using internal_sensors::kSpecCheck;
using internal_sensors::Path;

void ErrorModel::Validate(const v1::ErrorModelSpec& spec, std::string_view field) {
  RequireNonNegative(spec.white_noise_stddev(), Path(field, "white_noise_stddev"), kSpecCheck);
  RequireFinite(spec.bias(), Path(field, "bias"), kSpecCheck);
  RequireNonNegative(spec.bias_random_walk_stddev_per_sqrt_s(),
                     Path(field, "bias_random_walk_stddev_per_sqrt_s"), kSpecCheck);
  RequireInRange(spec.dropout_probability(), 0.0, 1.0, Path(field, "dropout_probability"),
                 kSpecCheck);
  if (spec.has_stuck_at()) {
    const std::string stuck = Path(field, "stuck_at");
    const v1::StuckAtSpec& s = spec.stuck_at();
    RequireNonNegative(s.start_s(), Path(stuck, "start_s"), kSpecCheck);
    RequireInRange(s.probability_per_sample(), 0.0, 1.0, Path(stuck, "probability_per_sample"),
                   kSpecCheck);
    if (s.has_value()) RequireFinite(s.value(), Path(stuck, "value"), kSpecCheck);
    RequireNonNegative(s.duration_s(), Path(stuck, "duration_s"), kSpecCheck);
  }
  if (spec.has_voltage_gain()) {
    RequireFinite(spec.voltage_gain(), Path(field, "voltage_gain"), kSpecCheck);
  }
  RequireFinite(spec.voltage_gain_drift_per_s(), Path(field, "voltage_gain_drift_per_s"),
                kSpecCheck);
  RequireNonNegative(spec.resolution(), Path(field, "resolution"), kSpecCheck);
  if (spec.has_min_value()) RequireFinite(spec.min_value(), Path(field, "min_value"), kSpecCheck);
  if (spec.has_max_value()) RequireFinite(spec.max_value(), Path(field, "max_value"), kSpecCheck);
  if (spec.has_min_value() && spec.has_max_value()) {
    Require(spec.min_value() < spec.max_value(), spec.max_value(), Path(field, "max_value"),
            "must be > min_value = " + ExactNumber(spec.min_value()), kSpecCheck);
  }
  Require(v1::OutOfRangeMode_IsValid(spec.out_of_range()), static_cast<double>(spec.out_of_range()),
          Path(field, "out_of_range"), "unknown mode", kSpecCheck);
}

ErrorModel::ErrorModel(const v1::ErrorModelSpec& spec, int components, uint64_t seed,
                       std::string_view field)
    : spec_(spec),
      components_(components),
      gain_(spec.has_voltage_gain() ? spec.voltage_gain() : 1.0),
      noise_rng_(MixSeed(seed, 1)),
      walk_rng_(MixSeed(seed, 2)),
      event_rng_(MixSeed(seed, 3)) {
  Validate(spec, field);
  RequireInRange(components, 1, kMaxComponents, Path(field, "components"), kSpecCheck);
}

void ErrorModel::ForceStuck(bool on) {
  if (on && !forced_stuck_) forced_hold_pending_ = true;
  forced_stuck_ = on;
}

bool ErrorModel::Apply(double t_s, std::span<double> values) {
  if (!std::isfinite(t_s) || (has_sample_ && t_s < last_t_s_)) {
    throw std::invalid_argument("sensor sample time t_s = " + ExactNumber(t_s) +
                                " is not finite or before the previous sample at " +
                                ExactNumber(last_t_s_));
  }
  if (static_cast<int>(values.size()) != components_) {
    throw std::invalid_argument("error model given " + std::to_string(values.size()) +
                                " values, expects " + std::to_string(components_));
  }
  const double dt_s = has_sample_ ? t_s - last_t_s_ : 0.0;
  has_sample_ = true;
  last_t_s_ = t_s;

  const double walk_step = spec_.bias_random_walk_stddev_per_sqrt_s() * std::sqrt(dt_s);
  const double noise_stddev = spec_.white_noise_stddev();
  const double gain = gain_ + spec_.voltage_gain_drift_per_s() * t_s;
  const double resolution = spec_.resolution();
  const bool invalid_mode = spec_.out_of_range() == v1::OUT_OF_RANGE_INVALID;
  bool in_range = true;
  for (int k = 0; k < components_; ++k) {
    const size_t i = static_cast<size_t>(k);
    if (walk_step > 0.0) walk_[i] += walk_step * walk_rng_.NextGaussian();
    double noise = 0.0;
    if (noise_stddev > 0.0) noise = noise_stddev * noise_rng_.NextGaussian();
    double y = gain * (values[i] + spec_.bias() + walk_[i] + noise);
    if (resolution > 0.0) y = resolution * std::round(y / resolution);
    if (spec_.has_min_value() && y < spec_.min_value()) {
      in_range = false;
      y = spec_.min_value();
    }
    if (spec_.has_max_value() && y > spec_.max_value()) {
      in_range = false;
      y = spec_.max_value();
    }
    values[i] = y;
  }

  // Events: one uniform each, drawn whatever the outcome.
  const double u_stuck = event_rng_.NextUniform();
  const double u_drop = event_rng_.NextUniform();
  if (spec_.has_stuck_at()) {
    const v1::StuckAtSpec& s = spec_.stuck_at();
    if (stuck_ && s.duration_s() > 0.0 && t_s - stuck_since_s_ >= s.duration_s()) {
      stuck_ = false;
      stuck_over_ = true;
    }
    if (!stuck_ && !stuck_over_ && t_s >= s.start_s() &&
        (s.probability_per_sample() == 0.0 || u_stuck < s.probability_per_sample())) {
      stuck_ = true;
      stuck_since_s_ = t_s;
      for (int k = 0; k < components_; ++k) {
        const size_t i = static_cast<size_t>(k);
        held_[i] = s.has_value() ? s.value() : (has_output_ ? last_output_[i] : values[i]);
      }
    }
  }
  if (forced_hold_pending_) {
    forced_hold_pending_ = false;
    for (int k = 0; k < components_; ++k) {
      const size_t i = static_cast<size_t>(k);
      // A forced fault on top of a spec malfunction keeps the value already held.
      held_[i] = stuck_ ? held_[i] : (has_output_ ? last_output_[i] : values[i]);
    }
  }
  const bool holding = stuck_ || forced_stuck_;
  if (holding) {
    for (int k = 0; k < components_; ++k) values[static_cast<size_t>(k)] = held_[static_cast<size_t>(k)];
  } else if (invalid_mode && !in_range) {
    return false;
  }
  if (forced_dropout_ || u_drop < spec_.dropout_probability()) return false;
  if (!holding) {
    for (int k = 0; k < components_; ++k) {
      last_output_[static_cast<size_t>(k)] = values[static_cast<size_t>(k)];
    }
    has_output_ = true;
  }
  return true;
}

std::optional<double> ErrorModel::Apply(double true_value, double t_s) {
  double value = true_value;
  if (!Apply(t_s, std::span<double>(&value, 1))) return std::nullopt;
  return value;
}

}  // namespace bathyray
