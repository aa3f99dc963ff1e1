// The browser console's model (dynamics_client/ui/console_model.h), driven through its
// ControlHook calls without a run: interfaces appear from the vehicle and the sensors'
// first readings; operator commands take and release control, set actuators by name,
// abort to the failsafe; bad commands get an error naming the field; a browser that
// connects late gets history + later updates == what an early browser saw; a pause
// blocks the run's thread until resume (or stop); side-scan coverage on a flat seabed
// is the analytic swath.
#include "dynamics_client/ui/console_model.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <optional>
#include <thread>

#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

#include "bathyray/v1/console.pb.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/output/image_codec.h"
#include "proto/frames.h"

namespace bathyray {
namespace {

using nlohmann::json;

constexpr double kSeabedM = 20.0;

BathymetryMap FlatMap() {
  BathymetryMap map;
  map.rows = map.cols = 20;
  map.cell_m = 10.0;
  map.north_min_m = map.east_min_m = -50.0;
  map.north_max_m = map.east_max_m = 150.0;
  map.depth_min_m = map.depth_max_m = kSeabedM;
  map.depth_m.assign(400, static_cast<float>(kSeabedM));
  return map;
}

class ConsoleModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setup_ = LoadScenarioRun(std::string(BATHYRAY_SOURCE_DIR) + "/tests/e2e/ui_console.yaml");
    model_ = MakeVehicleModel(setup_.vehicles.front().vehicle);
    console_ = std::make_unique<ConsoleModel>(setup_, FlatMap(), ConsoleModelOptions{});
    ControlVehicleInfo info;
    info.scenario = "test";
    info.vehicle = model_.name;
    info.model = &model_;
    info.step_s = 0.01;
    info.duration_s = 240.0;
    info.sensors = {"dvl", "imu", "ahrs", "depth", "sidescan", "camera"};
    info.stop = &stop_;
    console_->Start(info);
    state_.p_WB_W_m = Eigen::Vector3d(10.0, 20.0, 10.0);  // 10 m above the 20 m seabed
    state_.q_WB = Eigen::Quaterniond::Identity();           // heading north
    state_.nu_B.setZero();
  }

  // One plant step's hook calls; returns the commands after the console.
  ActuatorCommands Step(double t_s, double rpm = 1000.0, double rudder_rad = 0.1) {
    console_->BeforeCommands(t_s, static_cast<uint64_t>(std::lround(t_s / 0.01)));
    ActuatorCommands commands;
    commands.thruster = {rpm};
    commands.fin_angle_rad = {rudder_rad, 0.0};
    console_->ApplyCommands(t_s, 0.01, state_, &commands);
    return commands;
  }

  std::vector<json> Take() {
    std::vector<std::string> texts;
    console_->TakeUpdates(&texts);
    std::vector<json> updates;
    for (const std::string& text : texts) updates.push_back(json::parse(text));
    return updates;
  }

  json Error(const std::string& command) {
    const std::string reply = console_->HandleCommand(command, "test");
    return reply.empty() ? json() : json::parse(reply);
  }

  RunSetup setup_;
  VehicleModel model_;
  std::unique_ptr<ConsoleModel> console_;
  VehicleState state_;
  std::atomic<bool> stop_{false};
};

TEST_F(ConsoleModelTest, InterfacesComeFromTheVehicleAndFirstReadings) {
  json description = json::parse(console_->DescriptionJson())["description"];
  std::vector<std::string> names;
  for (const json& i : description["interfaces"]) names.push_back(i["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"navigation", "dvl", "imu", "ahrs", "depth", "sidescan",
                                             "camera", "thrusters", "fins", "mission", "faults"}));
  EXPECT_EQ(description["interfaces"][1]["sensor_type"], "dvl");
  EXPECT_EQ(description["interfaces"][5]["kind"], "rendered_sensor");
  EXPECT_FALSE(description["interfaces"][4].contains("fields"));  // depth: no reading yet
  EXPECT_EQ(description["interfaces"][7]["fields"][0]["name"], "propeller");
  EXPECT_EQ(description["interfaces"][8]["fields"][1]["unit"], "rad");
  EXPECT_EQ(description["map"]["areas"].size(), 2u);
  EXPECT_GE(description["map"]["planned_path"].size(), 4u);  // start + survey waypoints
  const int version = description["version"];

  const double row[] = {0.1, 1.0, 9.87};
  console_->OnReading("depth", "t_s,valid,depth_m", row, true);
  description = json::parse(console_->DescriptionJson())["description"];
  EXPECT_EQ(description["version"], version + 1);
  EXPECT_EQ(description["interfaces"][4]["fields"][0]["name"], "depth_m");
  EXPECT_EQ(description["interfaces"][4]["fields"][0]["unit"], "m");
  Step(0.1);
  bool seen = false;
  for (const json& update : Take()) {
    if (!update.contains("state")) continue;
    for (const json& values : update["state"]["values"]) {
      if (values["interface"] == "depth") {
        EXPECT_DOUBLE_EQ(values["values"][0].get<double>(), 9.87);
        seen = true;
      }
    }
  }
  EXPECT_TRUE(seen);
}

TEST_F(ConsoleModelTest, OperatorTakesControlSetsActuatorsAbortsAndReleases) {
  ActuatorCommands c = Step(0.0, 1000.0, 0.1);
  EXPECT_EQ(c.thruster[0], 1000.0);  // the mission drives
  EXPECT_EQ(Error(R"({"command_id": 1, "take_control": true})"), json());
  c = Step(0.01, 1200.0, 0.2);
  EXPECT_EQ(c.thruster[0], 1200.0);  // holds the commands of the step it took over
  EXPECT_EQ(c.fin_angle_rad[0], 0.2);
  c = Step(0.02, 1500.0, 0.3);
  EXPECT_EQ(c.thruster[0], 1200.0);
  EXPECT_EQ(c.fin_angle_rad[0], 0.2);
  EXPECT_EQ(Error(R"({"command_id": 2, "actuators": {"thruster_command": {"propeller": 300}}})"), json());
  c = Step(0.03);
  EXPECT_EQ(c.thruster[0], 300.0);
  EXPECT_EQ(c.fin_angle_rad[0], 0.2);  // not named: kept
  EXPECT_EQ(json::parse(console_->StateJson()).value("last_command_id", 0), 0);  // no state built yet
  std::vector<json> updates = Take();
  json last_state;
  for (const json& u : updates) {
    if (u.contains("state")) last_state = u["state"];
  }
  EXPECT_EQ(last_state["last_command_id"], 2);
  EXPECT_EQ(last_state["driver"], "console");
  EXPECT_EQ(Error(R"({"command_id": 3, "abort": true})"), json());
  c = Step(0.04);
  EXPECT_EQ(c.thruster[0], 0.0);
  EXPECT_EQ(c.fin_angle_rad[0], 0.0);
  EXPECT_EQ(Error(R"({"command_id": 4, "release_control": true})"), json());
  c = Step(0.05, 1000.0, 0.1);
  EXPECT_EQ(c.thruster[0], 0.0);  // an abort lasts until the end
}

TEST_F(ConsoleModelTest, AutopilotFliesTheSetpointAndReleaseGivesBackTheMission) {
  EXPECT_EQ(Error(R"({"command_id": 5, "autopilot": {"depth_m": 5, "heading_rad": 1.0, "speed_mps": 1.5}})"),
            json());
  const ActuatorCommands c = Step(0.0, 77.0, 0.0);
  EXPECT_NE(c.thruster[0], 77.0);  // the set-point pilot's command, not the mission's
  EXPECT_GT(c.fin_angle_rad[0], 0.0);  // heading 1 rad from north: turn to starboard
  EXPECT_EQ(Error(R"({"command_id": 6, "release_control": true})"), json());
  EXPECT_EQ(Step(0.01, 77.0, 0.0).thruster[0], 77.0);
}

TEST_F(ConsoleModelTest, BadCommandsGetErrorsNamingTheField) {
  const auto message = [&](const std::string& command) {
    return Error(command)["error"]["message"].get<std::string>();
  };
  EXPECT_NE(message("{not json").find("ConsoleCommand"), std::string::npos);
  EXPECT_NE(message(R"({"steer": 1})").find("steer"), std::string::npos);
  EXPECT_EQ(message(R"({"command_id": 9, "actuators": {"thruster_command": {"prop": 1}}})"),
            "actuators.thruster_command: no thruster 'prop'");
  EXPECT_EQ(Error(R"({"command_id": 9, "actuators": {"fin_angle_rad": {"rudder": "x"}}})")["error"]
                .value("command_id", 0),
            0);  // unparsable: no id read
  EXPECT_EQ(message(R"({"autopilot": {"depth_m": 5, "heading_rad": 0, "speed_mps": -1}})"),
            "autopilot.speed_mps must be > 0, got -1.000000");
  EXPECT_EQ(message(R"({"comment": {"entry_id": 99, "text": "x"}})"),
            "comment.entry_id 99: no such log entry");
  EXPECT_EQ(message(R"({"comment": {"text": ""}})"), "comment.text is empty");
  EXPECT_NE(message(R"({"command_id": 3})").find("no command set"), std::string::npos);
  // A rejected command changes nothing.
  EXPECT_EQ(Step(0.0, 1000.0).thruster[0], 1000.0);
}

TEST_F(ConsoleModelTest, LateBrowserSeesHistoryPlusUpdatesEqualToAnEarlyOne) {
  std::vector<json> early;
  const auto take_into = [&](std::vector<json>* sink) {
    for (json& u : Take()) sink->push_back(std::move(u));
  };
  for (int k = 0; k < 200; ++k) {
    state_.p_WB_W_m.x() += 0.015;
    Step(k * 0.01);
    if (k == 50) {
      EXPECT_EQ(Error(R"({"comment": {"text": "first"}})"), json());
    }
    if (k % 20 == 0) take_into(&early);
  }
  // The late browser connects now.
  const json history = json::parse(console_->HistoryJson())["history"];
  std::vector<json> late;
  for (int k = 200; k < 300; ++k) {
    state_.p_WB_W_m.x() += 0.015;
    Step(k * 0.01);
    if (k == 250) {
      EXPECT_EQ(Error(R"({"comment": {"entry_id": 2, "text": "second"}})"), json());
    }
    if (k % 20 == 0) take_into(&late);
  }
  take_into(&late);
  std::vector<json> all = early;
  all.insert(all.end(), late.begin(), late.end());
  // Track and log: history + late == everything, in order, no repeats.
  std::vector<double> track_all, track_late;
  std::vector<int> log_all, log_late;
  for (const json& u : all) {
    if (u.contains("track")) track_all.push_back(u["track"].value("t_s", 0.0));
    if (u.contains("log")) log_all.push_back(u["log"].value("id", 0));
  }
  for (const json& p : history["track"]) track_late.push_back(p.value("t_s", 0.0));
  for (const json& e : history["log"]) log_late.push_back(e.value("id", 0));
  for (const json& u : late) {
    if (u.contains("track")) track_late.push_back(u["track"].value("t_s", 0.0));
    if (u.contains("log")) log_late.push_back(u["log"].value("id", 0));
  }
  EXPECT_EQ(track_late, track_all);
  EXPECT_EQ(log_late, log_all);
  EXPECT_EQ(track_all.size(), 6u);  // every 0.5 s over 3 s
  ASSERT_GE(log_all.size(), 3u);    // run started, first, second
  const std::string csv = console_->LogCsv();
  EXPECT_NE(csv.find(",comment,2,\"second\""), std::string::npos) << csv;
}

TEST_F(ConsoleModelTest, PauseBlocksTheRunThreadUntilResumeOrStop) {
  EXPECT_EQ(Error(R"({"command_id": 1, "pause": true})"), json());
  std::atomic<bool> returned{false};
  std::thread run([&] {
    console_->BeforeCommands(1.0, 100);
    returned = true;
  });
  // It cannot return before resume: resume only after checking, then it must return.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(returned.load());
  EXPECT_EQ(Error(R"({"command_id": 2, "resume": true})"), json());
  run.join();
  EXPECT_TRUE(returned.load());
  EXPECT_GT(console_->TakePausedWall(), std::chrono::steady_clock::duration::zero());
  EXPECT_EQ(console_->TakePausedWall(), std::chrono::steady_clock::duration::zero());

  EXPECT_EQ(Error(R"({"command_id": 3, "pause": true})"), json());
  std::thread stopped([&] { console_->BeforeCommands(1.01, 101); });
  stop_ = true;
  stopped.join();  // returns because of the stop request (Ctrl-C)
}

TEST_F(ConsoleModelTest, SideScanCoverageIsTheAnalyticSwath) {
  v1::RenderResult result;
  v1::SideScanResult* ping = result.mutable_side_scan();
  ping->set_sample_spacing_m(0.5);
  for (int i = 0; i < 100; ++i) {  // R = 50 m
    ping->add_port(static_cast<float>(100 + i));
    ping->add_starboard(static_cast<float>(200 - i));
  }
  Step(0.0);
  console_->OnFrame("sidescan", 0.0, 1, false, result);
  state_.p_WB_W_m.x() += 2.0;  // 2 m north
  Step(0.25);
  console_->OnFrame("sidescan", 0.25, 2, false, result);
  const double altitude_m = kSeabedM - 10.0;
  const double half_m = std::sqrt(50.0 * 50.0 - altitude_m * altitude_m);
  std::vector<json> segments;
  json waterfall;
  double coverage_m2 = -1.0;
  for (const json& u : Take()) {
    if (u.contains("coverage")) segments.push_back(u["coverage"]);
    if (u.contains("waterfall")) waterfall = u["waterfall"];
    if (u.contains("state")) coverage_m2 = u["state"].value("coverage_m2", 0.0);
  }
  ASSERT_EQ(segments.size(), 2u);
  // Heading north: port is west (east_m smaller).
  EXPECT_NEAR(segments[0]["port"]["east_m"].get<double>(), 20.0 - half_m, 1e-9);
  EXPECT_NEAR(segments[0]["starboard"]["east_m"].get<double>(), 20.0 + half_m, 1e-9);
  EXPECT_NEAR(segments[1]["port"]["north_m"].get<double>(), 12.0, 1e-9);
  EXPECT_NEAR(coverage_m2, 2.0 * 2.0 * half_m, 1e-6);
  // Waterfall: two rows of 2 x 100 bytes; port far -> near, starboard near -> far, so the
  // strongest samples (port far, starboard near) meet... port's strongest is its last
  // sample, drawn first; starboard's strongest is its first, drawn at the centre.
  ASSERT_EQ(waterfall["samples"], 100);
  ASSERT_EQ(waterfall["t_s"].size(), 2u);
  // base64 of 400 bytes
  EXPECT_EQ(waterfall["rows"].get<std::string>().size(), 4 * ((400 + 2) / 3));
}

// Camera frames reach the page as JPEGs at most camera_max_width_px wide, both sides scaled
// by one factor and rounded (1000 x 333 -> 480 x 160), colours kept in RGB order; a frame
// that does not decode sends nothing.
TEST_F(ConsoleModelTest, CameraFramesBecomeSmallJpegs) {
  ConsoleModelOptions options;
  options.camera_period_wall_s = 0.0;
  ConsoleModel console(setup_, FlatMap(), options);
  ControlVehicleInfo info;
  info.vehicle = model_.name;
  info.model = &model_;
  info.step_s = 0.01;
  info.duration_s = 240.0;
  info.sensors = {"camera"};
  console.Start(info);
  const auto take_camera = [&]() {
    std::vector<std::string> texts;
    console.TakeUpdates(&texts);
    std::optional<v1::CameraImage> camera;
    for (const std::string& text : texts) {
      v1::ConsoleUpdate update;
      EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text, &update).ok());
      if (update.has_camera()) camera = update.camera();
    }
    return camera;
  };
  const auto pixel = [](const Rgb8Image& image, uint32_t x, uint32_t y) {
    const uint8_t* p = image.rgb.data() + (static_cast<size_t>(y) * image.width + x) * 3;
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  const auto near = [](std::array<int, 3> got, std::array<int, 3> want) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(got[c] - want[c]) > 6) return false;
    }
    return true;
  };

  v1::RenderResult raw;
  v1::CameraResult* frame = raw.mutable_camera();
  frame->set_encoding(v1::IMAGE_ENCODING_RAW);
  frame->set_width_px(1000);
  frame->set_height_px(333);
  std::string rgb;
  for (int i = 0; i < 1000 * 333; ++i) rgb += {char(200), char(60), char(20)};
  frame->set_image(rgb);
  console.OnFrame("camera", 1.0, 1, false, raw);
  std::optional<v1::CameraImage> sent = take_camera();
  ASSERT_TRUE(sent.has_value());
  EXPECT_EQ(sent->width_px(), 480u);
  EXPECT_EQ(sent->height_px(), 160u);
  const std::span<const uint8_t> jpeg(reinterpret_cast<const uint8_t*>(sent->jpeg().data()),
                                      sent->jpeg().size());
  Rgb8Image image = DecodeToRgb8(jpeg, 480 * 160);
  EXPECT_EQ(image.width, 480u);
  EXPECT_EQ(image.height, 160u);
  EXPECT_TRUE(near(pixel(image, 240, 80), {200, 60, 20}));

  // A PNG frame narrower than the limit keeps its size: left half red, right half blue.
  Rgb8Image halves{320, 240, std::vector<uint8_t>(320 * 240 * 3)};
  for (uint32_t y = 0; y < 240; ++y) {
    for (uint32_t x = 0; x < 320; ++x) {
      uint8_t* p = halves.rgb.data() + (y * 320 + x) * 3;
      p[0] = x < 160 ? 220 : 10;
      p[2] = x < 160 ? 10 : 220;
    }
  }
  const std::vector<uint8_t> png = EncodePng({halves.rgb.data(), 320, 240, PixelFormat::kRgb8});
  frame->set_encoding(v1::IMAGE_ENCODING_PNG);
  frame->set_width_px(320);
  frame->set_height_px(240);
  frame->set_image(std::string(png.begin(), png.end()));
  console.OnFrame("camera", 2.0, 2, false, raw);
  sent = take_camera();
  ASSERT_TRUE(sent.has_value());
  EXPECT_EQ(sent->width_px(), 320u);
  EXPECT_EQ(sent->height_px(), 240u);
  image = DecodeToRgb8({reinterpret_cast<const uint8_t*>(sent->jpeg().data()), sent->jpeg().size()},
                       320 * 240);
  EXPECT_TRUE(near(pixel(image, 40, 120), {220, 0, 10}));
  EXPECT_TRUE(near(pixel(image, 280, 120), {10, 0, 220}));

  frame->set_image("not an image");
  console.OnFrame("camera", 3.0, 3, false, raw);
  EXPECT_FALSE(take_camera().has_value());
}

TEST_F(ConsoleModelTest, FleetVehiclesAreWatchedWithTheirTracks) {
  RunSetup two = setup_;
  two.vehicles.push_back(two.vehicles.front());
  two.vehicles.back().name = "buddy";
  ConsoleModel console(two, FlatMap(), ConsoleModelOptions{});
  ControlVehicleInfo info;
  info.vehicle = model_.name;
  info.model = &model_;
  info.duration_s = 10.0;
  console.Start(info);
  EXPECT_EQ(json::parse(console.DescriptionJson())["description"]["fleet"], json::array({"buddy"}));
  VehicleState buddy = state_;
  for (int k = 0; k < 120; ++k) {
    buddy.p_WB_W_m.y() = 100.0 + 0.01 * k;
    console.OnFleetState("buddy", k * 0.01, buddy);
    console.OnFleetState("nobody", k * 0.01, buddy);  // not in the run: ignored
  }
  std::vector<std::string> texts;
  console.TakeUpdates(&texts);
  std::vector<double> track_east;
  json fleet;
  for (const std::string& text : texts) {
    const json u = json::parse(text);
    if (u.contains("track")) {
      EXPECT_EQ(u["track"]["vehicle"], "buddy");
      track_east.push_back(u["track"]["east_m"].get<double>());
    }
    if (u.contains("state")) fleet = u["state"]["fleet"];
  }
  EXPECT_EQ(track_east, (std::vector<double>{100.0, 100.5, 101.0}));  // every 0.5 s
  ASSERT_EQ(fleet.size(), 1u);
  EXPECT_EQ(fleet[0]["name"], "buddy");
  EXPECT_DOUBLE_EQ(fleet[0]["state"]["y_m"].get<double>(), 101.19);
}

}  // namespace
}  // namespace bathyray
