// Flies autopilot set-points (depth, heading, speed: vehicle_service.proto
// AutopilotSetpoint) with the client's own mission controller (guidance/
// mission_controller.h): a straight line-of-sight leg from where the set-point was
// received along the commanded heading, at the commanded depth and speed. Shared by the
// control port and the browser console.
// Thread safety: one thread (the run's).
#pragma once

#include <optional>
#include <string>

#include "bathyray/v1/vehicle_service.pb.h"
#include "dynamics_client/actuators/actuator_commands.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/guidance/mission_controller.h"

namespace bathyray {

class SetpointPilot {
 public:
  SetpointPilot(const VehicleModel& model, double water_density_kgpm3)
      : model_(&model), water_density_kgpm3_(water_density_kgpm3) {}

  // Rebuilds the leg when the set-point differs from the one flown (the same set-point
  // sent again keeps the leg). Returns the error (and flies nothing), or empty.
  std::string Set(const v1::AutopilotSetpoint& setpoint, const VehicleState& state);
  bool active() const { return controller_.has_value(); }
  // The commands of one step; requires active().
  void Update(double t_s, double dt_s, const VehicleState& state, ActuatorCommands* commands);
  void Reset() { controller_.reset(); }

 private:
  const VehicleModel* model_;
  double water_density_kgpm3_;
  std::optional<MissionController> controller_;
  v1::AutopilotSetpoint setpoint_;
};

}  // namespace bathyray
