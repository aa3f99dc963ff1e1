#include "dynamics_client/mission/vehicle_stepper.h"

#include <algorithm>
#include <numbers>

#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/mission/run_clock.h"
#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

VehicleState InitialState(const VehicleSetup& setup) {
  VehicleState state;
  state.p_WB_W_m = ToEigen(setup.initial_pose_ned.position_m());
  state.q_WB = ToEigen(setup.initial_pose_ned.orientation());
  for (int i = 0; i < 6; ++i) state.nu_B(i) = setup.initial_nu_B[static_cast<size_t>(i)];
  return state;
}

}  // namespace

VehicleStepper::VehicleStepper(const VehicleSetup& setup, const EnvironmentModel& environment,
                               uint64_t seed, ControlHook* control)
    : setup_(setup),
      environment_(environment),
      model_(MakeVehicleModel(setup.vehicle)),
      plant_(model_, environment, seed, InitialState(setup)),
      control_(control) {
  commands_.thruster.assign(model_.thrusters.size(), 0.0);
  commands_.fin_angle_rad.assign(model_.fins.size(), 0.0);
  for (size_t i = 0; i < model_.thrusters.size(); ++i) thruster_index_[model_.thrusters[i].name] = i;
  for (size_t i = 0; i < model_.fins.size(); ++i) fin_index_[model_.fins[i].name] = i;
  if (setup.mission) mission_.emplace(*setup.mission, model_, "mission");
}

void VehicleStepper::UpdateCommands(double t_s, double dt_s, double altitude_m) {
  while (next_command_ < setup_.commands.size() &&
         setup_.commands[next_command_].start_s() <= t_s + kTimeEpsilonS) {
    const v1::CommandSegment& segment = setup_.commands[next_command_];
    for (const auto& [name, value] : segment.thruster_rpm()) {
      commands_.thruster[thruster_index_.at(name)] = value;
    }
    for (const auto& [name, deg] : segment.fin_deg()) {
      commands_.fin_angle_rad[fin_index_.at(name)] = deg * std::numbers::pi / 180.0;
    }
    if (segment.body_velocity_size() == 6) {
      for (int i = 0; i < 6; ++i) commands_.body_velocity_B(i) = segment.body_velocity(i);
    }
    ++next_command_;
  }
  if (mission_) mission_->Update(t_s, dt_s, plant_.state(), altitude_m, &commands_);
  if (control_ != nullptr) control_->ApplyCommands(t_s, dt_s, plant_.state(), &commands_);
}

void VehicleStepper::ApplyThrusterFaults(const FaultSchedule& schedule, size_t vehicle_index,
                                         double t_s) {
  for (size_t i = 0; i < model_.thrusters.size(); ++i) {
    plant_.SetThrusterEfficiency(i, schedule.ThrusterEfficiency(vehicle_index, i, t_s));
  }
}

void VehicleStepper::Step(double dt_s) {
  const Eigen::Vector3d p_before = plant_.state().p_WB_W_m;
  plant_.Step(commands_, dt_s);
  distance_m_ += (plant_.state().p_WB_W_m - p_before).norm();
  max_speed_mps_ = std::max(max_speed_mps_, plant_.state().nu_B.head<3>().norm());
}

TrueMotion VehicleStepper::Truth(double t_s) const {
  TrueMotion motion;
  motion.t_s = t_s;
  motion.p_WB_W_m = plant_.state().p_WB_W_m;
  motion.q_WB = plant_.state().q_WB;
  motion.nu_B = plant_.state().nu_B;
  motion.nu_dot_B = plant_.body_acceleration_B();
  motion.current_W_mps = plant_.current_W_mps();
  motion.water_density_kgpm3 = environment_.water_density_kgpm3;
  return motion;
}

}  // namespace bathyray
