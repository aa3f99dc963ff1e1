#include "dynamics_client/mission/internal_sensor_tracks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics_client/mission/run_clock.h"
#include "tests/dynamics_client/mission/sensor_tracks_test_util.h"

namespace bathyray {
namespace {

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// Level, at rest, at depth_m over the flat 30 m seabed.
TrueMotion MotionAt(double t_s, double depth_m) {
  TrueMotion motion;
  motion.t_s = t_s;
  motion.p_WB_W_m = {100.0, 100.0, depth_m};
  return motion;
}

v1::SensorConfig Imu(double rate_hz) {
  v1::SensorConfig config;
  config.set_name("imu");
  config.set_rate_hz(rate_hz);
  config.mutable_imu();
  return config;
}

v1::SensorConfig Dvl() {
  v1::SensorConfig config;
  config.set_name("dvl");
  config.set_rate_hz(5.0);
  config.mutable_dvl()->set_beam_angle_rad(0.5235987755982988);  // 30 deg Janus beams
  config.mutable_dvl()->set_beam_half_angle_rad(0.01);
  config.mutable_dvl()->set_max_altitude_m(60.0);
  return config;
}

std::string Base(const std::string& name) { return ::testing::TempDir() + "internal_tracks_" + name; }

TEST(InternalSensorTracksTest, SensorsWithoutRaysAreSampledAtTheirRateOnTheStepsDue) {
  const v1::SensorConfig imu = Imu(10.0);
  RecordingControlHook hook;
  InternalSensorTracks tracks(&hook);
  ASSERT_EQ(tracks.Add(imu, 1, Base("imu")), 0u);
  v1::Scenario scenario;
  scenario.set_duration_s(1.0);
  const RunClock clock = MakeRunClock(scenario);
  uint64_t sequence = 0;
  size_t due_steps = 0;
  for (uint64_t step = 0; step <= clock.steps; ++step) {
    const double t_s = StepTime(clock, step);
    if (!tracks.AnyDue(t_s, clock.duration_s)) continue;
    ++due_steps;
    tracks.RequestDue(MotionAt(t_s, 5.0), clock.duration_s, "", false, &sequence, nullptr);
  }
  EXPECT_EQ(due_steps, 11u);  // 0, 0.1, ..., 1 s
  EXPECT_EQ(sequence, 0u);    // no rays
  const SensorSummary summary = tracks.Finish(0);
  EXPECT_EQ(summary.kind, "imu");
  EXPECT_EQ(summary.frames, 11u);
  EXPECT_EQ(summary.returns, 11u);
  const auto rows = ReadCsv(Base("imu") + ".csv");
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[4][0], "0.3");
  ASSERT_EQ(hook.readings.size(), 11u);
  EXPECT_EQ(hook.readings[0], "imu");
  EXPECT_EQ(hook.reading_times_s[10], 1.0);
}

TEST(InternalSensorTracksTest, ADroppedOutSensorStillWritesItsRowsInvalid) {
  const v1::SensorConfig imu = Imu(10.0);
  InternalSensorTracks tracks(nullptr);
  tracks.Add(imu, 1, Base("imu_dropout"));
  uint64_t sequence = 0;
  tracks.RequestDue(MotionAt(0.0, 5.0), 1.0, "", false, &sequence, nullptr);
  tracks.SetFault(0, v1::SENSOR_FAULT_DROPOUT);
  tracks.RequestDue(MotionAt(0.1, 5.0), 1.0, "", false, &sequence, nullptr);
  tracks.SetFault(0, v1::SENSOR_FAULT_KIND_UNSPECIFIED);
  tracks.RequestDue(MotionAt(0.2, 5.0), 1.0, "", false, &sequence, nullptr);
  const SensorSummary summary = tracks.Finish(0);
  EXPECT_EQ(summary.frames, 3u);
  EXPECT_EQ(summary.returns, 2u);
  const auto rows = ReadCsv(Base("imu_dropout") + ".csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1][1], "1");
  EXPECT_EQ(rows[2][1], "0");
  EXPECT_EQ(rows[3][1], "1");
}

TEST(InternalSensorTracksTest, TheDvlsRaysAreTracedAndItsAltitudeFeedsTheAutopilots) {
  FlatSeabedService service;
  const v1::SensorConfig dvl = Dvl();
  InternalSensorTracks tracks(nullptr);
  tracks.Add(dvl, 3, Base("dvl"));
  EXPECT_TRUE(std::isnan(tracks.altitude_m()));
  uint64_t sequence = 10;
  RunSummary run;
  tracks.RequestDue(MotionAt(0.0, 5.0), 1.0, service.scene_id, false, &sequence,
                    service.stream.get());
  EXPECT_EQ(sequence, 14u);  // one request per beam
  tracks.Collect(service.stream.get(), /*wait=*/true, &run);
  EXPECT_EQ(run.frames_ok, 4u);
  EXPECT_EQ(run.frames_failed, 0u) << run.first_error;
  // 25 m above the seabed (the beams' cones and range bins cost a little).
  EXPECT_NEAR(tracks.altitude_m(), 25.0, 0.3);

  tracks.RequestDue(MotionAt(0.2, 10.0), 1.0, service.scene_id, false, &sequence,
                    service.stream.get());
  tracks.Collect(service.stream.get(), /*wait=*/true, &run);
  EXPECT_NEAR(tracks.altitude_m(), 20.0, 0.3);
  const SensorSummary summary = tracks.Finish(0);
  EXPECT_EQ(summary.frames, 2u);
  EXPECT_NEAR(summary.min_range_m, 20.0, 0.3);
  EXPECT_NEAR(summary.max_range_m, 25.0, 0.3);
  EXPECT_NEAR(summary.mean_range_m, 22.5, 0.3);
  EXPECT_EQ(tracks.frames_faulted(), 0u);
}

TEST(InternalSensorTracksTest, DuringAServerLossRaysFailUntracedAndTheSampleIsInvalid) {
  FlatSeabedService service;
  const v1::SensorConfig dvl = Dvl();
  InternalSensorTracks tracks(nullptr);
  tracks.Add(dvl, 3, Base("dvl_lost"));
  uint64_t sequence = 0;
  RunSummary run;
  tracks.RequestDue(MotionAt(0.0, 5.0), 1.0, service.scene_id, /*server_down=*/true,
                    &sequence, service.stream.get());
  EXPECT_EQ(tracks.frames_faulted(), 4u);
  tracks.Collect(service.stream.get(), /*wait=*/false, &run);  // failed rays are in at once
  EXPECT_EQ(run.frames_failed, 4u);
  EXPECT_EQ(run.first_error_sequence, 0u);
  EXPECT_EQ(run.first_error, "dvl ray: render server lost (scheduled fault); ray not traced");
  EXPECT_TRUE(std::isnan(tracks.altitude_m()));
  const SensorSummary summary = tracks.Finish(0);
  EXPECT_EQ(summary.frames, 1u);
  EXPECT_EQ(summary.returns, 0u);
  const auto rows = ReadCsv(Base("dvl_lost") + ".csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][1], "0");
}

TEST(InternalSensorTracksTest, AContactSensorCountsCollisionsFromTheFirstOne) {
  FlatSeabedService service;
  v1::SensorConfig contact;
  contact.set_name("contact");
  contact.set_rate_hz(10.0);
  contact.mutable_contact()->set_hull_radius_m(0.5);
  contact.mutable_contact()->set_ray_half_angle_rad(0.05);
  InternalSensorTracks tracks(nullptr);
  tracks.Add(contact, 5, Base("contact"));
  uint64_t sequence = 0;
  RunSummary run;
  for (int k = 0; k < 3; ++k) {
    const double t_s = 0.1 * k;
    // Clear of the seabed, then 0.2 m above it twice.
    tracks.RequestDue(MotionAt(t_s, k == 0 ? 20.0 : 29.8), 1.0, service.scene_id, false,
                      &sequence, service.stream.get());
    tracks.Collect(service.stream.get(), /*wait=*/true, &run);
  }
  EXPECT_EQ(run.frames_failed, 0u) << run.first_error;
  EXPECT_EQ(tracks.collisions(), 2u);
  EXPECT_EQ(tracks.first_collision_t_s(), 0.1);
  tracks.Finish(0);
}

}  // namespace
}  // namespace bathyray
