// NEPTUNE's robot dynamics file (.DYN, seed 001 Fig. 6) -> VehicleSpec.
//
// Units as NEPTUNE's Tables 3-4 give them: matrices in kg, kg m^2, N/(m/s), N m/(rad/s)
// (and N/(m/s)^2 for DQ), b and w in N, bc and gc in m in the body frame, CT in N/rpm^2,
// CQ in N m/rpm^2. NEPTUNE's body frame is Fossen's (x forward, y starboard, z down:
// bc = (0, 0, -0.0118) puts URIS's CB above its CG), i.e. Bathyray's FRD: vectors carry
// over unchanged.
//
//   Mf            M = M_RB + M_A. The file gives only the sum: mass_kg = w / g and the
//                 rigid-body inertia (a solid sphere of the displaced volume b/(rho g),
//                 capped at half of M's diagonal, unless given) make M_RB; added_mass =
//                 Mf - M_RB, so M is Mf exactly. C(nu) follows from M alone (Fossen's
//                 C(M) is linear in M), so the split does not change the motion in still
//                 water. Mb: Bathyray has one mass matrix; entries differing from Mf are
//                 reported.
//   DLf, DLb      linear_damping, linear_damping_backward (per row, by the sign of that
//                 row's velocity). DQf, DQb: quadratic_damping(_backward).
//   b, w, bc, gc  buoyancy_n, weight_n, center_of_buoyancy_body_m, center_of_gravity_body_m.
//   motor NAME    a thruster: O -> direction_body, CTf/CTb -> thrust coefficients. CQ about
//                 PA: when PA is parallel to O it is a reaction torque (torque_coeff_*,
//                 torque_axis_body); when PA is perpendicular to O it is the thrust's
//                 moment about the CG (URIS: |CQ/CT| = 0.3 with the signs of r x F), so
//                 the thruster is placed at the lever arm r = (CQ/CT) (O x PA), the
//                 shortest r with r x O = (CQ/CT) PA, and no reaction torque is kept. The
//                 arm's length is CQf/CTf's; where CQb/CTb disagrees the difference is
//                 reported, and where the two senses disagree in sign the one that does
//                 not put two thrusters of the same direction at one point is taken
//                 (URIS motor3's CQf, whose sign is motor2's).
// Thread safety: pure functions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/import/import_report.h"

namespace bathyray {

struct NeptuneOptions {
  // Turns w into a mass, m/s^2.
  double gravity_mps2 = 9.81;
  // Density of the default inertia's sphere of displaced volume, kg/m^3.
  double water_density_kgpm3 = 1026.0;
  // The rigid-body part of Mf when known (URIS: 30 kg, 0.27 kg m^2 from Table 3).
  std::optional<double> mass_kg;
  std::vector<double> inertia_kgm2;  // empty, 3 (diagonal) or 9 values
  enum class Torque {
    // As above: lever arm when PA is perpendicular to O, reaction torque when parallel.
    kAuto,
    // Every CQ is a reaction torque about PA; thrusters at the body origin.
    kReaction,
  };
  Torque torque = Torque::kAuto;
  // Rate of the imported range sonars, Hz (the .UUV gives none).
  double sonar_rate_hz = 5.0;
  // Per-axis grid cell limit of a rasterised topography (the .MON's resolution).
  int max_grid_cells_per_axis = 4000;
};

// Throws std::runtime_error "FILE:LINE: ..." for malformed text (neptune_text.h), an
// unknown key, a missing required entry (Mf, DLf, b, w), a matrix without 36 numbers, a
// non-symmetric Mf, Mf - M_RB not giving a valid model, or a motor without CTf.
v1::VehicleSpec ImportNeptuneDyn(const std::string& text, const std::string& file,
                                 const std::string& vehicle_name, const NeptuneOptions& options,
                                 ImportReport* report);

}  // namespace bathyray
