#include "dynamics_client/sensors/internal/ray_w.h"

#include <gtest/gtest.h>

#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

TEST(RayWTest, RayFrameLooksAlongTheRayAndIsARotation) {
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 2, 3).normalized(),
        Eigen::Vector3d(-1, 0, 0)}) {
    Ray_W ray;
    ray.origin_W_m = {1, 2, 3};
    ray.direction_W = d;
    const RigidTransform X_WR = RayFrame_W(ray);
    const Eigen::Matrix3d R = X_WR.linear();
    EXPECT_NEAR((R.col(0) - d).norm(), 0.0, 1e-12);
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_EQ(X_WR.translation(), ray.origin_W_m);
  }
}

TEST(RayWTest, EchoSounderRequestTracesTheRay) {
  Ray_W ray;
  ray.origin_W_m = {5, 6, 7};
  ray.direction_W = Eigen::Vector3d(0.5, 0, std::sqrt(0.75));
  ray.max_range_m = 64.0;
  ray.cone_half_angle_rad = 0.03;
  v1::EchoSounderSpec spec;
  v1::Pose pose;
  MakeEchoSounderRayRequest(ray, &spec, &pose);
  EXPECT_EQ(spec.max_range_m(), 64.0);
  EXPECT_EQ(spec.cone_half_angle_rad(), 0.03);
  EXPECT_EQ(spec.range_resolution_m(), 0.25);
  EXPECT_TRUE(ValidatePose(spec.mount_body(), "mount").empty());
  EXPECT_TRUE(ValidatePose(pose, "pose").empty());
  // Boresight (+x of the echo-sounder frame) in W, through X_WB * X_BS.
  const RigidTransform X_WS = ToEigen(pose) * ToEigen(spec.mount_body());
  EXPECT_NEAR((X_WS.linear().col(0) - ray.direction_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X_WS.translation() - ray.origin_W_m).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace bathyray
