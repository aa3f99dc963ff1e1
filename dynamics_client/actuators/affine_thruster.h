// The affine thruster model (NEPTUNE eq. 4): the thruster responds instantly to its
// propeller speed n (rpm):
//   T = C_T |n| n along direction_body,   Q = C_Q |n| n about torque_axis_body,
// with the forward coefficients for n >= 0 and the backward ones for n < 0.
// The wrench is the generalised force (surge, sway, heave, roll, pitch, yaw) in N and
// N m, in the body frame B about its origin O: [F; r x F + Q axis].
//
// No heap allocation; thread safe.
#pragma once

#include <span>

#include "dynamics_client/actuators/thruster_model.h"
#include "proto/vehicle_state.h"

namespace bathyray {

// T (N) and Q (N m) at n_rpm (not saturated here).
double AffineThrust(const ThrusterModel& thruster, double n_rpm);
double AffineTorque(const ThrusterModel& thruster, double n_rpm);

// The inverse of AffineThrust: the speed (rpm) giving thrust_n, saturated to max_rpm;
// 0 for a thrust the thruster cannot give (negative with a zero backward coefficient).
double AffineRpmForThrust(const ThrusterModel& thruster, double thrust_n);

// [T d; r x (T d) + Q axis] for a thrust along direction_body and a torque about
// torque_axis_body.
Vector6d ThrusterWrenchFromThrust(const ThrusterModel& thruster, double thrust_n,
                                  double torque_nm);

// The wrench of one affine thruster at rpm, which is saturated to [-max_rpm, max_rpm]
// when max_rpm > 0. Throws std::invalid_argument if rpm is not finite.
Vector6d ThrusterWrench(const ThrusterModel& thruster, double rpm);

}  // namespace bathyray
