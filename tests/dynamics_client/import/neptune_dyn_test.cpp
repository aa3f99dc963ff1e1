// URIS.DYN exactly as printed in seed 001 (Fig. 6) imports into the model of
// dynamics_client/vehicles/uris.yaml: every matrix entry, weight, buoyancy, centres and
// thruster equal, and the same surge step response.
#include "dynamics_client/import/neptune_dyn.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dynamics_client/actuators/actuator_commands.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/environment/environment_model.h"
#include "proto/message_file.h"
#include "tests/dynamics_client/import/import_test_files.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

const std::string kDyn = import_test::DataDir() + "/neptune/URIS.DYN";

VehicleModel UrisYaml() {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml", &spec);
  return MakeVehicleModel(spec);
}

v1::VehicleSpec ImportUris(const NeptuneOptions& options, ImportReport* report) {
  return ImportNeptuneDyn(ReadFileBytes(kDyn), kDyn, "URIS", options, report);
}

NeptuneOptions Table3RigidBody() {
  NeptuneOptions options;
  options.mass_kg = 30.0;
  options.inertia_kgm2 = {0.27, 0.27, 0.27};
  return options;
}

// Entries equal to rounding: M_RB + (Mf - M_RB) may differ from Mf in the last bit,
// as uris.yaml's 30 + 29.4462 does.
void ExpectMatrixEqual(const Matrix6d& a, const Matrix6d& b, const char* what) {
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      EXPECT_DOUBLE_EQ(a(i, j), b(i, j)) << what << "(" << i << "," << j << ")";
    }
  }
}

void ExpectSameModel(const VehicleModel& imported, const VehicleModel& yaml, bool rigid_body_split) {
  ExpectMatrixEqual(imported.M, yaml.M, "M");
  ExpectMatrixEqual(imported.M_inverse, yaml.M_inverse, "M_inverse");
  if (rigid_body_split) {
    ExpectMatrixEqual(imported.M_RB, yaml.M_RB, "M_RB");
    ExpectMatrixEqual(imported.M_A, yaml.M_A, "M_A");
    EXPECT_EQ(imported.mass_kg, yaml.mass_kg);
  }
  EXPECT_EQ(imported.D_L_forward, yaml.D_L_forward);
  EXPECT_EQ(imported.D_L_backward, yaml.D_L_backward);
  EXPECT_EQ(imported.D_Q_forward, yaml.D_Q_forward);
  EXPECT_EQ(imported.D_Q_backward, yaml.D_Q_backward);
  EXPECT_EQ(imported.damping_general, yaml.damping_general);
  EXPECT_EQ(imported.weight_n, yaml.weight_n);
  EXPECT_EQ(imported.buoyancy_n, yaml.buoyancy_n);
  EXPECT_EQ(imported.r_bg_body_m, yaml.r_bg_body_m);
  EXPECT_EQ(imported.r_bb_body_m, yaml.r_bb_body_m);
  EXPECT_DOUBLE_EQ(imported.hull_height_m, yaml.hull_height_m);
  ASSERT_EQ(imported.thrusters.size(), yaml.thrusters.size());
  for (size_t i = 0; i < yaml.thrusters.size(); ++i) {
    const ThrusterModel& a = imported.thrusters[i];
    const ThrusterModel& b = yaml.thrusters[i];
    SCOPED_TRACE(b.name);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.direction_body, b.direction_body);
    EXPECT_EQ(a.thrust_coeff_forward_n_per_rpm2, b.thrust_coeff_forward_n_per_rpm2);
    EXPECT_EQ(a.thrust_coeff_backward_n_per_rpm2, b.thrust_coeff_backward_n_per_rpm2);
    EXPECT_EQ(a.torque_coeff_forward_nm_per_rpm2, b.torque_coeff_forward_nm_per_rpm2);
    EXPECT_EQ(a.torque_coeff_backward_nm_per_rpm2, b.torque_coeff_backward_nm_per_rpm2);
    EXPECT_EQ(a.max_rpm, b.max_rpm);
    for (int k = 0; k < 3; ++k) {
      // CQ / CT = 0.3 in decimal; the double quotient may be an ulp off.
      EXPECT_NEAR(a.position_body_m(k), b.position_body_m(k), 1e-15) << "position " << k;
    }
  }
}

TEST(NeptuneDynTest, UrisDynAsPrintedIsUrisYamlWithTable3sRigidBody) {
  ImportReport report;
  const VehicleModel imported = MakeVehicleModel(ImportUris(Table3RigidBody(), &report));
  ExpectSameModel(imported, UrisYaml(), true);
}

TEST(NeptuneDynTest, DefaultSplitKeepsMfAndEveryOtherEntry) {
  ImportReport report;
  const v1::VehicleSpec spec = ImportUris({}, &report);
  const VehicleModel imported = MakeVehicleModel(spec);
  ExpectSameModel(imported, UrisYaml(), false);
  // mass = w / g with g = 9.81, as reported.
  EXPECT_DOUBLE_EQ(imported.mass_kg, 300.0 / 9.81);
  EXPECT_TRUE(report.Mentions("w"));
  EXPECT_TRUE(report.Mentions("Mf"));
}

TEST(NeptuneDynTest, TorqueCoefficientsBecomeLeverArmsAndEveryChoiceIsReported) {
  ImportReport report;
  (void)ImportUris({}, &report);
  // motor3's CQf (sign of motor2's) is read as a misprint, CQb's 3.5 % is noted.
  EXPECT_TRUE(report.Mentions("motor motor3.CQf"));
  EXPECT_TRUE(report.Mentions("motor motor2.CQb"));
  EXPECT_TRUE(report.Mentions("motor motor3.CQb"));
  bool misprint = false;
  for (const ImportNote& n : report.notes()) {
    if (n.field == "motor motor3.CQf" && n.message.find("misprint") != std::string::npos) {
      misprint = true;
      EXPECT_EQ(n.line, 76);  // "CQf <-0.000003883791> CQb <0.0000038835>" of motor3
    }
  }
  EXPECT_TRUE(misprint);
}

TEST(NeptuneDynTest, ReactionReadingKeepsCqAboutPa) {
  NeptuneOptions options;
  options.torque = NeptuneOptions::Torque::kReaction;
  ImportReport report;
  const v1::VehicleSpec spec = ImportUris(options, &report);
  ASSERT_EQ(spec.thrusters_size(), 4);
  const v1::ThrusterSpec& t = spec.thrusters(3);
  EXPECT_EQ(t.torque_coeff_forward_nm_per_rpm2(), -0.000003883791);
  EXPECT_EQ(t.torque_coeff_backward_nm_per_rpm2(), 0.0000038835);
  EXPECT_EQ(t.torque_axis_body().y(), 1.0);
  EXPECT_EQ(t.position_body_m().x(), 0.0);
}

// The surge step from rest: the imported URIS and uris.yaml fly the same trajectory.
TEST(NeptuneDynTest, SameSurgeStepResponseAsUrisYaml) {
  ImportReport report;
  const VehicleModel imported = MakeVehicleModel(ImportUris({}, &report));
  const VehicleModel yaml = UrisYaml();
  const EnvironmentModel env = MakeEnvironmentModel({});
  VehicleState start;
  start.p_WB_W_m = {0.0, 0.0, 5.0};
  for (const double rpm : {1000.0, -1000.0}) {
    SCOPED_TRACE(rpm);
    VehiclePlant a(imported, env, 1, start), b(yaml, env, 1, start);
    ActuatorCommands commands;
    commands.thruster = {rpm, rpm, 0.0, 0.0};
    for (int k = 0; k < 3000; ++k) {
      a.Step(commands, 0.01);
      b.Step(commands, 0.01);
      for (int i = 0; i < 6; ++i) {
        ASSERT_NEAR(a.state().nu_B(i), b.state().nu_B(i), 1e-12) << "nu " << i << " step " << k;
      }
      ASSERT_NEAR((a.state().p_WB_W_m - b.state().p_WB_W_m).norm(), 0.0, 1e-11) << "step " << k;
    }
    // First order: u_ss = 2 C_T |n| n / X_u, reached after 30 s (8.8 time constants).
    const double c_t = rpm > 0 ? 0.00001434760 : 0.000014780836;
    EXPECT_NEAR(a.state().nu_B(0), 2.0 * c_t * std::abs(rpm) * rpm / 17.51, 1e-3 * 1.64);
  }
}

std::string DynError(const std::string& text) {
  ImportReport report;
  try {
    (void)ImportNeptuneDyn(text, "BAD.DYN", "BAD", {}, &report);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(NeptuneDynTest, MalformedDynNamesFileAndLine) {
  const std::string good = ReadFileBytes(kDyn);
  std::string missing_close = good;
  missing_close.replace(missing_close.find("b <300.0>"), 9, "b <300.0");
  EXPECT_THAT(DynError(missing_close), HasSubstr("BAD.DYN:48: missing '>'"));
  std::string bad_number = good;
  bad_number.replace(bad_number.find("w <300.0>"), 9, "w <3OO.0>");
  EXPECT_THAT(DynError(bad_number), HasSubstr("BAD.DYN:50: w: '3OO.0' is not a number"));
  EXPECT_THAT(DynError(good + "\nthrust <1.0>\n"), HasSubstr("BAD.DYN:81: unknown key 'thrust'"));
  std::string short_matrix = good;
  short_matrix.replace(short_matrix.find("0.0 0.0 0.0 0.0 0.0 2.4>"), 24, "0.0 0.0 0.0 0.0 2.4>");
  EXPECT_THAT(DynError(short_matrix), HasSubstr("BAD.DYN:16: DLf: needs 36 numbers, got 35"));
}

}  // namespace
}  // namespace bathyray
