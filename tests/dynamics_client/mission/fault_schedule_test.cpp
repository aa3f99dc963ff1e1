#include "dynamics_client/mission/fault_schedule.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bathyray {
namespace {

using ::testing::HasSubstr;

std::vector<FaultTargetNames> Targets() {
  return {{"URIS", {"motor0", "motor1", "motor2", "motor3"}, {"downward", "imu"}},
          {"REMUS", {"propeller"}, {"dvl"}}};
}

v1::FaultEvent ThrusterEvent(double start_s, double end_s, const std::string& thruster,
                             double efficiency, const std::string& vehicle = "") {
  v1::FaultEvent event;
  event.set_start_s(start_s);
  event.set_end_s(end_s);
  event.set_vehicle(vehicle);
  event.mutable_thruster_fault()->set_thruster(thruster);
  event.mutable_thruster_fault()->set_efficiency(efficiency);
  return event;
}

v1::FaultEvent SensorEvent(double start_s, double end_s, const std::string& sensor,
                           v1::SensorFaultKind kind, const std::string& vehicle = "") {
  v1::FaultEvent event;
  event.set_start_s(start_s);
  event.set_end_s(end_s);
  event.set_vehicle(vehicle);
  event.mutable_sensor_fault()->set_sensor(sensor);
  event.mutable_sensor_fault()->set_kind(kind);
  return event;
}

std::string ErrorOf(const google::protobuf::RepeatedPtrField<v1::FaultEvent>& events) {
  try {
    FaultSchedule schedule(events, Targets());
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

// Steps a schedule at dt from 0 to t_end and records, per fault, the step times at
// which it was reported started and ended.
struct Recorded {
  std::vector<std::vector<double>> starts, ends;
};
Recorded StepThrough(FaultSchedule* schedule, double dt_s, int steps) {
  Recorded recorded;
  recorded.starts.resize(schedule->faults().size());
  recorded.ends.resize(schedule->faults().size());
  std::vector<FaultTransition> transitions;
  for (int k = 0; k <= steps; ++k) {
    const double t_s = std::round(k * dt_s * 1e9) / 1e9;
    schedule->Step(t_s, &transitions);
    for (const FaultTransition& transition : transitions) {
      (transition.started ? recorded.starts : recorded.ends)[transition.fault_index].push_back(t_s);
    }
  }
  return recorded;
}

TEST(FaultScheduleTest, FiresAtItsTimeAndEndsAtEndS) {
  google::protobuf::RepeatedPtrField<v1::FaultEvent> events;
  *events.Add() = ThrusterEvent(12.5, 20.0, "motor1", 0.25);
  *events.Add() = SensorEvent(3.0, 0.0, "dvl", v1::SENSOR_FAULT_STUCK, "REMUS");
  events.Add()->set_start_s(29.99);
  events.Mutable(2)->set_end_s(31.0);
  events.Mutable(2)->mutable_render_server_loss();
  FaultSchedule schedule(events, Targets());
  ASSERT_EQ(schedule.faults().size(), 3u);
  EXPECT_EQ(schedule.faults()[0].vehicle_index, 0u);
  EXPECT_EQ(schedule.faults()[0].target_index, 1u);
  EXPECT_EQ(schedule.faults()[1].vehicle_index, 1u);

  const Recorded recorded = StepThrough(&schedule, 0.01, 4000);  // 0 .. 40 s
  EXPECT_EQ(recorded.starts[0], std::vector<double>{12.5});
  EXPECT_EQ(recorded.ends[0], std::vector<double>{20.0});
  EXPECT_EQ(recorded.starts[1], std::vector<double>{3.0});
  EXPECT_TRUE(recorded.ends[1].empty());  // end_s = 0: until the end
  EXPECT_EQ(recorded.starts[2], std::vector<double>{29.99});
  EXPECT_EQ(recorded.ends[2], std::vector<double>{31.0});

  // The stateless queries agree with the windows [start_s, end_s).
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 1, 12.49), 1.0);
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 1, 12.5), 0.25);
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 1, 19.99), 0.25);
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 1, 20.0), 1.0);
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 0, 15.0), 1.0);  // another thruster
  EXPECT_EQ(schedule.SensorFaultAt(1, 0, 2.99), v1::SENSOR_FAULT_KIND_UNSPECIFIED);
  EXPECT_EQ(schedule.SensorFaultAt(1, 0, 1e6), v1::SENSOR_FAULT_STUCK);
  EXPECT_EQ(schedule.SensorFaultAt(0, 0, 5.0), v1::SENSOR_FAULT_KIND_UNSPECIFIED);
  EXPECT_FALSE(schedule.RenderServerLost(29.98));
  EXPECT_TRUE(schedule.RenderServerLost(29.99));
  EXPECT_TRUE(schedule.RenderServerLost(30.999));
  EXPECT_FALSE(schedule.RenderServerLost(31.0));
}

TEST(FaultScheduleTest, OverlapsTakeTheLowestEfficiencyAndTheLatestSensorFault) {
  google::protobuf::RepeatedPtrField<v1::FaultEvent> events;
  *events.Add() = ThrusterEvent(1.0, 5.0, "motor0", 0.5);
  *events.Add() = ThrusterEvent(2.0, 3.0, "motor0", 0.0);
  *events.Add() = SensorEvent(1.0, 6.0, "imu", v1::SENSOR_FAULT_DROPOUT);
  *events.Add() = SensorEvent(2.0, 4.0, "imu", v1::SENSOR_FAULT_STUCK);
  FaultSchedule schedule(events, Targets());
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 0, 1.5), 0.5);
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 0, 2.5), 0.0);
  EXPECT_DOUBLE_EQ(schedule.ThrusterEfficiency(0, 0, 4.0), 0.5);
  EXPECT_EQ(schedule.SensorFaultAt(0, 1, 1.5), v1::SENSOR_FAULT_DROPOUT);
  EXPECT_EQ(schedule.SensorFaultAt(0, 1, 3.0), v1::SENSOR_FAULT_STUCK);
  EXPECT_EQ(schedule.SensorFaultAt(0, 1, 5.0), v1::SENSOR_FAULT_DROPOUT);
  EXPECT_EQ(schedule.SensorFaultAt(0, 1, 6.0), v1::SENSOR_FAULT_KIND_UNSPECIFIED);
}

TEST(FaultScheduleTest, StepReportsEndsBeforeStartsAndBlipsShorterThanAStep) {
  google::protobuf::RepeatedPtrField<v1::FaultEvent> events;
  *events.Add() = ThrusterEvent(0.0, 1.0, "motor2", 0.0);
  *events.Add() = ThrusterEvent(1.0, 2.0, "motor3", 0.0);
  *events.Add() = ThrusterEvent(1.2, 1.3, "motor3", 0.5);  // inside one 0.5 s step
  FaultSchedule schedule(events, Targets());
  std::vector<FaultTransition> transitions;
  schedule.Step(0.0, &transitions);  // start_s = 0 fires on the first step
  ASSERT_EQ(transitions.size(), 1u);
  EXPECT_EQ(transitions[0].fault_index, 0u);
  EXPECT_TRUE(transitions[0].started);
  schedule.Step(0.5, &transitions);
  EXPECT_TRUE(transitions.empty());
  schedule.Step(1.0, &transitions);
  ASSERT_EQ(transitions.size(), 2u);
  EXPECT_EQ(transitions[0].fault_index, 0u);
  EXPECT_FALSE(transitions[0].started);
  EXPECT_EQ(transitions[1].fault_index, 1u);
  EXPECT_TRUE(transitions[1].started);
  schedule.Step(1.5, &transitions);
  ASSERT_EQ(transitions.size(), 2u);
  EXPECT_EQ(transitions[0].fault_index, 2u);
  EXPECT_TRUE(transitions[0].started);
  EXPECT_EQ(transitions[1].fault_index, 2u);
  EXPECT_FALSE(transitions[1].started);
  EXPECT_THROW(schedule.Step(1.4, &transitions), std::invalid_argument);
}

TEST(FaultScheduleTest, RejectsBadEventsNamingFieldAndValue) {
  google::protobuf::RepeatedPtrField<v1::FaultEvent> events;
  *events.Add() = ThrusterEvent(1.0, 0.0, "motor9", 0.5);
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0].thruster_fault.thruster: no thruster "
                                         "\"motor9\" on vehicle \"URIS\" (has motor0, motor1"));
  *events.Mutable(0) = ThrusterEvent(1.0, 0.0, "motor0", 1.5);
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0].thruster_fault.efficiency must be in [0, 1], "
                                         "got 1.5"));
  *events.Mutable(0) = ThrusterEvent(-1.0, 0.0, "motor0", 0.5);
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0].start_s must be finite and >= 0, got -1"));
  *events.Mutable(0) = ThrusterEvent(5.0, 4.0, "motor0", 0.5);
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0].end_s must be 0 (until the end) or > "
                                         "start_s = 5, got 4"));
  *events.Mutable(0) = ThrusterEvent(1.0, 0.0, "propeller", 0.5, "ALVIN");
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0].vehicle: no vehicle \"ALVIN\" in the "
                                         "scenario (has URIS, REMUS)"));
  *events.Mutable(0) = SensorEvent(1.0, 0.0, "sonar", v1::SENSOR_FAULT_DROPOUT);
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0].sensor_fault.sensor: no sensor \"sonar\""));
  *events.Mutable(0) = SensorEvent(1.0, 0.0, "imu", v1::SENSOR_FAULT_KIND_UNSPECIFIED);
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0].sensor_fault.kind must be"));
  events.Mutable(0)->Clear();
  EXPECT_THAT(ErrorOf(events), HasSubstr("faults[0]: no fault given"));
  // A render server loss needs no vehicle, even when the scenario has none.
  events.Mutable(0)->mutable_render_server_loss();
  EXPECT_NO_THROW(FaultSchedule(events, {}));
  *events.Add() = ThrusterEvent(1.0, 0.0, "motor0", 0.5);
  EXPECT_THROW(FaultSchedule(events, {}), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
