#include "dynamics_client/sensors/internal/dvl.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "dynamics_client/sensors/internal/mount_kinematics.h"
#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {
namespace {

using internal_sensors::kSpecCheck;

const v1::DvlSpec& Checked(const v1::DvlSpec& spec) {
  const double half_pi = 0.5 * std::numbers::pi;
  Require(spec.beam_angle_rad() > 0.0 && spec.beam_angle_rad() < half_pi, spec.beam_angle_rad(),
          "dvl.beam_angle_rad", "must be in (0, pi/2)", kSpecCheck);
  RequireFinite(spec.beam_azimuth_offset_rad(), "dvl.beam_azimuth_offset_rad", kSpecCheck);
  RequireNonNegative(spec.min_altitude_m(), "dvl.min_altitude_m", kSpecCheck);
  Require(std::isfinite(spec.max_altitude_m()) && spec.max_altitude_m() > spec.min_altitude_m(),
          spec.max_altitude_m(), "dvl.max_altitude_m", "must be finite and > min_altitude_m",
          kSpecCheck);
  Require(spec.beam_half_angle_rad() > 0.0 && spec.beam_half_angle_rad() < half_pi,
          spec.beam_half_angle_rad(), "dvl.beam_half_angle_rad", "must be in (0, pi/2)",
          kSpecCheck);
  if (spec.beam_range().has_min_value()) {
    Require(false, spec.beam_range().min_value(), "dvl.beam_range.min_value",
            "not used: min_altitude_m and max_altitude_m decide bottom lock", kSpecCheck);
  }
  if (spec.beam_range().has_max_value()) {
    Require(false, spec.beam_range().max_value(), "dvl.beam_range.max_value",
            "not used: min_altitude_m and max_altitude_m decide bottom lock", kSpecCheck);
  }
  return spec;
}

}  // namespace

DvlSensor::DvlSensor(const v1::DvlSpec& spec, uint64_t seed)
    : X_BS_(internal_sensors::MountPose(Checked(spec).has_mount_body(), spec.mount_body(),
                                        "dvl.mount_body")),
      spec_(spec),
      velocity_error_(spec.beam_velocity(), kBeams, MixSeed(seed, 1), "dvl.beam_velocity"),
      range_error_(spec.beam_range(), kBeams, MixSeed(seed, 2), "dvl.beam_range") {
  const double t = spec.beam_angle_rad();
  for (int i = 0; i < kBeams; ++i) {
    const double a = 0.25 * std::numbers::pi + 0.5 * std::numbers::pi * i +
                     spec.beam_azimuth_offset_rad();
    beams_S_[static_cast<size_t>(i)] =
        Eigen::Vector3d(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
  }
  ray_max_range_m_ = 2.0 * spec.max_altitude_m() / std::cos(t);
}

void DvlSensor::Beams(const TrueMotion& motion, std::array<Ray_W, kBeams>* beams) const {
  const Eigen::Matrix3d R_WS = motion.q_WB.toRotationMatrix() * X_BS_.linear();
  const Eigen::Vector3d p_WS_W = motion.p_WB_W_m + motion.q_WB * X_BS_.translation();
  for (size_t i = 0; i < kBeams; ++i) {
    Ray_W& ray = (*beams)[i];
    ray.origin_W_m = p_WS_W;
    ray.direction_W = R_WS * beams_S_[i];
    ray.max_range_m = ray_max_range_m_;
    ray.cone_half_angle_rad = spec_.beam_half_angle_rad();
  }
}

bool DvlSensor::Sample(const TrueMotion& motion,
                       std::span<const std::optional<double>> beam_range_m, DvlReading* out) {
  if (beam_range_m.size() != kBeams) {
    throw std::invalid_argument("dvl: Sample given " + std::to_string(beam_range_m.size()) +
                                " beam ranges, expects 4");
  }
  const MountedMotion mounted = ComputeMountedMotion(motion, X_BS_);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  std::array<double, kBeams> range_m{};
  for (size_t i = 0; i < kBeams; ++i) range_m[i] = beam_range_m[i].value_or(0.0);
  const bool ranges_ok = range_error_.Apply(motion.t_s, range_m);

  std::array<bool, kBeams> locked{};
  int beams_locked = 0;
  double altitude_sum_m = 0.0;
  for (size_t i = 0; i < kBeams; ++i) {
    if (!beam_range_m[i].has_value()) {
      range_m[i] = nan;
      continue;
    }
    const double height_m = range_m[i] * (mounted.R_WS * beams_S_[i]).z();
    locked[i] = range_m[i] > 0.0 && height_m >= spec_.min_altitude_m() &&
                height_m <= spec_.max_altitude_m();
    if (locked[i]) {
      ++beams_locked;
      altitude_sum_m += height_m;
    }
  }
  const bool bottom_lock = ranges_ok && beams_locked >= 3;

  // Water track (or nothing) uses every beam; bottom track only the locked ones.
  const Eigen::Vector3d& v_true_S = bottom_lock ? mounted.v_WS_S_mps : mounted.v_rel_S_mps;
  std::array<double, kBeams> doppler_mps{};
  for (size_t i = 0; i < kBeams; ++i) doppler_mps[i] = beams_S_[i].dot(v_true_S);
  const bool doppler_ok = velocity_error_.Apply(motion.t_s, doppler_mps);

  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < kBeams; ++i) {
    if (bottom_lock && !locked[i]) continue;
    normal += beams_S_[i] * beams_S_[i].transpose();
    rhs += beams_S_[i] * doppler_mps[i];
  }

  out->t_s = motion.t_s;
  out->bottom_lock = bottom_lock;
  out->beams_locked = beams_locked;
  out->range_m = range_m;
  out->altitude_m = bottom_lock ? altitude_sum_m / beams_locked : nan;
  out->valid = ranges_ok && doppler_ok && (bottom_lock || spec_.water_track());
  out->v_S_mps = out->valid ? Eigen::Vector3d(normal.ldlt().solve(rhs))
                            : Eigen::Vector3d::Constant(nan);
  return out->valid;
}

void DvlSensor::ForceDropout(bool on) {
  velocity_error_.ForceDropout(on);
  range_error_.ForceDropout(on);
}

void DvlSensor::ForceStuck(bool on) {
  velocity_error_.ForceStuck(on);
  range_error_.ForceStuck(on);
}

}  // namespace bathyray
