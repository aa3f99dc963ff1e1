#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/vehicle_state.h"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bathyray {
namespace {

using ::testing::HasSubstr;

void SetVector(double x, double y, double z, v1::Vector3* out) {
  out->set_x(x);
  out->set_y(y);
  out->set_z(z);
}

void SetDiagonal(std::initializer_list<double> diagonal, v1::Matrix6* out) {
  out->clear_values();
  for (double d : diagonal) out->add_values(d);
}

// A small valid vehicle with two thrusters; each invalid case breaks one field.
v1::VehicleSpec ValidSpec() {
  v1::VehicleSpec spec;
  spec.set_name("test_vehicle");
  spec.set_mass_kg(10.0);
  for (double I : {1.0, 2.0, 3.0}) spec.add_inertia_kgm2(I);
  SetDiagonal({5, 6, 7, 0.5, 0.6, 0.7}, spec.mutable_added_mass());
  SetDiagonal({1, 2, 3, 4, 5, 6}, spec.mutable_linear_damping());
  SetDiagonal({0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, spec.mutable_quadratic_damping());
  spec.set_weight_n(98.0);
  spec.set_buoyancy_n(100.0);
  SetVector(0.0, 0.0, 0.01, spec.mutable_center_of_gravity_body_m());
  SetVector(0.0, 0.0, -0.02, spec.mutable_center_of_buoyancy_body_m());
  for (int i = 0; i < 2; ++i) {
    v1::ThrusterSpec* t = spec.add_thrusters();
    t->set_name(i == 0 ? "port" : "starboard");
    SetVector(-0.5, i == 0 ? -0.2 : 0.2, 0.0, t->mutable_position_body_m());
    SetVector(1.0, 0.0, 0.0, t->mutable_direction_body());
    t->set_thrust_coeff_forward_n_per_rpm2(1e-5);
    t->set_thrust_coeff_backward_n_per_rpm2(0.8e-5);
    t->set_torque_coeff_forward_nm_per_rpm2(i == 0 ? 1e-7 : -1e-7);
    t->set_torque_coeff_backward_nm_per_rpm2(i == 0 ? 0.9e-7 : -0.9e-7);
    SetVector(1.0, 0.0, 0.0, t->mutable_torque_axis_body());
    t->set_max_rpm(3000.0);
  }
  return spec;
}

TEST(VehicleModelTest, ValidSpecBuildsMassMatricesAndItsInverse) {
  const VehicleModel model = MakeVehicleModel(ValidSpec());
  EXPECT_EQ(model.name, "test_vehicle");
  EXPECT_EQ(model.mass_kg, 10.0);
  EXPECT_EQ(model.inertia_kgm2, Eigen::Vector3d(1, 2, 3).asDiagonal().toDenseMatrix());
  EXPECT_EQ(model.M_A.diagonal(), (Vector6d() << 5, 6, 7, 0.5, 0.6, 0.7).finished());
  EXPECT_TRUE(model.M.isApprox(model.M_RB + model.M_A, 0.0));
  EXPECT_TRUE((model.M * model.M_inverse).isApprox(Matrix6d::Identity(), 1e-12));
  EXPECT_EQ(model.M_inverse, model.M_inverse.transpose());
  EXPECT_EQ(model.weight_n, 98.0);
  EXPECT_EQ(model.buoyancy_n, 100.0);
  EXPECT_EQ(model.r_bg_body_m, Eigen::Vector3d(0, 0, 0.01));
  EXPECT_EQ(model.r_bb_body_m, Eigen::Vector3d(0, 0, -0.02));
}

// Fossen (2011) eq. 3.44 written out entry by entry for r_g = (xg, yg, zg).
TEST(VehicleModelTest, RigidBodyMassMatrixFollowsFossenEq344WithCgOffset) {
  v1::VehicleSpec spec = ValidSpec();
  const double m = 10.0, xg = 0.03, yg = -0.02, zg = 0.05;
  SetVector(xg, yg, zg, spec.mutable_center_of_gravity_body_m());
  spec.clear_inertia_kgm2();
  for (double I : {1.0, -0.1, 0.05, -0.1, 2.0, 0.02, 0.05, 0.02, 3.0}) spec.add_inertia_kgm2(I);
  const VehicleModel model = MakeVehicleModel(spec);

  Matrix6d expected;
  expected << m, 0, 0, 0, m * zg, -m * yg,
              0, m, 0, -m * zg, 0, m * xg,
              0, 0, m, m * yg, -m * xg, 0,
              0, -m * zg, m * yg, 1.0, -0.1, 0.05,
              m * zg, 0, -m * xg, -0.1, 2.0, 0.02,
              -m * yg, m * xg, 0, 0.05, 0.02, 3.0;
  EXPECT_TRUE(model.M_RB.isApprox(expected, 1e-15)) << model.M_RB;
  EXPECT_EQ(model.M_RB, model.M_RB.transpose());
}

TEST(VehicleModelTest, BackwardDampingDefaultsToForwardWhenAbsent) {
  const VehicleModel model = MakeVehicleModel(ValidSpec());
  EXPECT_EQ(model.D_L_backward, model.D_L_forward);
  EXPECT_EQ(model.D_Q_backward, model.D_Q_forward);
  EXPECT_EQ(model.D_L_forward.diagonal(), (Vector6d() << 1, 2, 3, 4, 5, 6).finished());
}

TEST(VehicleModelTest, BackwardDampingIsUsedWhenGiven) {
  v1::VehicleSpec spec = ValidSpec();
  SetDiagonal({9, 9, 9, 9, 9, 9}, spec.mutable_linear_damping_backward());
  SetDiagonal({8, 8, 8, 8, 8, 8}, spec.mutable_quadratic_damping_backward());
  const VehicleModel model = MakeVehicleModel(spec);
  EXPECT_EQ(model.D_L_backward, 9.0 * Matrix6d::Identity());
  EXPECT_EQ(model.D_Q_backward, 8.0 * Matrix6d::Identity());
  EXPECT_EQ(model.D_L_forward.diagonal(), (Vector6d() << 1, 2, 3, 4, 5, 6).finished());
}

TEST(VehicleModelTest, ThrustersAreCopiedInFileOrder) {
  v1::VehicleSpec spec = ValidSpec();
  v1::ThrusterSpec* third = spec.add_thrusters();
  third->set_name("vertical");
  SetVector(0.0, 0.0, 0.1, third->mutable_position_body_m());
  SetVector(0.0, 0.0, 1.0, third->mutable_direction_body());
  third->set_thrust_coeff_forward_n_per_rpm2(2e-5);
  // No torque: the axis may stay unset.
  const VehicleModel model = MakeVehicleModel(spec);
  ASSERT_EQ(model.thrusters.size(), 3u);
  EXPECT_EQ(model.thrusters[0].name, "port");
  EXPECT_EQ(model.thrusters[1].name, "starboard");
  EXPECT_EQ(model.thrusters[2].name, "vertical");
  const ThrusterModel& port = model.thrusters[0];
  EXPECT_EQ(port.position_body_m, Eigen::Vector3d(-0.5, -0.2, 0.0));
  EXPECT_EQ(port.direction_body, Eigen::Vector3d::UnitX());
  EXPECT_EQ(port.torque_axis_body, Eigen::Vector3d::UnitX());
  EXPECT_EQ(port.thrust_coeff_forward_n_per_rpm2, 1e-5);
  EXPECT_EQ(port.thrust_coeff_backward_n_per_rpm2, 0.8e-5);
  EXPECT_EQ(port.torque_coeff_forward_nm_per_rpm2, 1e-7);
  EXPECT_EQ(port.torque_coeff_backward_nm_per_rpm2, 0.9e-7);
  EXPECT_EQ(port.max_rpm, 3000.0);
  EXPECT_EQ(model.thrusters[1].torque_coeff_forward_nm_per_rpm2, -1e-7);
  EXPECT_EQ(model.thrusters[2].torque_axis_body, Eigen::Vector3d::Zero());
  EXPECT_EQ(model.thrusters[2].max_rpm, 0.0);
}

TEST(VehicleModelTest, FullInertiaTensorIsAccepted) {
  v1::VehicleSpec spec = ValidSpec();
  spec.clear_inertia_kgm2();
  for (double I : {1.0, 0.1, 0.0, 0.1, 2.0, 0.0, 0.0, 0.0, 3.0}) spec.add_inertia_kgm2(I);
  const VehicleModel model = MakeVehicleModel(spec);
  EXPECT_EQ(model.inertia_kgm2(0, 1), 0.1);
  EXPECT_EQ(model.inertia_kgm2(1, 0), 0.1);
}

struct BadField {
  std::string label;
  std::function<void(v1::VehicleSpec*)> mutate;
  std::string expected_message;
};

void PrintTo(const BadField& c, std::ostream* os) { *os << c.label; }

class VehicleModelBadFieldTest : public ::testing::TestWithParam<BadField> {};

TEST_P(VehicleModelBadFieldTest, ThrowsInvalidArgumentNamingTheField) {
  v1::VehicleSpec spec = ValidSpec();
  GetParam().mutate(&spec);
  try {
    MakeVehicleModel(spec);
    FAIL() << "expected std::invalid_argument containing: " << GetParam().expected_message;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(GetParam().expected_message));
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    EachField, VehicleModelBadFieldTest,
    ::testing::Values(
        BadField{"EmptyName", [](v1::VehicleSpec* s) { s->clear_name(); },
                 "name must not be empty"},
        BadField{"NegativeMass", [](v1::VehicleSpec* s) { s->set_mass_kg(-3); },
                 "mass_kg must be finite and > 0, got -3"},
        BadField{"NaNMass", [](v1::VehicleSpec* s) { s->set_mass_kg(kNaN); },
                 "mass_kg must be finite and > 0, got nan"},
        BadField{"InertiaCount",
                 [](v1::VehicleSpec* s) { s->mutable_inertia_kgm2()->RemoveLast(); },
                 "inertia_kgm2 must have 3 (diagonal) or 9 (row-major) values, got 2"},
        BadField{"InertiaInfinite", [](v1::VehicleSpec* s) { s->set_inertia_kgm2(1, kInf); },
                 "inertia_kgm2[1] must be finite, got inf"},
        BadField{"InertiaAsymmetric",
                 [](v1::VehicleSpec* s) {
                   s->clear_inertia_kgm2();
                   for (double I : {1.0, 0.2, 0.0, 0.1, 2.0, 0.0, 0.0, 0.0, 3.0}) {
                     s->add_inertia_kgm2(I);
                   }
                 },
                 "inertia_kgm2 must be symmetric, got (0,1) = 0.2 but (1,0) = 0.1"},
        BadField{"InertiaNegative", [](v1::VehicleSpec* s) { s->set_inertia_kgm2(2, -3.0); },
                 "M_RB from mass_kg, inertia_kgm2 (about O) and center_of_gravity_body_m must be "
                 "positive definite, got smallest eigenvalue -3"},
        BadField{"CgTooFarForInertia",
                 [](v1::VehicleSpec* s) {
                   SetVector(0.0, 0.0, 1.0, s->mutable_center_of_gravity_body_m());
                 },
                 "M_RB from mass_kg, inertia_kgm2 (about O) and center_of_gravity_body_m must be "
                 "positive definite, got smallest eigenvalue -"},
        BadField{"AddedMassCount",
                 [](v1::VehicleSpec* s) {
                   s->mutable_added_mass()->mutable_values()->RemoveLast();
                 },
                 "added_mass must have 6 (diagonal) or 36 (row-major) values, got 5"},
        BadField{"AddedMassAsymmetric",
                 [](v1::VehicleSpec* s) {
                   s->mutable_added_mass()->clear_values();
                   for (int i = 0; i < 36; ++i) {
                     s->mutable_added_mass()->add_values(i % 7 == 0 ? 5.0 : (i == 1 ? 0.5 : 0.0));
                   }
                 },
                 "added_mass must be symmetric, got (0,1) = 0.5 but (1,0) = 0"},
        BadField{"MassMatrixNotPositiveDefinite",
                 [](v1::VehicleSpec* s) { s->mutable_added_mass()->set_values(2, -20.0); },
                 "M = M_RB + added_mass must be positive definite, got smallest eigenvalue -"},
        BadField{"LinearDampingNegative",
                 [](v1::VehicleSpec* s) { s->mutable_linear_damping()->set_values(4, -1.0); },
                 "linear_damping diagonal must be >= 0, got (4,4) = -1"},
        BadField{"LinearDampingBackwardCount",
                 [](v1::VehicleSpec* s) { s->mutable_linear_damping_backward()->add_values(1.0); },
                 "linear_damping_backward must have 6 (diagonal) or 36 (row-major) values, got 1"},
        BadField{"QuadraticDampingInfinite",
                 [](v1::VehicleSpec* s) { s->mutable_quadratic_damping()->set_values(2, kInf); },
                 "quadratic_damping.values[2] must be finite, got inf"},
        BadField{"QuadraticDampingBackwardNegative",
                 [](v1::VehicleSpec* s) {
                   SetDiagonal({1, 1, 1, 1, 1, -2}, s->mutable_quadratic_damping_backward());
                 },
                 "quadratic_damping_backward diagonal must be >= 0, got (5,5) = -2"},
        BadField{"ZeroWeight", [](v1::VehicleSpec* s) { s->set_weight_n(0.0); },
                 "weight_n must be finite and > 0, got 0"},
        BadField{"NegativeBuoyancy", [](v1::VehicleSpec* s) { s->set_buoyancy_n(-1.0); },
                 "buoyancy_n must be finite and >= 0, got -1"},
        BadField{"CbNaN",
                 [](v1::VehicleSpec* s) { s->mutable_center_of_buoyancy_body_m()->set_y(kNaN); },
                 "center_of_buoyancy_body_m must be finite"},
        BadField{"CgInfinite",
                 [](v1::VehicleSpec* s) { s->mutable_center_of_gravity_body_m()->set_x(kInf); },
                 "center_of_gravity_body_m must be finite"},
        BadField{"ThrusterDirectionZero",
                 [](v1::VehicleSpec* s) {
                   SetVector(0, 0, 0, s->mutable_thrusters(1)->mutable_direction_body());
                 },
                 "thrusters[1].direction_body must be a unit vector, got (0, 0, 0)"},
        BadField{"ThrusterDirectionNotUnit",
                 [](v1::VehicleSpec* s) {
                   SetVector(1, 1, 0, s->mutable_thrusters(0)->mutable_direction_body());
                 },
                 "thrusters[0].direction_body must be a unit vector, got (1, 1, 0)"},
        BadField{"ThrusterNameEmpty",
                 [](v1::VehicleSpec* s) { s->mutable_thrusters(1)->clear_name(); },
                 "thrusters[1].name must not be empty"},
        BadField{"ThrusterNameDuplicate",
                 [](v1::VehicleSpec* s) { s->mutable_thrusters(1)->set_name("port"); },
                 "thrusters[1].name \"port\" duplicates thrusters[0].name"},
        BadField{"ThrusterPositionNaN",
                 [](v1::VehicleSpec* s) {
                   s->mutable_thrusters(0)->mutable_position_body_m()->set_z(kNaN);
                 },
                 "thrusters[0].position_body_m must be finite"},
        BadField{"ThrusterTorqueWithoutAxis",
                 [](v1::VehicleSpec* s) { s->mutable_thrusters(1)->clear_torque_axis_body(); },
                 "thrusters[1].torque_axis_body must be a unit vector (the torque coefficients "
                 "are non-zero), got (0, 0, 0)"},
        BadField{"ThrusterAxisNotUnitWithoutTorque",
                 [](v1::VehicleSpec* s) {
                   v1::ThrusterSpec* thruster = s->mutable_thrusters(0);
                   thruster->set_torque_coeff_forward_nm_per_rpm2(0.0);
                   thruster->set_torque_coeff_backward_nm_per_rpm2(0.0);
                   SetVector(0, 2, 0, thruster->mutable_torque_axis_body());
                 },
                 "thrusters[0].torque_axis_body must be a unit vector, got (0, 2, 0)"},
        BadField{"ThrusterTorqueCoeffNaN",
                 [](v1::VehicleSpec* s) {
                   s->mutable_thrusters(0)->set_torque_coeff_backward_nm_per_rpm2(kNaN);
                 },
                 "thrusters[0].torque_coeff_backward_nm_per_rpm2 must be finite, got nan"},
        BadField{"ThrusterForwardCoeffZero",
                 [](v1::VehicleSpec* s) {
                   s->mutable_thrusters(1)->set_thrust_coeff_forward_n_per_rpm2(0.0);
                 },
                 "thrusters[1].thrust_coeff_forward_n_per_rpm2 must be finite and > 0, got 0"},
        BadField{"ThrusterBackwardCoeffNegative",
                 [](v1::VehicleSpec* s) {
                   s->mutable_thrusters(0)->set_thrust_coeff_backward_n_per_rpm2(-1e-5);
                 },
                 "thrusters[0].thrust_coeff_backward_n_per_rpm2 must be finite and >= 0, got "
                 "-1e-05"},
        BadField{"ThrusterMaxRpmNegative",
                 [](v1::VehicleSpec* s) { s->mutable_thrusters(0)->set_max_rpm(-10.0); },
                 "thrusters[0].max_rpm must be finite and >= 0 (0 = unlimited), got -10"}),
    [](const ::testing::TestParamInfo<BadField>& param_info) { return param_info.param.label; });

}  // namespace
}  // namespace bathyray
