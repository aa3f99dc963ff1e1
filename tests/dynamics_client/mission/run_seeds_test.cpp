#include "dynamics_client/mission/run_seeds.h"

#include <gtest/gtest.h>

#include "proto/random.h"

namespace bathyray {
namespace {

TEST(RunSeedsTest, TheFirstVehiclesSensorsKeepTheFoundationsSeeds) {
  for (uint64_t seed : {0ull, 1ull, 7ull, 0xFFFFFFFFFFFFFFFFull}) {
    for (size_t j = 0; j < 4; ++j) EXPECT_EQ(SensorSeed(seed, 0, j), MixSeed(seed, j));
  }
}

TEST(RunSeedsTest, SeedsArePinnedSoOutputsStayReproducibleAcrossVersions) {
  // The seeds run.json of scenario seed 7 lists (two vehicles, three and two sensors).
  EXPECT_EQ(VehicleSeed(7, 0), 8721090474933120019ull);
  EXPECT_EQ(VehicleSeed(7, 1), 1908321658066419620ull);
  EXPECT_EQ(SensorSeed(7, 0, 0), 11601954920945687888ull);
  EXPECT_EQ(SensorSeed(7, 0, 2), 17224172085814043037ull);
  EXPECT_EQ(SensorSeed(7, 1, 0), 2966865858506889203ull);
  EXPECT_EQ(SensorSeed(7, 1, 1), 5976433882520369391ull);
}

TEST(RunSeedsTest, EveryVehicleAndSensorGetsItsOwnSeed) {
  EXPECT_NE(VehicleSeed(3, 0), VehicleSeed(3, 1));
  EXPECT_NE(VehicleSeed(3, 0), VehicleSeed(4, 0));
  EXPECT_NE(SensorSeed(3, 0, 0), SensorSeed(3, 1, 0));
  EXPECT_NE(SensorSeed(3, 1, 0), SensorSeed(3, 1, 1));
  EXPECT_NE(SensorSeed(3, 1, 0), SensorSeed(3, 2, 0));
}

}  // namespace
}  // namespace bathyray
