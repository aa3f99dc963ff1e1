#include "dynamics_client/guidance/thrust_allocator.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_client/actuators/thruster.h"
#include "tests/dynamics_client/guidance/closed_loop_test_util.h"

namespace bathyray {
namespace {

using testing::Uris;

// The wrench the commands give in steady state at rest.
Vector6d DeliveredWrench(const VehicleModel& model, const std::vector<double>& commands) {
  Vector6d tau = Vector6d::Zero();
  for (size_t i = 0; i < model.thrusters.size(); ++i) {
    const ThrusterModel& t = model.thrusters[i];
    const double thrust = SteadyStateThrust(t, commands[i], 0.0, 1026.0);
    tau.head<3>() += thrust * t.direction_body;
    tau.tail<3>() += t.position_body_m.cross(thrust * t.direction_body);
  }
  return tau;
}

TEST(ThrustAllocatorTest, ProducibleWrenchIsDeliveredExactly) {
  ThrustAllocator allocator(Uris(), 1500.0, 1026.0, "a");
  EXPECT_TRUE(allocator.CanProduce({0, 2, 4, 5}));
  EXPECT_FALSE(allocator.CanProduce({1}));  // no sway thruster
  Vector6d primary = Vector6d::Zero(), secondary = Vector6d::Zero();
  primary << 0.0, 0.0, -12.0, 0.0, 0.5, 1.2;
  secondary(0) = 20.0;
  std::vector<double> commands;
  const Vector6d delivered = allocator.Allocate(primary, secondary, Vector6d::Zero(), &commands);
  ASSERT_EQ(commands.size(), 4u);
  const Vector6d expected = primary + secondary;
  EXPECT_LT((delivered - expected).norm(), 1e-9);
  // The commands, through the thruster model, give that wrench.
  EXPECT_LT((DeliveredWrench(Uris(), commands) - expected).norm(), 1e-6);
}

TEST(ThrustAllocatorTest, SaturationScalesSurgeBeforeHeadingAndDepth) {
  ThrustAllocator allocator(Uris(), 1500.0, 1026.0, "a");
  // Per surge thruster at 1500 rpm: C_T 1500^2 = 32.28 N, so at most 64.6 N of surge.
  const double t_max = 0.00001434760 * 1500.0 * 1500.0;
  EXPECT_NEAR(allocator.MaxAlong(0, true), 2.0 * t_max, 1e-9);
  // Yaw: +-1/0.6 N per N m on the surge pair; the forward limit binds first.
  EXPECT_NEAR(allocator.MaxAlong(5, true), 0.6 * t_max, 1e-9);
  Vector6d primary = Vector6d::Zero(), secondary = Vector6d::Zero();
  primary(5) = 3.0;       // yaw moment: +-5 N per surge thruster
  secondary(0) = 500.0;   // far beyond what the pair can give
  std::vector<double> commands;
  const Vector6d delivered = allocator.Allocate(primary, secondary, Vector6d::Zero(), &commands);
  EXPECT_NEAR(delivered(5), 3.0, 1e-9);  // heading authority kept
  // Surge scaled until the harder-working thruster saturates: 2 (t_max - 5) N.
  EXPECT_NEAR(delivered(0), 2.0 * (t_max - 5.0), 1e-9);
  for (double rpm : commands) EXPECT_LE(std::abs(rpm), 1500.0 + 1e-9);
  // A primary demand beyond the limits is scaled as a whole (direction kept).
  primary << 0.0, 0.0, 1000.0, 0.0, 0.0, 1000.0;
  const Vector6d scaled = allocator.Allocate(primary, Vector6d::Zero(), Vector6d::Zero(), &commands);
  EXPECT_NEAR(scaled(2) / scaled(5), 1.0, 1e-9);
  EXPECT_GT(scaled(5), 1.0);
}

}  // namespace
}  // namespace bathyray
