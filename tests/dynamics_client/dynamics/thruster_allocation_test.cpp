// The allocation matrix: column i is [d_i; r_i x d_i], and B T equals the summed
// wrench of affine thrusters without reaction torque.
#include "dynamics_client/dynamics/thruster_allocation.h"

#include <gtest/gtest.h>

#include "dynamics_client/actuators/affine_thruster.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

TEST(ThrusterAllocationTest, UrisColumnsAreDirectionsAndMoments) {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml", &spec);
  const VehicleModel model = MakeVehicleModel(spec);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> B = ThrusterAllocationMatrix(model);
  ASSERT_EQ(B.cols(), 4);
  Vector6d c0, c1, c2, c3;
  c0 << 1, 0, 0, 0, 0, 0.3;    // (0, -0.3, 0) x (1, 0, 0) = (0, 0, 0.3)
  c1 << 1, 0, 0, 0, 0, -0.3;
  c2 << 0, 0, 1, 0, -0.3, 0;   // (0.3, 0, 0) x (0, 0, 1) = (0, -0.3, 0)
  c3 << 0, 0, 1, 0, 0.3, 0;
  EXPECT_TRUE(B.col(0).isApprox(c0, 1e-12));
  EXPECT_TRUE(B.col(1).isApprox(c1, 1e-12));
  EXPECT_TRUE(B.col(2).isApprox(c2, 1e-12));
  EXPECT_TRUE(B.col(3).isApprox(c3, 1e-12));
  const std::vector<double> rpm = {900.0, -400.0, 700.0, 1100.0};
  Eigen::Vector4d thrust;
  for (int i = 0; i < 4; ++i) thrust(i) = AffineThrust(model.thrusters[static_cast<std::size_t>(i)], rpm[static_cast<std::size_t>(i)]);
  EXPECT_TRUE((B * thrust).isApprox(TotalThrusterWrench(model, rpm), 1e-12));
}

}  // namespace
}  // namespace bathyray
