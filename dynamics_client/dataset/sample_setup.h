// One dataset sample as a run: the generated world becomes the scene, the survey line a
// two-waypoint mission flown at constant depth, and the config's sensors (with the
// sample's water and light draws) start recording after the run-in.
#pragma once

#include <cstdint>

#include "dynamics_client/dataset/dataset_config.h"
#include "dynamics_client/dataset/world_generator.h"
#include "dynamics_client/mission/run_setup.h"

namespace bathyray {

// Seed of sample k of a dataset: everything of the sample (world, plant, frames)
// derives from it, so a sample is the same whichever thread or server renders it.
uint64_t DatasetSampleSeed(uint64_t dataset_seed, uint32_t sample_index);

// The vehicle starts at the run-in start, at the line's depth, heading along the line,
// already at survey speed (nu_B = [speed 0 0 0 0 0]); the run lasts run-in + line
// length / speed; rendered sensors start at the end of the run-in.
RunSetup MakeSampleRunSetup(const DatasetSetup& setup, const GeneratedWorld& world,
                            uint32_t sample_index, uint64_t sample_seed);

}  // namespace bathyray
