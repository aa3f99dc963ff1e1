#include "dynamics_client/sensors/internal/internal_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics_client/sensors/internal/reading_csv.h"
#include "proto/message_file.h"
#include "tests/dynamics_client/sensors/internal/test_motion.h"

namespace bathyray {
namespace {

using testing_internal::kDeg;
using testing_internal::MotionAt;

// One config of every internal kind, as a vehicle file would give them (JSON mapping).
constexpr const char* kConfigs[] = {
    R"({"name": "imu", "rate_hz": 100, "imu": {"accelerometer": {"white_noise_stddev": 0.01},
        "gyroscope": {"bias": 0.001, "dropout_probability": 0.1}}})",
    R"({"name": "incl", "rate_hz": 10, "inclinometer": {"error": {"resolution": 0.001}}})",
    R"({"name": "compass", "rate_hz": 10, "compass": {"error": {"white_noise_stddev": 0.01}}})",
    R"({"name": "ahrs", "rate_hz": 50, "ahrs": {"roll_pitch": {"white_noise_stddev": 0.001},
        "yaw": {"white_noise_stddev": 0.02}}})",
    R"({"name": "depth", "rate_hz": 10, "pressure_depth": {"error": {"white_noise_stddev": 0.02,
        "stuck_at": {"start_s": 0.5}}}})",
    R"({"name": "pressure", "rate_hz": 10, "pressure_depth": {"output": "PRESSURE_PA"}})",
    R"({"name": "log", "rate_hz": 5, "velocimeter": {"error": {"min_value": -0.5,
        "max_value": 3, "out_of_range": "OUT_OF_RANGE_INVALID"}}})",
    R"({"name": "dvl", "rate_hz": 5, "dvl": {"beam_angle_rad": 0.5235987755982988,
        "max_altitude_m": 80, "min_altitude_m": 0.5, "beam_half_angle_rad": 0.03,
        "water_track": true, "beam_velocity": {"white_noise_stddev": 0.003}}})",
    R"({"name": "gps", "rate_hz": 1, "gps": {"max_fix_depth_m": 0.3,
        "error": {"white_noise_stddev": 2.5}}})",
    R"({"name": "bump", "rate_hz": 10, "contact": {"hull_radius_m": 0.35,
        "ray_half_angle_rad": 0.02}})",
};

v1::SensorConfig Parse(const std::string& json) {
  v1::SensorConfig config;
  ParseMessageText(json, "test", &config);
  return config;
}

size_t Columns(std::string_view header) {
  return static_cast<size_t>(std::count(header.begin(), header.end(), ',')) + 1;
}

// Runs a sensor through a short dive past a flat seabed at z = 30 m; returns the CSV.
std::string Fly(InternalSensor& sensor, const std::string& path, int samples) {
  CsvWriter csv(path, sensor.CsvHeader());
  std::vector<Ray_W> rays;
  std::vector<std::optional<double>> ranges;
  for (int i = 0; i < samples; ++i) {
    TrueMotion motion = MotionAt(0.1 * i, {0.2 * i, 0, 0.05 * i}, 2 * kDeg, 3 * kDeg, 0.01 * i);
    motion.nu_B << 1.0, 0.0, 0.05, 0.0, 0.0, 0.01;
    sensor.Rays(motion, &rays);
    ranges.assign(rays.size(), std::nullopt);
    for (size_t k = 0; k < rays.size(); ++k) {
      const double dz = rays[k].direction_W.z();
      if (dz > 0.0) {
        const double r = (30.0 - rays[k].origin_W_m.z()) / dz;
        if (r <= rays[k].max_range_m) ranges[k] = r;
      }
    }
    sensor.Sample(motion, ranges, &csv);
    if (sensor.LastRow().size() != Columns(sensor.CsvHeader())) {
      ADD_FAILURE() << "row size " << sensor.LastRow().size() << " for " << sensor.CsvHeader();
    }
  }
  csv.Close();
  return ReadFileBytes(path);
}

TEST(InternalSensorTest, EveryKindParsesBuildsAndLogsOneRowPerSample) {
  int index = 0;
  for (const char* json : kConfigs) {
    const v1::SensorConfig config = Parse(json);
    ASSERT_TRUE(IsInternalSensor(config)) << json;
    auto sensor = MakeInternalSensor(config, 1234);
    EXPECT_EQ(sensor->NeedsRays(), config.has_dvl() || config.has_contact()) << json;
    const std::string path = ::testing::TempDir() + "internal_" + std::to_string(index++) + ".csv";
    const std::string text = Fly(*sensor, path, 50);
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, sensor->CsvHeader());
    int rows = 0;
    while (std::getline(lines, line)) {
      ++rows;
      EXPECT_EQ(Columns(line), Columns(sensor->CsvHeader())) << line;
    }
    EXPECT_EQ(rows, 50) << json;
    EXPECT_EQ(sensor->ColumnIndex("t_s"), 0);
    EXPECT_EQ(sensor->ColumnIndex("valid"), 1);
  }
}

TEST(InternalSensorTest, SameSeedSameFileDifferentSeedDifferentFile) {
  const v1::SensorConfig config = Parse(kConfigs[0]);
  auto a = MakeInternalSensor(config, 5);
  auto b = MakeInternalSensor(config, 5);
  auto c = MakeInternalSensor(config, 6);
  const std::string dir = ::testing::TempDir();
  const std::string fa = Fly(*a, dir + "seed_a.csv", 200);
  EXPECT_EQ(fa, Fly(*b, dir + "seed_b.csv", 200));
  EXPECT_NE(fa, Fly(*c, dir + "seed_c.csv", 200));
}

TEST(InternalSensorTest, DroppedSamplesAreRowsWithValidZeroAndNan) {
  auto imu = MakeInternalSensor(Parse(kConfigs[0]), 8);
  const std::string text = Fly(*imu, ::testing::TempDir() + "drops.csv", 2000);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  int dropped = 0;
  while (std::getline(lines, line)) {
    const size_t second = line.find(',') + 1;
    if (line.compare(second, 2, "0,") == 0) {
      ++dropped;
      EXPECT_NE(line.find(",nan,nan,nan"), std::string::npos) << line;  // the gyro part
    }
  }
  // Gyro dropout 0.1 over 2000 samples: binomial, 5 standard deviations.
  EXPECT_NEAR(dropped, 200, 5.0 * std::sqrt(2000 * 0.1 * 0.9));
}

TEST(InternalSensorTest, LastRowAndColumnIndexGiveGenericAccess) {
  auto dvl = MakeInternalSensor(Parse(kConfigs[7]), 2);
  const TrueMotion motion = MotionAt(0.0, {0, 0, 18.0});
  std::vector<Ray_W> rays;
  dvl->Rays(motion, &rays);
  ASSERT_EQ(rays.size(), 4u);
  std::vector<std::optional<double>> ranges;
  for (const Ray_W& ray : rays) ranges.push_back((30.0 - 18.0) / ray.direction_W.z());
  ASSERT_TRUE(dvl->Sample(motion, ranges, nullptr));
  const int altitude = dvl->ColumnIndex("altitude_m");
  ASSERT_EQ(altitude, 6);
  EXPECT_NEAR(dvl->LastRow()[static_cast<size_t>(altitude)], 12.0, 1e-9);
  EXPECT_EQ(dvl->ColumnIndex("no_such_column"), -1);
  EXPECT_THROW(dvl->Sample(motion, std::span<const std::optional<double>>(), nullptr),
               std::invalid_argument);
  auto compass = MakeInternalSensor(Parse(kConfigs[2]), 2);
  EXPECT_THROW(compass->Sample(motion, ranges, nullptr), std::invalid_argument);
}

TEST(InternalSensorTest, ForcedFaultsThroughTheInterface) {
  auto depth = MakeInternalSensor(Parse(kConfigs[5]), 3);
  depth->ForceDropout(true);
  EXPECT_FALSE(depth->Sample(MotionAt(0.0, {0, 0, 10}), {}, nullptr));
  EXPECT_EQ(depth->LastRow()[1], 0.0);
  EXPECT_TRUE(std::isnan(depth->LastRow()[2]));
  depth->ForceDropout(false);
  ASSERT_TRUE(depth->Sample(MotionAt(1.0, {0, 0, 10}), {}, nullptr));
  const double held = depth->LastRow()[2];
  depth->ForceStuck(true);
  ASSERT_TRUE(depth->Sample(MotionAt(2.0, {0, 0, 50}), {}, nullptr));
  EXPECT_EQ(depth->LastRow()[2], held);
}

TEST(InternalSensorTest, BadConfigsNameTheSensorFieldAndValue) {
  auto message = [](const std::string& json) -> std::string {
    try {
      MakeInternalSensor(Parse(json), 1);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(R"({"name": "d", "rate_hz": 0, "compass": {}})"),
            "sensor 'd': rate_hz = 0: must be finite and > 0");
  EXPECT_EQ(message(R"({"name": "dvl0", "rate_hz": 5, "dvl": {"beam_angle_rad": 2,
                "max_altitude_m": 50, "beam_half_angle_rad": 0.03}})"),
            "sensor 'dvl0': dvl.beam_angle_rad = 2: must be in (0, pi/2)");
  EXPECT_EQ(message(R"({"name": "i", "rate_hz": 5, "imu": {"gyroscope": {"dropout_probability": 2}}})"),
            "sensor 'i': imu.gyroscope.dropout_probability = 2: must be in [0, 1]");
  EXPECT_NE(message(R"({"name": "i", "rate_hz": 5, "imu": {"mount_body": {"orientation": {}}}})")
                .find("sensor 'i': imu.mount_body.orientation"),
            std::string::npos);
  EXPECT_EQ(message(R"({"name": "e", "rate_hz": 5, "echo_sounder": {}})"),
            "sensor 'e': is not an internal sensor kind");
  EXPECT_FALSE(IsInternalSensor(Parse(R"({"name": "e", "rate_hz": 5, "echo_sounder": {}})")));
}

}  // namespace
}  // namespace bathyray
