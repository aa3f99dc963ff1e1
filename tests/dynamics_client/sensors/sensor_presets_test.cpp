#include "dynamics_client/sensors/sensor_presets.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "dynamics_client/mission/scene_file.h"
#include "dynamics_client/sensors/internal/internal_sensor.h"
#include "dynamics_client/sensors/sensor_requests.h"
#include "dynamics_client/transport/frame_stream.h"
#include "dynamics_client/transport/render_connection.h"
#include "proto/message_file.h"
#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

const std::string kSource = BATHYRAY_SOURCE_DIR;

TEST(SensorPresetsTest, TheCatalogueHasAtLeastTwelveInstrumentsOfEveryKind) {
  const std::vector<PresetSummary> presets = ListPresets();
  ASSERT_GE(presets.size(), 12u);
  std::set<std::string> kinds;
  for (const PresetSummary& p : presets) {
    kinds.insert(p.kind);
    EXPECT_FALSE(p.source.empty()) << p.name << " names no data sheet (# source:)";
    if (p.kind != "dvl" && p.kind != "echo_sounder") {
      EXPECT_GT(p.frequency_hz, 0.0) << p.name;
      EXPECT_GT(p.max_range_m, 0.0) << p.name;
    }
  }
  for (const char* kind : {"side_scan", "multibeam", "fls", "msis", "profiler", "echo_sounder", "dvl"}) {
    EXPECT_TRUE(kinds.count(kind)) << "no " << kind << " preset";
  }
}

// Every number of a preset carries a comment (the data sheet's, or the default used).
TEST(SensorPresetsTest, EveryValueLineOfEveryPresetIsCommented) {
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/presets")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string text = ReadFileBytes(entry.path().string());
    size_t at = 0;
    int line_no = 0;
    while (at < text.size()) {
      size_t end = text.find('\n', at);
      if (end == std::string::npos) end = text.size();
      const std::string line = text.substr(at, end - at);
      ++line_no;
      at = end + 1;
      const size_t colon = line.find(':');
      const bool has_number = line.find_first_of("0123456789", colon == std::string::npos ? 0 : colon) != std::string::npos;
      if (line.empty() || line[0] == '#' || colon == std::string::npos || !has_number ||
          line.rfind("name:", 0) == 0) {
        continue;
      }
      // A continuation of a commented mapping (a mount's position/orientation, the port
      // transducer repeated for starboard) is covered by the comment on its key.
      if (line.find("position_m") != std::string::npos || line.find("orientation") != std::string::npos ||
          line.find("position_body_m") != std::string::npos || line.find("depression_angle_rad: ") != std::string::npos ||
          line.find("sector_width_rad: 3.14") != std::string::npos || line.find("quantisation_max_db") != std::string::npos) {
        continue;
      }
      EXPECT_NE(line.find('#'), std::string::npos) << entry.path().filename() << ":" << line_no << ": " << line;
    }
  }
}

TEST(SensorPresetsTest, ExplicitFieldsAreMergedOverThePreset) {
  v1::SensorConfig config;
  config.set_name("front");
  config.set_preset("oculus_m750d");
  config.mutable_fls()->set_max_range_m(40.0);
  config.mutable_fls()->mutable_signal()->mutable_water()->add_sound_speed_profile()->set_depth_m(0.0);
  const v1::SensorConfig merged = ApplyPreset(config);
  EXPECT_EQ(merged.name(), "front");
  EXPECT_EQ(merged.preset(), "oculus_m750d");
  EXPECT_EQ(merged.rate_hz(), 20.0);                // the preset's, none given
  EXPECT_EQ(merged.fls().beam_count(), 512u);       // the preset's
  EXPECT_EQ(merged.fls().max_range_m(), 40.0);      // the config's
  EXPECT_EQ(merged.fls().signal().frequency_hz(), 750e3);
  EXPECT_EQ(merged.fls().signal().water().sound_speed_profile_size(), 1);
  // No spec at all: the preset's whole.
  v1::SensorConfig bare;
  bare.set_name("scan");
  bare.set_preset("ping360");
  bare.set_rate_hz(10.0);
  const v1::SensorConfig whole = ApplyPreset(bare);
  ASSERT_TRUE(whole.has_msis());
  EXPECT_EQ(whole.rate_hz(), 10.0);
  EXPECT_EQ(whole.msis().max_range_m(), 50.0);
}

TEST(SensorPresetsTest, AKindOtherThanThePresetsOrAnUnknownPresetIsRefused) {
  v1::SensorConfig config;
  config.set_name("s");
  config.set_preset("ping360");
  config.mutable_multibeam()->set_beam_count(8);
  EXPECT_THROW(ApplyPreset(config), std::invalid_argument);
  config.clear_multibeam();
  config.set_preset("no_such_instrument");
  try {
    ApplyPreset(config);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_instrument"), std::string::npos) << e.what();
  }
  config.set_preset("../presets/ping360");
  EXPECT_THROW(ApplyPreset(config), std::invalid_argument);
}

TEST(SensorPresetsTest, BathyrayPresetsDirComesFirst) {
  const std::string dir = ::testing::TempDir() + "/presets_env";
  std::filesystem::create_directories(dir);
  ::setenv("BATHYRAY_PRESETS_DIR", dir.c_str(), 1);
  EXPECT_EQ(FindPresetDir(), dir);
  EXPECT_TRUE(ListPresets().empty());
  ::unsetenv("BATHYRAY_PRESETS_DIR");
  EXPECT_NE(FindPresetDir(), dir);
}

// Each preset looks where its kind looks from the mount: DVL instrument axis (S +z),
// echo-sounder and multibeam boresight (S +x) down body +z; FLS boresight ahead; an
// MSIS head turning about body z.
TEST(SensorPresetsTest, MountsLookWhereTheirKindLooks) {
  for (const PresetSummary& p : ListPresets()) {
    const v1::SensorConfig preset = LoadPreset(p.name);
    const auto* field = v1::SensorConfig::GetDescriptor()->FindFieldByNumber(preset.spec_case());
    const auto& spec = preset.GetReflection()->GetMessage(preset, field);
    const auto* mount_field = spec.GetDescriptor()->FindFieldByName("mount_body");
    if (mount_field == nullptr) continue;  // side-scan: transducers abeam by definition
    const Eigen::Matrix3d R_BS =
        ToEigen(static_cast<const v1::Pose&>(spec.GetReflection()->GetMessage(spec, mount_field))).linear();
    if (p.kind == "dvl") {
      EXPECT_GT((R_BS * Eigen::Vector3d::UnitZ()).z(), 0.99) << p.name;
    } else if (p.kind == "echo_sounder" || p.kind == "multibeam") {
      EXPECT_GT((R_BS * Eigen::Vector3d::UnitX()).z(), 0.99) << p.name;
    } else if (p.kind == "fls") {
      EXPECT_GT((R_BS * Eigen::Vector3d::UnitX()).x(), 0.9) << p.name;
    } else if (p.kind == "msis") {
      EXPECT_GT((R_BS * Eigen::Vector3d::UnitZ()).z(), 0.99) << p.name;
    }
  }
}

// Every preset renders on a flat scene through the embedded service without error
// (so inside the service's request limits); the internal ones make their sensor.
TEST(SensorPresetsTest, EveryPresetRendersOnAFlatSceneInsideTheLimits) {
  auto connection = RenderConnection::Open("");
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::LoadSceneRequest load;
  *load.mutable_scene() = LoadSceneFile(kSource + "/terrains/flat_30m.asc");
  v1::SceneInfo info;
  ASSERT_TRUE(connection->stub().LoadScene(&context, load, &info).ok());
  FrameStream stream(*connection, FrameStreamOptions{});
  uint64_t sequence = 0;
  std::vector<std::string> names;
  for (const PresetSummary& p : ListPresets()) {
    const v1::SensorConfig preset = LoadPreset(p.name);
    if (IsInternalSensor(preset)) {
      EXPECT_NO_THROW((void)MakeInternalSensor(preset, 1)) << p.name;
      continue;
    }
    v1::FrameContext frame;
    frame.set_scene_id(info.scene_id());
    *frame.mutable_vehicle_pose_ned() = MakePoseProto({100.0, 100.0, 20.0}, RollPitchYaw{});
    frame.set_seed(3);
    v1::RenderRequest request;
    request.set_sequence(sequence++);
    FillSensorRequest(preset, frame, &request, 5);
    ASSERT_NE(request.sensor_case(), v1::RenderRequest::SENSOR_NOT_SET) << p.name;
    stream.Send(std::move(request));
    names.push_back(p.name);
  }
  for (uint64_t i = 0; i < sequence; ++i) {
    v1::RenderResult result;
    stream.Take(i, &result, nullptr);
    EXPECT_EQ(result.status_code(), 0) << names[i] << ": " << result.status_message();
  }
  EXPECT_GE(sequence, 10u);
}

}  // namespace
}  // namespace bathyray
