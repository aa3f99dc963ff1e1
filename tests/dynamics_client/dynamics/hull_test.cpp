// Hull forces: the cross-flow drag equals Fossen's station-by-station sum (written out
// here) in both the closed-form and the summed branches; the axial drag at zero angle
// of attack is 1/2 rho U^2 C_d pi b^2; Hoerner's coefficient interpolates its table;
// the spheroid's added mass tends to the sphere's (k = 1/2) as the hull shortens.
#include "dynamics_client/dynamics/hull.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

HullModel Remus() {
  HullModel h;
  h.length_m = 1.6;
  h.diameter_m = 0.19;
  h.cross_flow_drag = true;
  h.cross_flow_coefficient = HoernerCrossFlowCoefficient(0.19, 0.19);
  h.axial_drag_coefficient = 0.42;
  h.lift_area_ratio = 0.7;
  h.oswald_efficiency = 0.7;
  return h;
}

TEST(HullTest, CrossFlowDragEqualsStationSum) {
  const HullModel h = Remus();
  const double rho = 1026.0;
  const double cd = h.cross_flow_coefficient;
  // (v, r) and (w, q) pairs: same sign along the hull, and sign changes inside it.
  const double cases[][4] = {{0.3, 0.1, -0.2, 0.05}, {0.05, 0.4, 0.0, 0.0},
                             {-0.2, 0.6, 0.1, -0.5}, {0.0, 0.0, 0.0, 0.0}};
  for (const auto& c : cases) {
    Vector6d nu = Vector6d::Zero();
    nu << 2.0, c[0], c[2], 0.0, c[3], c[1];
    double y = 0.0, n = 0.0, z = 0.0, m = 0.0;
    const double dx = 1.6 / 20.0;
    for (int k = 0; k <= 20; ++k) {
      const double x = -0.8 + k * dx;
      const double uy = nu(1) + x * nu(5);
      const double uz = nu(2) - x * nu(4);
      y -= 0.5 * rho * 0.19 * cd * std::abs(uy) * uy * dx;
      n -= 0.5 * rho * 0.19 * cd * x * std::abs(uy) * uy * dx;
      z -= 0.5 * rho * 0.19 * cd * std::abs(uz) * uz * dx;
      m += 0.5 * rho * 0.19 * cd * x * std::abs(uz) * uz * dx;
    }
    const Vector6d tau = HullCrossFlowDrag(h, nu, rho);
    EXPECT_NEAR(tau(1), y, 1e-12 * (1.0 + std::abs(y)));
    EXPECT_NEAR(tau(5), n, 1e-12 * (1.0 + std::abs(n)));
    EXPECT_NEAR(tau(2), z, 1e-12 * (1.0 + std::abs(z)));
    EXPECT_NEAR(tau(4), m, 1e-12 * (1.0 + std::abs(m)));
    EXPECT_EQ(tau(0), 0.0);
    EXPECT_EQ(tau(3), 0.0);
  }
}

TEST(HullTest, AxialDragAtZeroAngleOfAttack) {
  const HullModel h = Remus();
  Vector6d nu = Vector6d::Zero();
  nu(0) = 2.5;
  const Vector6d tau = HullLiftDrag(h, nu, 1026.0);
  EXPECT_NEAR(tau(0), -0.5 * 1026.0 * 2.5 * 2.5 * 0.42 * std::numbers::pi * 0.095 * 0.095, 1e-9);
  EXPECT_NEAR(tau(2), 0.0, 1e-12);
  // A positive angle of attack (w > 0) gives lift against it (Z < 0).
  nu(2) = 0.1;
  EXPECT_LT(HullLiftDrag(h, nu, 1026.0)(2), 0.0);
}

TEST(HullTest, HoernerInterpolatesItsCurve) {
  // B/2T = 0.5 lies between (0.4933, 1.2108) and (0.5585, 1.0836).
  EXPECT_NEAR(HoernerCrossFlowCoefficient(1.0, 1.0),
              1.2108 + (0.5 - 0.4933) / (0.5585 - 0.4933) * (1.0836 - 1.2108), 1e-12);
  EXPECT_DOUBLE_EQ(HoernerCrossFlowCoefficient(10.0, 1.0), 0.5593);
}

TEST(HullTest, SpheroidAddedMassTendsToTheSphere) {
  // As b/a -> 1 both k-factors tend to the sphere's 1/2 (its added mass is half the
  // displaced mass); for REMUS's 8.4:1 spheroid k1 is small and k2 near 1.
  const SpheroidMassProperties near_sphere = ComputeSpheroidMassProperties(1.0, 0.999, 1000.0, 0.0);
  EXPECT_NEAR(near_sphere.added_mass_diagonal(0) / near_sphere.mass_kg, 0.5, 1e-2);
  EXPECT_NEAR(near_sphere.added_mass_diagonal(1) / near_sphere.mass_kg, 0.5, 1e-2);
  const SpheroidMassProperties remus = ComputeSpheroidMassProperties(1.6, 0.19, 1026.0, 0.3);
  EXPECT_NEAR(remus.added_mass_diagonal(3), 0.3 * remus.inertia_cg_kgm2(0), 1e-15);
  EXPECT_LT(remus.added_mass_diagonal(0) / remus.mass_kg, 0.05);
  EXPECT_GT(remus.added_mass_diagonal(1) / remus.mass_kg, 0.9);
}

}  // namespace
}  // namespace bathyray
