// Cost of the internal sensors per sample, through the runner's generic interface
// (InternalSensor::Sample): a four-sensor set (IMU, compass, pressure depth, DVL with
// given flat-seabed ranges), all with noise, bias random walk and dropouts, with and
// without writing the CSV rows (to /dev/null), and each sensor alone. The baseline in
// the same run is the noise-free truth of the same four readings (mount kinematics,
// specific force, attitude, depth, beam projection and least squares with no error
// model), so the ratio is what the error models and the interface cost.
// Report: items = sensor samples; sets_per_s = four-sensor sets per second.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dynamics_client/sensors/internal/dvl.h"
#include "dynamics_client/sensors/internal/imu.h"
#include "dynamics_client/sensors/internal/internal_sensor.h"
#include "dynamics_client/sensors/internal/mount_kinematics.h"
#include "proto/frames.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

constexpr const char* kSet[] = {
    R"({"name": "imu", "rate_hz": 100, "imu": {
        "accelerometer": {"white_noise_stddev": 0.02, "bias_random_walk_stddev_per_sqrt_s": 0.001,
                          "dropout_probability": 0.001, "resolution": 0.0001},
        "gyroscope": {"white_noise_stddev": 0.001, "bias": 0.0005,
                      "bias_random_walk_stddev_per_sqrt_s": 0.0001}}})",
    R"({"name": "compass", "rate_hz": 10, "compass": {"error": {"white_noise_stddev": 0.01,
        "bias": 0.02, "dropout_probability": 0.01}}})",
    R"({"name": "depth", "rate_hz": 10, "pressure_depth": {"error": {"white_noise_stddev": 0.02,
        "resolution": 0.01, "min_value": 0, "max_value": 300}}})",
    R"({"name": "dvl", "rate_hz": 5, "dvl": {"beam_angle_rad": 0.5235987755982988,
        "min_altitude_m": 0.5, "max_altitude_m": 80, "beam_half_angle_rad": 0.03,
        "water_track": true, "beam_velocity": {"white_noise_stddev": 0.003,
        "dropout_probability": 0.01}, "beam_range": {"white_noise_stddev": 0.05}}})",
};

v1::SensorConfig Config(int index) {
  v1::SensorConfig config;
  ParseMessageText(kSet[index], "bench", &config);
  return config;
}

TrueMotion Motion(int64_t i) {
  TrueMotion motion;
  motion.t_s = 0.01 * static_cast<double>(i);
  motion.p_WB_W_m = {0.015 * static_cast<double>(i), 0.0, 18.0};
  motion.q_WB = QuaternionFromRollPitchYaw({0.02, -0.03, 0.4});
  motion.nu_B << 1.5, 0.05, 0.01, 0.001, -0.002, 0.01;
  motion.nu_dot_B << 0.01, 0.0, 0.0, 0.0, 0.0, 0.0;
  return motion;
}

// Flat seabed 12 m below the DVL.
std::vector<std::optional<double>> DvlRanges(const InternalSensor& dvl, const TrueMotion& motion) {
  std::vector<Ray_W> rays;
  dvl.Rays(motion, &rays);
  std::vector<std::optional<double>> ranges;
  for (const Ray_W& ray : rays) ranges.push_back((30.0 - ray.origin_W_m.z()) / ray.direction_W.z());
  return ranges;
}

void RunSet(benchmark::State& state, bool write_csv) {
  std::vector<std::unique_ptr<InternalSensor>> sensors;
  std::vector<std::unique_ptr<CsvWriter>> csvs;
  for (int k = 0; k < 4; ++k) {
    sensors.push_back(MakeInternalSensor(Config(k), 100 + static_cast<uint64_t>(k)));
    csvs.push_back(write_csv ? std::make_unique<CsvWriter>("/dev/null", sensors.back()->CsvHeader())
                             : nullptr);
  }
  const std::vector<std::optional<double>> ranges = DvlRanges(*sensors[3], Motion(0));
  int64_t i = 0;
  for (auto _ : state) {
    const TrueMotion motion = Motion(i++);
    for (size_t k = 0; k < 3; ++k) benchmark::DoNotOptimize(sensors[k]->Sample(motion, {}, csvs[k].get()));
    benchmark::DoNotOptimize(sensors[3]->Sample(motion, ranges, csvs[3].get()));
  }
  state.SetItemsProcessed(state.iterations() * 4);
  state.counters["sets_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_FourSensorSet(benchmark::State& state) { RunSet(state, false); }
void BM_FourSensorSetWithCsv(benchmark::State& state) { RunSet(state, true); }

// Baseline: the same four true readings without error models or the interface.
void BM_FourSensorTruthBaseline(benchmark::State& state) {
  const v1::SensorConfig dvl_config = Config(3);
  const DvlSensor dvl_geometry(dvl_config.dvl(), 1);
  const RigidTransform X_BS = RigidTransform::Identity();
  int64_t i = 0;
  for (auto _ : state) {
    const TrueMotion motion = Motion(i++);
    const Eigen::Vector3d f = TrueSpecificForce_S(motion, X_BS, false);
    const Eigen::Vector3d w = motion.nu_B.tail<3>();
    const double yaw = RollPitchYawFromQuaternion(motion.q_WB).yaw_rad;
    const MountedMotion mounted = ComputeMountedMotion(motion, X_BS);
    const double depth = std::max(mounted.p_WS_W_m.z(), 0.0);
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& b : dvl_geometry.beam_directions_S()) {
      normal += b * b.transpose();
      rhs += b * b.dot(mounted.v_WS_S_mps);
    }
    const Eigen::Vector3d v = normal.ldlt().solve(rhs);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(w);
    benchmark::DoNotOptimize(yaw);
    benchmark::DoNotOptimize(depth);
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(state.iterations() * 4);
  state.counters["sets_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_OneSensor(benchmark::State& state) {
  const int index = static_cast<int>(state.range(0));
  auto sensor = MakeInternalSensor(Config(index), 7);
  state.SetLabel(Config(index).name());
  const std::vector<std::optional<double>> ranges =
      sensor->NeedsRays() ? DvlRanges(*sensor, Motion(0)) : std::vector<std::optional<double>>();
  int64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sensor->Sample(Motion(i++), ranges, nullptr));
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_FourSensorTruthBaseline);
BENCHMARK(BM_FourSensorSet);
BENCHMARK(BM_FourSensorSetWithCsv);
BENCHMARK(BM_OneSensor)->DenseRange(0, 3);

}  // namespace
}  // namespace bathyray

BENCHMARK_MAIN();
