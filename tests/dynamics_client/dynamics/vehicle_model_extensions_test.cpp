// MakeVehicleModel's new fields: thruster models, DC motors, lookup tables, fins, hull
// and kinematic mode are read, and bad values are rejected naming field and value.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "dynamics_client/actuators/thruster.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

v1::VehicleSpec UrisSpec() {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml", &spec);
  return spec;
}

void ExpectRejected(const v1::VehicleSpec& spec, const std::string& field, const std::string& value) {
  try {
    MakeVehicleModel(spec);
    FAIL() << "expected std::invalid_argument for " << field;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
  }
}

TEST(VehicleModelExtensionsTest, ReadsModelsMotorsAndTables) {
  v1::VehicleSpec spec = UrisSpec();
  auto* motor = spec.mutable_thrusters(0)->mutable_dc_motor();
  motor->set_inertia_kgm2(0.01);
  motor->set_inductance_h(0.01);
  motor->set_resistance_ohm(1.0);
  motor->set_emf_constant_vs_per_rad(0.05);
  auto* table = spec.mutable_thrusters(1)->mutable_lookup_table();
  for (const double x : {-1000.0, 0.0, 1000.0}) table->add_command(x);
  for (const double y : {-10.0, 0.0, 12.0}) table->add_thrust_n(y);
  spec.mutable_thrusters(2)->mutable_dynamic_model1()->set_alpha_per_rad(0.01);
  spec.mutable_thrusters(2)->mutable_dynamic_model1()->set_beta_per_kgm2(10.0);
  spec.mutable_thrusters(3)->set_speed_time_constant_s(0.5);
  const VehicleModel model = MakeVehicleModel(spec);
  EXPECT_TRUE(model.thrusters[0].has_dc_motor);
  EXPECT_EQ(ThrusterCommandUnit(model.thrusters[0]), "V");
  EXPECT_EQ(model.thrusters[1].kind, ThrusterKind::kLookupTable);
  EXPECT_EQ(model.thrusters[2].kind, ThrusterKind::kDynamicModel1);
  EXPECT_EQ(ThrusterStateSize(model.thrusters[3]), 1);
  // No hull: the surface height is the sphere of the displaced volume.
  EXPECT_NEAR(model.hull_height_m, 0.385, 0.005);
}

TEST(VehicleModelExtensionsTest, RejectsBadThrusterModels) {
  v1::VehicleSpec spec = UrisSpec();
  spec.mutable_thrusters(0)->mutable_dc_motor()->set_inertia_kgm2(0.01);
  ExpectRejected(spec, "thrusters[0].dc_motor.inductance_h must be finite and > 0", "got 0");

  spec = UrisSpec();
  auto* table = spec.mutable_thrusters(1)->mutable_lookup_table();
  for (const double x : {0.0, 500.0, 400.0}) table->add_command(x);
  for (const double y : {0.0, 1.0, 2.0}) table->add_thrust_n(y);
  ExpectRejected(spec, "thrusters[1].lookup_table.command must be strictly increasing", "400");

  spec = UrisSpec();
  spec.mutable_thrusters(2)->mutable_axial_flow()->set_speed_commanded(true);
  spec.mutable_thrusters(2)->mutable_axial_flow()->set_gamma_per_kg(-1.0);
  ExpectRejected(spec, "thrusters[2].axial_flow.gamma_per_kg must be finite and > 0", "-1");

  spec = UrisSpec();
  spec.mutable_thrusters(3)->mutable_dynamic_model1()->set_alpha_per_rad(1.0);
  spec.mutable_thrusters(3)->mutable_dynamic_model1()->set_beta_per_kgm2(1.0);
  spec.mutable_thrusters(3)->mutable_dc_motor()->set_inertia_kgm2(1.0);
  ExpectRejected(spec, "thrusters[3].dc_motor cannot drive dynamic_model1", "");
}

TEST(VehicleModelExtensionsTest, RejectsBadFinsAndHulls) {
  v1::VehicleSpec spec = UrisSpec();
  auto* fin = spec.add_fins();
  fin->set_name("rudder");
  fin->mutable_lift_direction_body()->set_y(-1.0);
  fin->set_area_m2(0.01);
  fin->set_lift_slope_per_rad(0.5);
  fin->set_max_angle_rad(0.5);
  EXPECT_EQ(MakeVehicleModel(spec).fins.size(), 1u);
  *spec.add_fins() = *fin;
  ExpectRejected(spec, "fins[1].name \"rudder\" duplicates fins[0].name", "");
  spec.mutable_fins(1)->set_name("stern");
  spec.mutable_fins(1)->set_area_m2(-2.0);
  ExpectRejected(spec, "fins[1].area_m2 must be finite and > 0", "-2");
  spec.mutable_fins(1)->set_area_m2(0.01);
  spec.mutable_fins(1)->mutable_lift_direction_body()->set_x(1.0);
  ExpectRejected(spec, "fins[1].lift_direction_body must be a unit vector", "(1, -1, 0)");

  spec = UrisSpec();
  spec.mutable_hull()->set_length_m(1.0);
  spec.mutable_hull()->set_diameter_m(0.2);
  spec.mutable_hull()->set_spheroid_mass_properties(true);
  spec.mutable_hull()->set_spheroid_density_kgpm3(1026.0);
  spec.mutable_hull()->set_gravity_mps2(9.81);
  ExpectRejected(spec, "mass_kg must be left out with hull.spheroid_mass_properties", "");
  spec = UrisSpec();
  spec.mutable_hull()->set_length_m(0.1);
  spec.mutable_hull()->set_diameter_m(0.2);
  ExpectRejected(spec, "hull.length_m must be > hull.diameter_m", "0.1");
}

}  // namespace
}  // namespace bathyray
