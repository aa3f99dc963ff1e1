// The bilinear steady-state thruster model (NEPTUNE eq. 3):
//   T = C_T |n| n - C_Tv |n| v_a,   Q = C_Q |n| n - C_Qv |n| v_a,
// n the propeller speed (rpm), v_a the water-relative speed of the thruster along its
// direction (m/s); forward coefficients for n >= 0, backward ones for n < 0. With
// C_Tv = 0 it is the affine model (eq. 4). REMUS 100's propeller (Fossen's linearised
// Wageningen K_T(J_a)) is of this form.
// Pure functions; thread safe.
#pragma once

#include "dynamics_client/actuators/thruster_model.h"

namespace bathyray {

double BilinearThrust(const ThrusterModel& thruster, double n_rpm, double axial_speed_mps);
double BilinearTorque(const ThrusterModel& thruster, double n_rpm, double axial_speed_mps);

// The inverse at a given v_a: the root n of T(n, v_a) = thrust_n with the sign of the
// thrust (the quadratic C |n| n - C_v |n| v_a = T in |n|), saturated to max_rpm; 0 for
// a thrust that no speed of that sign gives.
double BilinearRpmForThrust(const ThrusterModel& thruster, double thrust_n,
                            double axial_speed_mps);

}  // namespace bathyray
