// The URIS vehicle of NEPTUNE (seed 001, Tables 3-4, Fig. 6 URIS.DYN) against the
// analytic responses its parameters imply.
#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/actuators/affine_thruster.h"
#include "dynamics_client/dynamics/thruster_allocation.h"
#include "dynamics_client/dynamics/rk4_integrator.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/frames.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

// URIS.DYN as printed.
constexpr double kMassDiag[6] = {59.4462, 59.4462, 59.4462, 1.1444, 1.1444, 1.8123};
constexpr double kLinearDampingDiag[6] = {17.51, 17.51, 17.51, 0.8090, 0.8090, 2.4};
constexpr double kCtfSurge = 0.00001434760, kCtbSurge = 0.000014780836;
constexpr double kCqfSurge = 0.00000430428, kCqbSurge = 0.0000044342508;
constexpr double kCtfHeave = 0.00001294597, kCtbHeave = 0.0000125;
constexpr double kCqfHeave = 0.000003883791, kCqbHeave = 0.0000038835;
constexpr double kBuoyancyN = 300.0, kCbHeightM = 0.0118;

constexpr double kDtS = 0.01;

const VehicleModel& Uris() {
  static const VehicleModel model = [] {
    v1::VehicleSpec spec;
    LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml",
                    &spec);
    return MakeVehicleModel(spec);
  }();
  return model;
}

TEST(UrisTest, FileLoadsWithTheMassMatrixOfUrisDyn) {
  const VehicleModel& model = Uris();
  EXPECT_EQ(model.name, "URIS");
  EXPECT_EQ(model.mass_kg, 30.0);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (i == j) {
        // 30 + 29.4462 is one ulp above the double nearest 59.4462: equal to rounding.
        EXPECT_DOUBLE_EQ(model.M(i, i), kMassDiag[i]) << "M(" << i << "," << i << ")";
      } else {
        EXPECT_EQ(model.M(i, j), 0.0) << "M(" << i << "," << j << ")";
      }
    }
  }
  EXPECT_EQ(model.M_RB.diagonal(), (Vector6d() << 30, 30, 30, 0.27, 0.27, 0.27).finished());
}

TEST(UrisTest, DampingWeightAndCentresAreUrisDyns) {
  const VehicleModel& model = Uris();
  Matrix6d D_L = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) D_L(i, i) = kLinearDampingDiag[i];
  EXPECT_EQ(model.D_L_forward, D_L);
  EXPECT_EQ(model.D_L_backward, D_L);
  EXPECT_EQ(model.D_Q_forward, Matrix6d::Zero());
  EXPECT_EQ(model.D_Q_backward, Matrix6d::Zero());
  EXPECT_EQ(model.weight_n, 300.0);
  EXPECT_EQ(model.buoyancy_n, kBuoyancyN);
  EXPECT_EQ(model.r_bg_body_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(model.r_bb_body_m, Eigen::Vector3d(0.0, 0.0, -kCbHeightM));
}

TEST(UrisTest, ThrustersAreUrisDynsAsPrinted) {
  const auto& t = Uris().thrusters;
  ASSERT_EQ(t.size(), 4u);
  const char* names[4] = {"motor0", "motor1", "motor2", "motor3"};
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_EQ(t[i].name, names[i]);
    const bool surge = i < 2;
    EXPECT_EQ(t[i].thrust_coeff_forward_n_per_rpm2, surge ? kCtfSurge : kCtfHeave);
    EXPECT_EQ(t[i].thrust_coeff_backward_n_per_rpm2, surge ? kCtbSurge : kCtbHeave);
    EXPECT_EQ(t[i].direction_body, surge ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ());
    // The moment comes from the position alone (see uris.yaml): no reaction torque.
    EXPECT_EQ(t[i].torque_coeff_forward_nm_per_rpm2, 0.0);
    EXPECT_EQ(t[i].torque_coeff_backward_nm_per_rpm2, 0.0);
  }
  // Symmetric pairs; the surge thrust line through the CG.
  EXPECT_EQ(t[0].position_body_m, Eigen::Vector3d(0.0, -0.3, 0.0));
  EXPECT_EQ(t[1].position_body_m, Eigen::Vector3d(0.0, 0.3, 0.0));
  EXPECT_EQ(t[2].position_body_m, Eigen::Vector3d(0.3, 0.0, 0.0));
  EXPECT_EQ(t[3].position_body_m, Eigen::Vector3d(-0.3, 0.0, 0.0));
}

// URIS.DYN's CQ |n| n about PA is each thruster's moment about the CG: the chosen
// positions reproduce it, except motor3's CQf (a misprint, see uris.yaml) and the
// heave CQb, whose lever arm is 0.31 m rather than 0.3 m.
TEST(UrisTest, ThrusterMomentsReproduceUrisDynsTorqueCoefficients) {
  struct Printed {
    double cqf, cqb;
    int axis;  // 5 yaw, 4 pitch
    double backward_tolerance;
  };
  const std::array<Printed, 4> printed{{{kCqfSurge, kCqbSurge, 5, 1e-9},
                                        {-kCqfSurge, -kCqbSurge, 5, 1e-9},
                                        {-kCqfHeave, -kCqbHeave, 4, 0.035},
                                        {+kCqfHeave /* printed -kCqfHeave */, kCqbHeave, 4, 0.035}}};
  const auto& t = Uris().thrusters;
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(t[i].name);
    for (double n : {800.0, -800.0}) {
      const Vector6d wrench = ThrusterWrench(t[i], n);
      const double cq = n > 0 ? printed[i].cqf : printed[i].cqb;
      const double expected_nm = cq * std::abs(n) * n;
      const double tolerance = n > 0 ? 1e-9 : printed[i].backward_tolerance;
      EXPECT_NEAR(wrench(printed[i].axis), expected_nm, tolerance * std::abs(expected_nm));
      for (int other = 3; other < 6; ++other) {
        if (other != printed[i].axis) {
          EXPECT_EQ(wrench(other), 0.0);
        }
      }
    }
  }
}

// First-order response of one axis from rest with mass m and damping d under a
// constant force: v = v_ss (1 - e^{-t/tau}), tau = m/d, and its integral.
struct FirstOrder {
  double v_ss, tau_s;
  double Velocity(double t_s) const { return v_ss * (1.0 - std::exp(-t_s / tau_s)); }
  double Distance(double t_s) const {
    return v_ss * (t_s - tau_s * (1.0 - std::exp(-t_s / tau_s)));
  }
};

// Runs URIS from rest for 30 s with a constant rpm command and checks the axis
// against the exponential at every step (0.5 % of v_ss, as the issue asks) and every
// other velocity stays below `cross_axis_limit`.
void ExpectFirstOrderResponse(const std::array<double, 4>& rpm, int axis, double v_ss,
                              double cross_axis_limit) {
  const VehicleModel& model = Uris();
  const FirstOrder expected{v_ss, kMassDiag[axis] / kLinearDampingDiag[axis]};
  const Vector6d tau_B = TotalThrusterWrench(model, rpm);
  VehicleState state;
  for (int k = 1; k <= 3000; ++k) {
    StepRk4(model, tau_B, kDtS, &state);
    const double t_s = k * kDtS;
    ASSERT_NEAR(state.nu_B(axis), expected.Velocity(t_s), 0.005 * std::abs(v_ss))
        << "t = " << t_s;
    ASSERT_NEAR(state.p_WB_W_m(axis), expected.Distance(t_s),
                0.005 * std::abs(expected.Distance(t_s)) + 1e-12)
        << "t = " << t_s;
    for (int other = 0; other < 6; ++other) {
      if (other == axis) continue;
      ASSERT_LE(std::abs(state.nu_B(other)), cross_axis_limit)
          << "nu(" << other << ") at t = " << t_s;
    }
  }
  // After 8.8 time constants the speed is the steady one.
  EXPECT_NEAR(state.nu_B(axis), v_ss, 1e-3 * std::abs(v_ss));
}

// theta'' = -(d/I) theta' - (B z_b / I) theta from rest at theta0.
double DampedOscillator(double theta0_rad, double inertia, double damping, double stiffness,
                        double t_s) {
  const double sigma = damping / (2.0 * inertia);
  const double omega_d = std::sqrt(stiffness / inertia - sigma * sigma);
  return theta0_rad * std::exp(-sigma * t_s) *
         (std::cos(omega_d * t_s) + sigma / omega_d * std::sin(omega_d * t_s));
}

class UrisSurgeTest : public ::testing::TestWithParam<double> {};

TEST_P(UrisSurgeTest, SurgeFromRestIsFirstOrderAndPure) {
  const double n = GetParam();
  const double c_t = n >= 0 ? kCtfSurge : kCtbSurge;
  const double u_ss = 2.0 * c_t * std::abs(n) * n / kLinearDampingDiag[0];
  ExpectFirstOrderResponse({n, n, 0.0, 0.0}, 0, u_ss, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Rpm, UrisSurgeTest, ::testing::Values(500.0, 1000.0, -500.0, -1000.0));

// Heave with both heave thrusters: the pair's moments cancel, so heave is pure in
// both senses.
class UrisHeaveTest : public ::testing::TestWithParam<double> {};

TEST_P(UrisHeaveTest, HeaveFromRestIsFirstOrderAndPure) {
  const double n = GetParam();
  const double c_t = n >= 0 ? kCtfHeave : kCtbHeave;
  const double w_ss = 2.0 * c_t * std::abs(n) * n / kLinearDampingDiag[2];
  ExpectFirstOrderResponse({0.0, 0.0, n, n}, 2, w_ss, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Rpm, UrisHeaveTest, ::testing::Values(500.0, 1000.0, -500.0, -1000.0));

class UrisPassiveStabilityTest : public ::testing::TestWithParam<int> {};

// No thrust, W = B, CB above CG: released at 0.1 rad, roll or pitch rings down as the
// linearised damped oscillator and is below 0.01 rad by 60 s.
TEST_P(UrisPassiveStabilityTest, TiltDecaysAsTheLinearisedDampedOscillator) {
  const int angle_axis = GetParam();  // 0 roll, 1 pitch
  const int nu_axis = 3 + angle_axis;
  const double theta0_rad = 0.1;
  const double inertia = kMassDiag[nu_axis];
  const double damping = kLinearDampingDiag[nu_axis];
  const double stiffness = kBuoyancyN * kCbHeightM;
  const auto tilt = [&](const VehicleState& s) {
    const RollPitchYaw rpy = RollPitchYawFromQuaternion(s.q_WB);
    return angle_axis == 0 ? rpy.roll_rad : rpy.pitch_rad;
  };
  VehicleState state;
  state.q_WB = QuaternionFromRollPitchYaw(
      angle_axis == 0 ? RollPitchYaw{theta0_rad, 0.0, 0.0} : RollPitchYaw{0.0, theta0_rad, 0.0});

  double previous_peak_rad = theta0_rad;
  double previous_rad = theta0_rad, before_previous_rad = theta0_rad;
  int peaks = 0;
  for (int k = 1; k <= 6000; ++k) {
    StepRk4(Uris(), Vector6d::Zero(), kDtS, &state);
    const double t_s = k * kDtS;
    const double theta_rad = tilt(state);
    if (t_s <= 5.0) {
      // sin(theta) vs theta at 0.1 rad is a 0.17 % stiffness change: 1 mrad covers it.
      ASSERT_NEAR(theta_rad, DampedOscillator(theta0_rad, inertia, damping, stiffness, t_s),
                  1e-3)
          << "t = " << t_s;
    }
    // A local extremum of |theta| one step back: the envelope must shrink.
    if (std::abs(previous_rad) > std::abs(theta_rad) &&
        std::abs(previous_rad) > std::abs(before_previous_rad) && std::abs(previous_rad) > 1e-6) {
      ASSERT_LT(std::abs(previous_rad), previous_peak_rad) << "t = " << t_s;
      previous_peak_rad = std::abs(previous_rad);
      ++peaks;
    }
    before_previous_rad = previous_rad;
    previous_rad = theta_rad;
    // Only the tilted axis moves.
    for (int other = 0; other < 6; ++other) {
      if (other != nu_axis) {
        ASSERT_LT(std::abs(state.nu_B(other)), 1e-12) << other;
      }
    }
  }
  EXPECT_GE(peaks, 3) << "an underdamped mode must oscillate";
  EXPECT_LT(std::abs(tilt(state)), 0.01);
}

INSTANTIATE_TEST_SUITE_P(RollAndPitch, UrisPassiveStabilityTest, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return std::string(param_info.param == 0 ? "Roll" : "Pitch");
                         });

}  // namespace
}  // namespace bathyray
