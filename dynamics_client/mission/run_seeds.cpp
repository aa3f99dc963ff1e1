#include "dynamics_client/mission/run_seeds.h"

#include "proto/random.h"

namespace bathyray {

uint64_t VehicleSeed(uint64_t scenario_seed, size_t vehicle_index) {
  return MixSeed(MixSeed(scenario_seed, 0x76656869636c65ull), vehicle_index);
}

uint64_t SensorSeed(uint64_t scenario_seed, size_t vehicle_index, size_t sensor_index) {
  // Vehicle 0 keeps the foundation's seeds, so single-vehicle runs are unchanged.
  const uint64_t base =
      vehicle_index == 0 ? scenario_seed : MixSeed(VehicleSeed(scenario_seed, vehicle_index), 1);
  return MixSeed(base, sensor_index);
}

}  // namespace bathyray
