// Doppler velocity log with four Janus beams (the "X" layout of most DVLs).
//
// Frame S (X_BS): +z is the instrument axis (an unset mount looks down body +z). Beam i
// has unit direction, in S,
//   b_i = (sin t cos a_i, sin t sin a_i, cos t),  t = beam_angle_rad,
//   a_i = pi/4 + i pi/2 + beam_azimuth_offset_rad,  i = 0..3.
// Each beam measures the velocity of S along it, d_i = b_i . v + noise; the velocity is
// the least-squares solution v = (sum b_i b_i^T)^-1 sum b_i d_i over the beams used.
// Bottom track: v over ground, from the beams whose measured range r_i (rendered by the
// server along Beams(), plus the range error model) has a vertical extent
// h_i = r_i (R_WS b_i)_z in [min_altitude_m, max_altitude_m]; bottom lock needs >= 3
// such beams, and altitude = mean h_i over them (tilt-compensated: over a flat seabed
// at altitude h every locked beam gives h, the level ranges being h / cos t).
// Water track (optional, without lock): v relative to the water from all four beams.
// Velocities are expressed in S, m/s.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/ray_w.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct DvlReading {
  double t_s = 0.0;
  bool valid = false;
  bool bottom_lock = false;
  // Over ground with bottom lock, relative to the water in water track; in S, m/s.
  Eigen::Vector3d v_S_mps = Eigen::Vector3d::Zero();
  // Altitude above the seabed, m; nan without bottom lock.
  double altitude_m = 0.0;
  int beams_locked = 0;
  // Measured slant range per beam, m; nan where the beam had no return.
  std::array<double, 4> range_m{};
};

class DvlSensor {
 public:
  static constexpr int kBeams = 4;

  // Throws std::invalid_argument naming "dvl.FIELD" and the value.
  DvlSensor(const v1::DvlSpec& spec, uint64_t seed);

  // Beam origins and unit directions in W for the current pose, so the runner can ask
  // the server (echo-sounder requests, one per beam) and hand back ranges. max_range_m
  // is 2 max_altitude_m / cos t (lock stays possible with up to about 30 deg of
  // extra tilt at t = 30 deg).
  void Beams(const TrueMotion& motion, std::array<Ray_W, kBeams>* beams) const;

  // beam_range_m: slant range along each beam of Beams(motion), nullopt for no return;
  // exactly four entries (std::invalid_argument otherwise).
  bool Sample(const TrueMotion& motion, std::span<const std::optional<double>> beam_range_m,
              DvlReading* out);

  void ForceDropout(bool on);
  void ForceStuck(bool on);

  // b_i in S.
  const std::array<Eigen::Vector3d, kBeams>& beam_directions_S() const { return beams_S_; }

 private:
  RigidTransform X_BS_;
  v1::DvlSpec spec_;
  std::array<Eigen::Vector3d, kBeams> beams_S_;
  double ray_max_range_m_ = 0.0;
  ErrorModel velocity_error_;
  ErrorModel range_error_;
};

}  // namespace bathyray
