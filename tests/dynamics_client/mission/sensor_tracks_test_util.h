// Shared by the sensor track tests: the embedded render service with the flat 30 m
// seabed loaded, and a control hook that records what it is told.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/mission/scene_file.h"
#include "dynamics_client/transport/frame_stream.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

// The embedded service with terrains/flat_30m.asc loaded, and a frame stream on it.
struct FlatSeabedService {
  FlatSeabedService() : connection(RenderConnection::Open("")) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    v1::LoadSceneRequest request;
    *request.mutable_scene() =
        LoadSceneFile(std::string(BATHYRAY_SOURCE_DIR) + "/terrains/flat_30m.asc");
    v1::SceneInfo info;
    const grpc::Status status = connection->stub().LoadScene(&context, request, &info);
    EXPECT_TRUE(status.ok()) << status.error_message();
    scene_id = info.scene_id();
    stream = std::make_unique<FrameStream>(*connection, FrameStreamOptions{});
  }
  std::unique_ptr<RenderConnection> connection;
  std::string scene_id;
  std::unique_ptr<FrameStream> stream;
};

class RecordingControlHook final : public ControlHook {
 public:
  struct Frame {
    std::string sensor;
    double t_s;
    uint64_t sequence;
    int status_code;
  };
  void Start(const ControlVehicleInfo& started) override { info = started; }
  void OnReading(const std::string& sensor, std::string_view /*csv_header*/,
                 std::span<const double> row, bool /*valid*/) override {
    readings.push_back(sensor);
    reading_times_s.push_back(row.empty() ? -1.0 : row[0]);
  }
  void OnFrame(const std::string& sensor, double t_s, uint64_t sequence, bool /*late*/,
               const v1::RenderResult& result) override {
    frames.push_back({sensor, t_s, sequence, result.status_code()});
  }
  void BeforeCommands(double /*t_s*/, uint64_t /*step*/) override {}
  void ApplyCommands(double /*t_s*/, double /*dt_s*/, const VehicleState& /*state*/,
                     ActuatorCommands* /*commands*/) override {}
  void Finish(double /*t_s*/) override {}

  ControlVehicleInfo info;
  std::vector<std::string> readings;
  std::vector<double> reading_times_s;
  std::vector<Frame> frames;
};

}  // namespace bathyray
