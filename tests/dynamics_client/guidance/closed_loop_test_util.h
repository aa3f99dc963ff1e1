// Closed-loop flights for the guidance tests: a MissionController driving the real
// VehiclePlant (no current), with the altitude given analytically by a seabed function.
#pragma once

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "proto/frames.h"
#include "proto/message_file.h"

namespace bathyray::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline VehicleModel LoadVehicle(const std::string& file, bool kinematic = false) {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/" + file, &spec);
  spec.set_kinematic_only(kinematic);
  return MakeVehicleModel(spec);
}

// The shipped vehicles, loaded once.
inline const VehicleModel& Uris() {
  static const VehicleModel model = LoadVehicle("uris.yaml");
  return model;
}
inline const VehicleModel& Remus() {
  static const VehicleModel model = LoadVehicle("remus100.yaml");
  return model;
}

inline VehicleState StartState(double north_m, double east_m, double depth_m,
                               double heading_rad) {
  VehicleState state;
  state.p_WB_W_m = Eigen::Vector3d(north_m, east_m, depth_m);
  state.q_WB = QuaternionFromRollPitchYaw({0.0, 0.0, heading_rad});
  return state;
}

// Seabed depth (m, down) at (north, east); NaN for "no altitude".
using SeabedFn = std::function<double(double north_m, double east_m)>;

struct Flight {
  VehicleModel model;
  EnvironmentModel environment;
  VehiclePlant plant;
  MissionController controller;
  ActuatorCommands commands;
  double t_s = 0.0;

  Flight(const VehicleModel& vehicle, const v1::MissionSpec& mission, const VehicleState& start)
      : model(vehicle), plant(model, environment, 1, start), controller(mission, model) {}

  double Altitude(const SeabedFn& seabed) const {
    if (!seabed) return std::numeric_limits<double>::quiet_NaN();
    const VehicleState& s = plant.state();
    return seabed(s.p_WB_W_m.x(), s.p_WB_W_m.y()) - s.p_WB_W_m.z();
  }

  // Flies for duration_s at dt_s; after each step calls on_step (if given).
  void Fly(double duration_s, double dt_s, const SeabedFn& seabed = nullptr,
           const std::function<void(const Flight&)>& on_step = nullptr) {
    const int steps = static_cast<int>(std::lround(duration_s / dt_s));
    for (int k = 0; k < steps; ++k) {
      controller.Update(t_s, dt_s, plant.state(), Altitude(seabed), &commands);
      plant.Step(commands, dt_s);
      t_s += dt_s;
      if (on_step) on_step(*this);
    }
  }

  double heading_rad() const { return RollPitchYawFromQuaternion(plant.state().q_WB).yaw_rad; }
  double pitch_rad() const { return RollPitchYawFromQuaternion(plant.state().q_WB).pitch_rad; }
  double depth_m() const { return plant.state().p_WB_W_m.z(); }
};

inline v1::MissionSpec StraightLeg(double north_m, double east_m, double depth_m,
                                   double speed_mps) {
  v1::MissionSpec mission;
  auto* waypoint = mission.mutable_waypoints()->add_waypoints();
  waypoint->set_north_m(north_m);
  waypoint->set_east_m(east_m);
  waypoint->set_depth_m(depth_m);
  mission.mutable_waypoints()->set_speed_mps(speed_mps);
  return mission;
}

}  // namespace bathyray::testing
