// Seeds of a run, all derived from Scenario.seed: the plant of vehicle i, and the
// frames of sensor j of vehicle i (frame k's seed is MixSeed(SensorSeed(i, j), k); ray
// r of an internal sensor's sample k: MixSeed(MixSeed(SensorSeed(i, j), k), r)).
// run.json lists them. Pure functions; thread safe.
#pragma once

#include <cstddef>
#include <cstdint>

namespace bathyray {

uint64_t VehicleSeed(uint64_t scenario_seed, size_t vehicle_index);
uint64_t SensorSeed(uint64_t scenario_seed, size_t vehicle_index, size_t sensor_index);

}  // namespace bathyray
