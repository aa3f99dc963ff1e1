#include "dynamics_client/ui/console_description.h"

#include <exception>
#include <vector>

#include "dynamics_client/actuators/thruster.h"
#include "dynamics_client/control/control_messages.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "dynamics_client/ui/name_units.h"

namespace bathyray {
namespace {

constexpr const char* kNavigationFields[] = {"x_m",     "y_m",     "z_m",     "roll_rad",
                                             "pitch_rad", "yaw_rad", "u_mps",   "v_mps",
                                             "w_mps",   "p_radps", "q_radps", "r_radps"};

v1::ConsoleField Field(const std::string& name, std::string_view unit) {
  v1::ConsoleField field;
  field.set_name(name);
  field.set_unit(std::string(unit));
  return field;
}

}  // namespace

void DescribeMap(const BathymetryMap& map, const v1::Scenario& scenario, v1::ConsoleMap* out) {
  out->set_north_min_m(map.north_min_m);
  out->set_north_max_m(map.north_max_m);
  out->set_east_min_m(map.east_min_m);
  out->set_east_max_m(map.east_max_m);
  out->set_depth_min_m(map.depth_min_m);
  out->set_depth_max_m(map.depth_max_m);
  *out->mutable_areas() = scenario.areas();
}

std::string DescribePlannedPath(const VehicleSetup& vehicle, const ControlVehicleInfo& info,
                                v1::ConsoleMap* out) {
  out->clear_planned_path();
  const v1::Vector3& start = vehicle.initial_pose_ned.position_m();
  v1::PolygonVertex* first = out->add_planned_path();
  first->set_north_m(start.x());
  first->set_east_m(start.y());
  if (!vehicle.mission) return {};
  try {
    const MissionController controller(*vehicle.mission, *info.model, "mission",
                                       info.water_density_kgpm3);
    for (const MissionWaypoint& waypoint : controller.waypoints()) {
      v1::PolygonVertex* vertex = out->add_planned_path();
      vertex->set_north_m(waypoint.north_m);
      vertex->set_east_m(waypoint.east_m);
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

std::string SensorTypeName(const v1::SensorConfig& config) {
  const google::protobuf::FieldDescriptor* field =
      config.GetDescriptor()->FindFieldByNumber(static_cast<int>(config.spec_case()));
  return field == nullptr ? std::string() : field->name();
}

bool IsRenderedSensor(const v1::SensorConfig& config) {
  return config.has_echo_sounder() || config.has_side_scan() || config.has_multibeam() ||
         config.has_camera();
}

void AddNavigationFields(v1::ConsoleInterface* out) {
  for (const char* name : kNavigationFields) *out->add_fields() = Field(name, UnitOfName(name));
}

void AddRenderedSensorFields(v1::ConsoleInterface* out) {
  for (const char* field : {"frames", "late", "failed"}) *out->add_fields() = Field(field, "");
}

void AddReadingFields(std::string_view csv_header, v1::ConsoleInterface* out) {
  const std::vector<std::string> columns = SplitCsvColumns(csv_header);
  for (size_t i = 2; i < columns.size(); ++i) {
    *out->add_fields() = Field(columns[i], UnitOfName(columns[i]));
  }
}

void AddThrusterFields(const VehicleModel& model, v1::ConsoleInterface* out) {
  for (const ThrusterModel& thruster : model.thrusters) {
    v1::ConsoleField field = Field(thruster.name, ThrusterCommandUnit(thruster));
    if (thruster.max_rpm > 0.0 && field.unit() == "rpm") {
      field.set_has_range(true);
      field.set_min(-thruster.max_rpm);
      field.set_max(thruster.max_rpm);
    }
    *out->add_fields() = field;
  }
}

void AddFinFields(const VehicleModel& model, v1::ConsoleInterface* out) {
  for (const FinModel& fin : model.fins) {
    v1::ConsoleField field = Field(fin.name, "rad");
    if (fin.max_angle_rad > 0.0) {
      field.set_has_range(true);
      field.set_min(-fin.max_angle_rad);
      field.set_max(fin.max_angle_rad);
    }
    *out->add_fields() = field;
  }
}

void AddMissionFields(v1::ConsoleInterface* out) {
  for (const char* field : {"distance_m", "coverage_m2", "remaining_s"}) {
    *out->add_fields() = Field(field, UnitOfName(field));
  }
}

void AddFaultFields(v1::ConsoleInterface* out) { *out->add_fields() = Field("active", ""); }

}  // namespace bathyray
