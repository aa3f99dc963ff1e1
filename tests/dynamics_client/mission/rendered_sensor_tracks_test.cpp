#include "dynamics_client/mission/rendered_sensor_tracks.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "dynamics_client/sensors/default_specs.h"
#include "tests/dynamics_client/mission/sensor_tracks_test_util.h"

namespace bathyray {
namespace {

// Keeps every frame it is given.
class RecordingLog final : public SensorLog {
 public:
  void Add(const v1::RenderResult& frame, bool late) override {
    frames.push_back(frame);
    lates.push_back(late);
  }
  void AddWithVehiclePose(const v1::RenderResult& frame, bool late,
                          const v1::Pose& X_WB) override {
    Add(frame, late);
    poses.push_back(X_WB);
  }
  SensorSummary Finish() override {
    SensorSummary summary;
    summary.frames = frames.size();
    return summary;
  }
  std::vector<v1::RenderResult> frames;
  std::vector<bool> lates;
  std::vector<v1::Pose> poses;
};

v1::SensorConfig Echo(double rate_hz) {
  v1::SensorConfig config;
  config.set_name("echo");
  config.set_rate_hz(rate_hz);
  *config.mutable_echo_sounder() = DefaultEchoSounderSpec();
  return config;
}

VehicleState At(double depth_m) {
  VehicleState state;
  state.p_WB_W_m = {100.0, 100.0, depth_m};
  return state;
}

struct EchoTrack {
  explicit EchoTrack(ControlHook* control = nullptr, double start_s = 0.0) : tracks(control) {
    auto owned = std::make_unique<RecordingLog>();
    log = owned.get();
    tracks.Add(config, 9, start_s, 0.0, std::move(owned));
  }
  const v1::SensorConfig config = Echo(5.0);
  RenderedSensorTracks tracks;
  RecordingLog* log = nullptr;
};

TEST(RenderedSensorTracksTest, FramesAreRequestedAtTheirRateFromTheStartAndLoggedInOrder) {
  FlatSeabedService service;
  RecordingControlHook hook;
  EchoTrack echo(&hook, /*start_s=*/0.1);
  const Pacer pacer(v1::Pacing{});
  uint64_t sequence = 0;
  RunSummary run;
  for (int step = 0; step <= 50; ++step) {
    const double t_s = 0.01 * step;
    echo.tracks.RequestDue(t_s, 0.5, At(5.0), service.scene_id, false, &sequence,
                           service.stream.get());
  }
  echo.tracks.Collect(service.stream.get(), pacer, /*wait=*/true, &run);
  ASSERT_EQ(sequence, 3u);  // 0.1, 0.3, 0.5 s
  ASSERT_EQ(echo.log->frames.size(), 3u);
  EXPECT_EQ(run.frames_ok, 3u);
  EXPECT_EQ(run.frames_late, 0u);
  for (size_t k = 0; k < 3; ++k) {
    const v1::RenderResult& frame = echo.log->frames[k];
    EXPECT_EQ(frame.sequence(), k);
    EXPECT_EQ(frame.status_code(), 0) << frame.status_message();
    EXPECT_NEAR(frame.echo_sounder().range_m(), 25.0, 0.05);
    EXPECT_NEAR(frame.echo_sounder().t_s(), 0.1 + 0.2 * static_cast<double>(k), 1e-9);
    EXPECT_EQ(echo.log->poses[k].position_m().z(), 5.0);
  }
  ASSERT_EQ(hook.frames.size(), 3u);
  EXPECT_EQ(hook.frames[2].sensor, "echo");
  EXPECT_EQ(hook.frames[2].sequence, 2u);
  EXPECT_EQ(echo.tracks.Finish(0).frames, 3u);
}

TEST(RenderedSensorTracksTest, AStuckSensorRepeatsItsLastGoodFrameRestamped) {
  FlatSeabedService service;
  EchoTrack echo;
  const Pacer pacer(v1::Pacing{});
  uint64_t sequence = 0;
  RunSummary run;
  echo.tracks.RequestDue(0.0, 1.0, At(5.0), service.scene_id, false, &sequence,
                         service.stream.get());
  echo.tracks.Collect(service.stream.get(), pacer, /*wait=*/true, &run);
  echo.tracks.SetFault(0, v1::SENSOR_FAULT_STUCK);
  // 10 m deep now: a rendered frame would read 20 m, the stuck one still reads 25 m.
  echo.tracks.RequestDue(0.2, 1.0, At(10.0), service.scene_id, false, &sequence,
                         service.stream.get());
  echo.tracks.Collect(service.stream.get(), pacer, /*wait=*/false, &run);
  echo.tracks.SetFault(0, v1::SENSOR_FAULT_KIND_UNSPECIFIED);
  echo.tracks.RequestDue(0.4, 1.0, At(10.0), service.scene_id, false, &sequence,
                         service.stream.get());
  echo.tracks.Collect(service.stream.get(), pacer, /*wait=*/true, &run);

  ASSERT_EQ(echo.log->frames.size(), 3u);
  const v1::RenderResult& stuck = echo.log->frames[1];
  EXPECT_EQ(stuck.sequence(), 1u);
  EXPECT_EQ(stuck.echo_sounder().t_s(), 0.2);
  EXPECT_EQ(stuck.echo_sounder().range_m(), echo.log->frames[0].echo_sounder().range_m());
  EXPECT_EQ(echo.log->poses[1].position_m().z(), 10.0);  // logged where it was asked from
  EXPECT_NEAR(echo.log->frames[2].echo_sounder().range_m(), 20.0, 0.05);
  EXPECT_EQ(run.frames_ok, 3u);
  EXPECT_EQ(echo.tracks.frames_faulted(), 0u);
}

TEST(RenderedSensorTracksTest, DropoutsAndServerLossFailFramesOnPurposeAtTheirTimes) {
  FlatSeabedService service;
  EchoTrack echo;
  const Pacer pacer(v1::Pacing{});
  uint64_t sequence = 0;
  RunSummary run;
  echo.tracks.SetFault(0, v1::SENSOR_FAULT_DROPOUT);
  echo.tracks.RequestDue(0.0, 1.0, At(5.0), service.scene_id, false, &sequence,
                         service.stream.get());
  echo.tracks.SetFault(0, v1::SENSOR_FAULT_KIND_UNSPECIFIED);
  echo.tracks.RequestDue(0.2, 1.0, At(5.0), service.scene_id, /*server_down=*/true,
                         &sequence, service.stream.get());
  // A stuck sensor without a good frame yet renders as usual.
  echo.tracks.SetFault(0, v1::SENSOR_FAULT_STUCK);
  echo.tracks.RequestDue(0.4, 1.0, At(5.0), service.scene_id, false, &sequence,
                         service.stream.get());
  echo.tracks.Collect(service.stream.get(), pacer, /*wait=*/true, &run);

  ASSERT_EQ(echo.log->frames.size(), 3u);
  EXPECT_EQ(echo.log->frames[0].status_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(echo.log->frames[0].echo_sounder().t_s(), 0.0);
  EXPECT_EQ(echo.log->frames[1].status_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(echo.log->frames[1].echo_sounder().t_s(), 0.2);  // stamped for its log row
  EXPECT_EQ(echo.log->frames[2].status_code(), 0);
  EXPECT_EQ(echo.tracks.frames_faulted(), 2u);
  EXPECT_EQ(run.frames_failed, 2u);
  EXPECT_EQ(run.frames_ok, 1u);
  EXPECT_EQ(run.first_error, "echo: sensor dropout (scheduled fault); frame not rendered");
}

}  // namespace
}  // namespace bathyray
