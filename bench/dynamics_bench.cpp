// Steps per second of the 6-DOF plant (VehiclePlant::Step: RK4 over the rigid body,
// thruster and fin states, current) for URIS (four affine thrusters) and REMUS 100
// (bilinear propeller with speed lag, two lagged fins, hull drag, lift and cross-flow
// drag, Gauss-Markov current), at a 100 Hz step. The real-time factor is
// steps/s x 0.01 s. Sensors are not included.
//
//   build/bench/dynamics_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <string>

#include <benchmark/benchmark.h>

#include "dynamics_client/dynamics/vehicle_plant.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

constexpr double kDtS = 0.01;

VehicleModel Load(const std::string& file) {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/" + file, &spec);
  return MakeVehicleModel(spec);
}

void RunPlant(benchmark::State& bench, const VehicleModel& model, const ActuatorCommands& c) {
  v1::EnvironmentSpec env_spec;
  env_spec.mutable_current()->set_speed_mps(0.2);
  env_spec.mutable_current()->set_speed_mu_per_s(0.01);
  env_spec.mutable_current()->set_speed_sigma_mps_per_sqrt_s(0.01);
  const EnvironmentModel env = MakeEnvironmentModel(env_spec);
  VehicleState start;
  start.p_WB_W_m = {0.0, 0.0, 20.0};
  VehiclePlant plant(model, env, 1, start);
  for (int i = 0; i < 1000; ++i) plant.Step(c, kDtS);  // warm up: past the transients
  for (auto _ : bench) {
    plant.Step(c, kDtS);
    benchmark::DoNotOptimize(plant.state());
  }
  bench.SetItemsProcessed(bench.iterations());
  bench.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(bench.iterations()) * kDtS, benchmark::Counter::kIsRate);
}

void BM_UrisPlantStep(benchmark::State& bench) {
  static const VehicleModel model = Load("uris.yaml");
  ActuatorCommands c;
  c.thruster = {900.0, 800.0, 300.0, 300.0};
  RunPlant(bench, model, c);
}
BENCHMARK(BM_UrisPlantStep);

void BM_Remus100PlantStep(benchmark::State& bench) {
  static const VehicleModel model = Load("remus100.yaml");
  ActuatorCommands c;
  c.thruster = {1525.0};
  c.fin_angle_rad = {0.1, -0.05};
  RunPlant(bench, model, c);
}
BENCHMARK(BM_Remus100PlantStep);

}  // namespace
}  // namespace bathyray

BENCHMARK_MAIN();
