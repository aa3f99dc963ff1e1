// The scenario's schedule of faults (emergencies of seed 000, FEFU simulator §V):
// thruster failure or loss of efficiency, sensor dropout or stuck value, render server
// loss. Built once from the scenario's `repeated FaultEvent faults` and the names of the
// vehicles, thrusters and sensors; then answers, at a simulated time t, which faults are
// active and (stepping forward) which started or ended since the previous step.
//
// An event is active on [start_s, end_s) (end_s = 0: forever), with times compared with
// a 1e-9 s tolerance so that step times like 29.99 match a start_s of 29.99.
//
// Thread safety: the const queries may be called concurrently; Step is not const.
// No heap allocation in the queries, nor in Step after its first call (it reserves
// the output vector's capacity once).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <google/protobuf/repeated_ptr_field.h>

#include "bathyray/v1/fault.pb.h"

namespace bathyray {

// The names a schedule is validated against, per vehicle, in the scenario's order.
struct FaultTargetNames {
  std::string vehicle;
  std::vector<std::string> thrusters;  // model.thrusters[i].name
  std::vector<std::string> sensors;    // every sensor the vehicle carries in this run
};

enum class FaultKind { kThruster, kSensor, kRenderServerLoss };

// One validated event with its names resolved to indices.
struct ResolvedFault {
  size_t event_index = 0;  // position in the scenario's faults list
  FaultKind kind = FaultKind::kThruster;
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();  // +inf: until the end
  size_t vehicle_index = 0;   // into the FaultTargetNames list (0 for server loss)
  size_t target_index = 0;    // thruster or sensor index on that vehicle
  double efficiency = 1.0;    // kThruster only
  v1::SensorFaultKind sensor_kind = v1::SENSOR_FAULT_KIND_UNSPECIFIED;  // kSensor only
  std::string description;    // e.g. "thruster motor0 of URIS at efficiency 0.5"
};

struct FaultTransition {
  size_t fault_index = 0;  // into FaultSchedule::faults()
  bool started = true;     // false: ended
};

class FaultSchedule {
 public:
  FaultSchedule() = default;
  // Throws std::invalid_argument naming the field path and the value, e.g.
  // "faults[1].thruster_fault.thruster: no thruster \"motor9\" on vehicle \"URIS\"
  // (has motor0, motor1, motor2, motor3)", when: no fault kind is set; start_s is not
  // finite and >= 0; end_s is not finite, or is non-zero and <= start_s; vehicle names
  // no vehicle (or there are no vehicles); a thruster or sensor name is unknown;
  // efficiency is not in [0, 1]; the sensor kind is unspecified or unknown.
  FaultSchedule(const google::protobuf::RepeatedPtrField<v1::FaultEvent>& events,
                const std::vector<FaultTargetNames>& targets);

  const std::vector<ResolvedFault>& faults() const { return faults_; }
  bool empty() const { return faults_.empty(); }

  // Whether faults()[fault_index] is active at t_s.
  bool IsActive(size_t fault_index, double t_s) const;

  // The efficiency of a thruster at t_s: the lowest efficiency of the active thruster
  // faults on it, 1 when none.
  double ThrusterEfficiency(size_t vehicle_index, size_t thruster_index, double t_s) const;

  // The active fault kind of a sensor at t_s (the one that started last; ties: the later
  // event), SENSOR_FAULT_KIND_UNSPECIFIED when the sensor is healthy.
  v1::SensorFaultKind SensorFaultAt(size_t vehicle_index, size_t sensor_index,
                                    double t_s) const;

  // Whether a render server loss is active at t_s.
  bool RenderServerLost(double t_s) const;

  // Advances to t_s (non-decreasing between calls; the first call compares against
  // "nothing active") and writes into *transitions (cleared first) the faults that
  // started or ended since the previous call: ends first, then starts, each in event
  // order; a fault that started and ended between two calls is reported as a start
  // followed by an end. Throws std::invalid_argument if t_s is not finite or goes
  // backwards.
  void Step(double t_s, std::vector<FaultTransition>* transitions);

 private:
  std::vector<ResolvedFault> faults_;
  std::vector<char> active_;  // per fault, as of the last Step
  double last_step_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace bathyray
