#include "dynamics_client/mission/fault_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace bathyray {
namespace {

constexpr double kTimeToleranceS = 1e-9;

std::string JoinNames(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string joined;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) joined += ", ";
    joined += names[i];
  }
  return joined;
}

size_t FindName(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  return names.size();
}

}  // namespace

FaultSchedule::FaultSchedule(const google::protobuf::RepeatedPtrField<v1::FaultEvent>& events,
                             const std::vector<FaultTargetNames>& targets) {
  std::vector<std::string> vehicle_names;
  for (const auto& target : targets) vehicle_names.push_back(target.vehicle);
  for (int i = 0; i < events.size(); ++i) {
    const v1::FaultEvent& event = events.Get(i);
    const std::string field = "faults[" + std::to_string(i) + "]";
    auto fail = [&field](const std::string& what) {
      throw std::invalid_argument(field + what);
    };
    ResolvedFault fault;
    fault.event_index = static_cast<size_t>(i);
    if (!std::isfinite(event.start_s()) || event.start_s() < 0.0) {
      std::ostringstream message;
      message << ".start_s must be finite and >= 0, got " << event.start_s();
      fail(message.str());
    }
    if (!std::isfinite(event.end_s()) || (event.end_s() != 0.0 && event.end_s() <= event.start_s())) {
      std::ostringstream message;
      message << ".end_s must be 0 (until the end) or > start_s = " << event.start_s() << ", got "
              << event.end_s();
      fail(message.str());
    }
    fault.start_s = event.start_s();
    fault.end_s = event.end_s() == 0.0 ? std::numeric_limits<double>::infinity() : event.end_s();

    const bool needs_vehicle = event.fault_case() == v1::FaultEvent::kThrusterFault ||
                               event.fault_case() == v1::FaultEvent::kSensorFault;
    if (needs_vehicle) {
      if (targets.empty()) fail(": the scenario has no vehicle for this fault");
      if (event.vehicle().empty()) {
        fault.vehicle_index = 0;
      } else {
        fault.vehicle_index = FindName(vehicle_names, event.vehicle());
        if (fault.vehicle_index == targets.size()) {
          fail(".vehicle: no vehicle \"" + event.vehicle() + "\" in the scenario (has " +
               JoinNames(vehicle_names) + ")");
        }
      }
    }
    const FaultTargetNames* target = needs_vehicle ? &targets[fault.vehicle_index] : nullptr;

    switch (event.fault_case()) {
      case v1::FaultEvent::kThrusterFault: {
        const v1::ThrusterFault& thruster = event.thruster_fault();
        fault.kind = FaultKind::kThruster;
        fault.target_index = FindName(target->thrusters, thruster.thruster());
        if (fault.target_index == target->thrusters.size()) {
          fail(".thruster_fault.thruster: no thruster \"" + thruster.thruster() +
               "\" on vehicle \"" + target->vehicle + "\" (has " + JoinNames(target->thrusters) +
               ")");
        }
        if (!(thruster.efficiency() >= 0.0 && thruster.efficiency() <= 1.0)) {
          std::ostringstream message;
          message << ".thruster_fault.efficiency must be in [0, 1], got " << thruster.efficiency();
          fail(message.str());
        }
        fault.efficiency = thruster.efficiency();
        std::ostringstream description;
        description << "thruster " << thruster.thruster() << " of " << target->vehicle
                    << " at efficiency " << thruster.efficiency();
        fault.description = description.str();
        break;
      }
      case v1::FaultEvent::kSensorFault: {
        const v1::SensorFault& sensor = event.sensor_fault();
        fault.kind = FaultKind::kSensor;
        fault.target_index = FindName(target->sensors, sensor.sensor());
        if (fault.target_index == target->sensors.size()) {
          fail(".sensor_fault.sensor: no sensor \"" + sensor.sensor() + "\" on vehicle \"" +
               target->vehicle + "\" (has " + JoinNames(target->sensors) + ")");
        }
        if (sensor.kind() != v1::SENSOR_FAULT_DROPOUT && sensor.kind() != v1::SENSOR_FAULT_STUCK) {
          fail(".sensor_fault.kind must be SENSOR_FAULT_DROPOUT or SENSOR_FAULT_STUCK, got " +
               std::to_string(static_cast<int>(sensor.kind())));
        }
        fault.sensor_kind = sensor.kind();
        fault.description = "sensor " + sensor.sensor() + " of " + target->vehicle +
                            (sensor.kind() == v1::SENSOR_FAULT_DROPOUT ? " drops out"
                                                                       : " is stuck");
        break;
      }
      case v1::FaultEvent::kRenderServerLoss:
        fault.kind = FaultKind::kRenderServerLoss;
        fault.description = "render server lost";
        break;
      default:
        fail(": no fault given (set thruster_fault, sensor_fault or render_server_loss)");
    }
    faults_.push_back(std::move(fault));
  }
  active_.assign(faults_.size(), 0);
}

bool FaultSchedule::IsActive(size_t fault_index, double t_s) const {
  const ResolvedFault& fault = faults_.at(fault_index);
  return t_s + kTimeToleranceS >= fault.start_s && t_s + kTimeToleranceS < fault.end_s;
}

double FaultSchedule::ThrusterEfficiency(size_t vehicle_index, size_t thruster_index,
                                         double t_s) const {
  double efficiency = 1.0;
  for (size_t i = 0; i < faults_.size(); ++i) {
    const ResolvedFault& fault = faults_[i];
    if (fault.kind == FaultKind::kThruster && fault.vehicle_index == vehicle_index &&
        fault.target_index == thruster_index && IsActive(i, t_s)) {
      efficiency = std::min(efficiency, fault.efficiency);
    }
  }
  return efficiency;
}

v1::SensorFaultKind FaultSchedule::SensorFaultAt(size_t vehicle_index, size_t sensor_index,
                                                 double t_s) const {
  v1::SensorFaultKind kind = v1::SENSOR_FAULT_KIND_UNSPECIFIED;
  double latest_start_s = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < faults_.size(); ++i) {
    const ResolvedFault& fault = faults_[i];
    if (fault.kind == FaultKind::kSensor && fault.vehicle_index == vehicle_index &&
        fault.target_index == sensor_index && IsActive(i, t_s) &&
        fault.start_s >= latest_start_s) {
      latest_start_s = fault.start_s;
      kind = fault.sensor_kind;
    }
  }
  return kind;
}

bool FaultSchedule::RenderServerLost(double t_s) const {
  for (size_t i = 0; i < faults_.size(); ++i) {
    if (faults_[i].kind == FaultKind::kRenderServerLoss && IsActive(i, t_s)) return true;
  }
  return false;
}

void FaultSchedule::Step(double t_s, std::vector<FaultTransition>* transitions) {
  if (transitions == nullptr) throw std::invalid_argument("FaultSchedule::Step: transitions is null");
  if (!std::isfinite(t_s) || t_s < last_step_s_) {
    std::ostringstream message;
    message << "FaultSchedule::Step: t_s must be finite and >= the previous step "
            << last_step_s_ << ", got " << t_s;
    throw std::invalid_argument(message.str());
  }
  transitions->clear();
  transitions->reserve(2 * faults_.size());  // allocates on the first call only
  const double previous_s = last_step_s_;
  last_step_s_ = t_s;
  for (size_t i = 0; i < faults_.size(); ++i) {
    if (active_[i] && !IsActive(i, t_s)) {
      active_[i] = 0;
      transitions->push_back({i, false});
    }
  }
  for (size_t i = 0; i < faults_.size(); ++i) {
    if (!active_[i] && IsActive(i, t_s)) {
      active_[i] = 1;
      transitions->push_back({i, true});
    } else if (!active_[i] && faults_[i].start_s > previous_s + kTimeToleranceS &&
               faults_[i].end_s <= t_s + kTimeToleranceS) {
      // Shorter than the step: it came and went since the previous call.
      transitions->push_back({i, true});
      transitions->push_back({i, false});
    }
  }
}

}  // namespace bathyray
