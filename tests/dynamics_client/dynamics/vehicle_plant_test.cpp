// The plant: equals the rigid-body RK4 for plain affine thrusters (batched == single
// path), kinematic mode is exact, a current drags a vehicle at rest to its speed, a
// buoyant vehicle floats at its equilibrium draught and stays, seeds reproduce, faults
// scale thrust, commands are validated.
#include "dynamics_client/dynamics/vehicle_plant.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_client/actuators/affine_thruster.h"
#include "dynamics_client/dynamics/thruster_allocation.h"
#include "dynamics_client/dynamics/rk4_integrator.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

v1::VehicleSpec UrisSpec() {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml", &spec);
  return spec;
}

VehicleState AtDepth(double z_m) {
  VehicleState s;
  s.p_WB_W_m = {0.0, 0.0, z_m};
  return s;
}

ActuatorCommands Commands(const VehicleModel& model) {
  ActuatorCommands c;
  c.thruster.assign(model.thrusters.size(), 0.0);
  c.fin_angle_rad.assign(model.fins.size(), 0.0);
  return c;
}

TEST(VehiclePlantTest, AffineVehicleMatchesStepRk4) {
  const VehicleModel model = MakeVehicleModel(UrisSpec());
  const EnvironmentModel env;
  VehicleState single = AtDepth(10.0);
  VehiclePlant plant(model, env, 1, single);
  ActuatorCommands c = Commands(model);
  c.thruster = {900.0, 600.0, 500.0, -300.0};
  const Vector6d tau = TotalThrusterWrench(model, c.thruster);
  for (int i = 0; i < 500; ++i) {
    plant.Step(c, 0.01);
    StepRk4(model, tau, 0.01, &single);
  }
  EXPECT_LT((plant.state().p_WB_W_m - single.p_WB_W_m).norm(), 1e-12);
  EXPECT_LT((plant.state().nu_B - single.nu_B).norm(), 1e-12);
  EXPECT_LT(plant.state().q_WB.angularDistance(single.q_WB), 1e-12);
  EXPECT_NEAR(plant.time_s(), 5.0, 1e-12);
}

TEST(VehiclePlantTest, KinematicModeIsInstantAndExact) {
  v1::VehicleSpec spec = UrisSpec();
  spec.set_kinematic_only(true);
  const VehicleModel model = MakeVehicleModel(spec);
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(5.0));
  ActuatorCommands c = Commands(model);
  const double u = 1.0, v = 0.2, w = 0.05, r = 0.1;
  c.body_velocity_B << u, v, w, 0.0, 0.0, r;
  plant.Step(c, 0.1);
  EXPECT_EQ(plant.state().nu_B, c.body_velocity_B);  // reached in one step
  for (int i = 1; i < 400; ++i) plant.Step(c, 0.1);
  const double t = 40.0;
  const double psi = r * t;
  // v_W = Rz(psi) (u, v): x = (u sin psi + v (cos psi - 1)) / r, y = (u (1 - cos psi) + v sin psi) / r.
  const Eigen::Vector3d expected((u * std::sin(psi) + v * (std::cos(psi) - 1.0)) / r,
                                 (u * (1.0 - std::cos(psi)) + v * std::sin(psi)) / r,
                                 5.0 + w * t);
  EXPECT_LT((plant.state().p_WB_W_m - expected).norm(), 1e-9);
  const Eigen::Quaterniond q_expected(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(plant.state().q_WB.angularDistance(q_expected), 1e-12);
}

TEST(VehiclePlantTest, CurrentDragsAVehicleAtRestToItsSpeed) {
  const VehicleModel model = MakeVehicleModel(UrisSpec());
  v1::EnvironmentSpec env_spec;
  env_spec.mutable_current()->set_speed_mps(0.3);
  env_spec.mutable_current()->set_direction_deg(90.0);  // flowing east
  const EnvironmentModel env = MakeEnvironmentModel(env_spec);
  VehiclePlant plant(model, env, 1, AtDepth(10.0));
  const ActuatorCommands c = Commands(model);
  for (int i = 0; i < 6000; ++i) plant.Step(c, 0.01);  // 60 s, ~18 surge time constants
  const Eigen::Vector3d v_W = plant.state().q_WB * plant.state().nu_B.head<3>();
  EXPECT_NEAR(v_W.x(), 0.0, 1e-4);
  EXPECT_NEAR(v_W.y(), 0.3, 1e-4);
  EXPECT_NEAR(v_W.z(), 0.0, 1e-4);
  EXPECT_NEAR(plant.current_W_mps().y(), 0.3, 1e-15);
}

TEST(VehiclePlantTest, BuoyantVehicleFloatsAtItsDraughtAndStays) {
  v1::VehicleSpec spec = UrisSpec();
  spec.set_buoyancy_n(310.0);
  const VehicleModel model = MakeVehicleModel(spec);
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(3.0));
  const ActuatorCommands c = Commands(model);
  // Equilibrium: W = B f(s), f = s^2 (3 - 2 s), z = (s - 1/2) h.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double s = 0.5 * (lo + hi);
    (s * s * (3.0 - 2.0 * s) < 300.0 / 310.0 ? lo : hi) = s;
  }
  const double h = model.hull_height_m;
  const double z_eq = (0.5 * (lo + hi) - 0.5) * h;
  EXPECT_FALSE(plant.at_surface());
  double z_min = 1e9;
  for (int i = 0; i < 30000; ++i) {  // 300 s
    plant.Step(c, 0.01);
    z_min = std::min(z_min, plant.state().p_WB_W_m.z());
    if (i >= 24000) {
      ASSERT_NEAR(plant.state().p_WB_W_m.z(), z_eq, 0.005) << "t " << plant.time_s();
    }
  }
  EXPECT_GE(z_min, -0.5 * h);
  EXPECT_TRUE(plant.at_surface());
  EXPECT_NEAR(plant.submerged_fraction(), 300.0 / 310.0, 1e-3);
}

TEST(VehiclePlantTest, SameSeedSameStateOtherSeedOther) {
  const VehicleModel model = MakeVehicleModel(UrisSpec());
  v1::EnvironmentSpec env_spec;
  env_spec.mutable_current()->set_speed_mps(0.2);
  env_spec.mutable_current()->set_speed_mu_per_s(0.1);
  env_spec.mutable_current()->set_speed_sigma_mps_per_sqrt_s(0.05);
  env_spec.mutable_current()->set_direction_sigma_deg_per_sqrt_s(2.0);
  const EnvironmentModel env = MakeEnvironmentModel(env_spec);
  VehiclePlant a(model, env, 9, AtDepth(10.0)), b(model, env, 9, AtDepth(10.0)),
      other(model, env, 10, AtDepth(10.0));
  ActuatorCommands c = Commands(model);
  c.thruster = {800.0, 700.0, 0.0, 0.0};
  for (int i = 0; i < 2000; ++i) {
    a.Step(c, 0.01);
    b.Step(c, 0.01);
    other.Step(c, 0.01);
  }
  EXPECT_EQ(a.state().p_WB_W_m, b.state().p_WB_W_m);
  EXPECT_EQ(a.state().nu_B, b.state().nu_B);
  EXPECT_NE(a.state().p_WB_W_m, other.state().p_WB_W_m);
}

TEST(VehiclePlantTest, EfficiencyScalesThrust) {
  const VehicleModel model = MakeVehicleModel(UrisSpec());
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(10.0));
  ActuatorCommands c = Commands(model);
  c.thruster = {1000.0, 1000.0, 0.0, 0.0};
  plant.Step(c, 0.01);
  const double full = model.thrusters[0].thrust_coeff_forward_n_per_rpm2 * 1e6;
  EXPECT_NEAR(plant.thruster_thrust_n(0), full, 1e-12);
  plant.SetThrusterEfficiency(0, 0.5);
  EXPECT_NEAR(plant.thruster_thrust_n(0), 0.5 * full, 1e-12);
  plant.SetThrusterEfficiency(1, 0.0);
  EXPECT_EQ(plant.thruster_thrust_n(1), 0.0);
  EXPECT_THROW(plant.SetThrusterEfficiency(4, 1.0), std::out_of_range);
  EXPECT_THROW(plant.SetThrusterEfficiency(0, 1.5), std::invalid_argument);
}

TEST(VehiclePlantTest, BodyAccelerationIsTheDerivativeOfNu) {
  const VehicleModel model = MakeVehicleModel(UrisSpec());
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(10.0));
  ActuatorCommands c = Commands(model);
  c.thruster = {1000.0, 600.0, 800.0, 200.0};
  EXPECT_EQ(plant.body_acceleration_B(), Vector6d::Zero());
  const double h = 1e-3;
  for (int i = 0; i < 300; ++i) plant.Step(c, h);
  const Vector6d nu_before = plant.state().nu_B;
  plant.Step(c, h);
  const Vector6d a = plant.body_acceleration_B();
  plant.Step(c, h);
  // Central difference: error O(h^2 nu''').
  const Vector6d fd = (plant.state().nu_B - nu_before) / (2.0 * h);
  EXPECT_LT((a - fd).norm(), 1e-4 * (1.0 + a.norm())) << a.transpose() << " vs " << fd.transpose();
  EXPECT_GT(a.norm(), 0.1);
}

TEST(VehiclePlantTest, ActuatorColumnsNameAndReportEveryState) {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/remus100.yaml",
                  &spec);
  const VehicleModel model = MakeVehicleModel(spec);
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(10.0));
  const std::vector<std::string> expected = {
      "propeller_command", "propeller_rpm", "propeller_thrust_n", "rudder_rad", "stern_rad",
      "current_n_mps",     "current_e_mps", "submerged_fraction"};
  EXPECT_EQ(plant.actuator_column_names(), expected);
  ActuatorCommands c = Commands(model);
  c.thruster = {2000.0};          // saturates at 1525
  c.fin_angle_rad = {0.1, -1.0};  // the stern saturates at -30 deg
  for (int i = 0; i < 100; ++i) plant.Step(c, 0.01);  // 1 s = one time constant
  std::vector<double> values;
  plant.ActuatorColumnValues(&values);
  ASSERT_EQ(values.size(), expected.size());
  EXPECT_EQ(values[0], 1525.0);
  EXPECT_NEAR(values[1], 1525.0 * (1.0 - std::exp(-1.0)), 1e-3);  // T_n = 1 s
  EXPECT_GT(values[2], 0.0);
  EXPECT_NEAR(values[2], plant.thruster_thrust_n(0), 1e-12);
  EXPECT_NEAR(values[3], 0.1 * (1.0 - std::exp(-1.0)), 1e-6);  // T_delta = 1 s
  EXPECT_NEAR(values[4], -0.5235987756 * (1.0 - std::exp(-1.0)), 1e-6);
  EXPECT_EQ(values[5], 0.0);
  EXPECT_EQ(values[7], 1.0);
}

TEST(VehiclePlantTest, BadCommandsNameTheField) {
  const VehicleModel model = MakeVehicleModel(UrisSpec());
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(10.0));
  ActuatorCommands c = Commands(model);
  c.thruster.pop_back();
  try {
    plant.Step(c, 0.01);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("commands.thruster must have 4 values"), std::string::npos)
        << e.what();
  }
  c = Commands(model);
  c.thruster[2] = NAN;
  EXPECT_THROW(plant.Step(c, 0.01), std::invalid_argument);
  EXPECT_THROW(plant.Step(Commands(model), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
