#include "dynamics_client/sensors/internal/ray_w.h"

#include "proto/proto_conversions.h"

namespace bathyray {

RigidTransform RayFrame_W(const Ray_W& ray) {
  const Eigen::Vector3d x = ray.direction_W.normalized();
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x);
  if (y.norm() < 1e-6) y = Eigen::Vector3d::UnitX().cross(x);
  y.normalize();
  Eigen::Matrix3d R_WR;
  R_WR.col(0) = x;
  R_WR.col(1) = y;
  R_WR.col(2) = x.cross(y);
  RigidTransform X_WR = RigidTransform::Identity();
  X_WR.linear() = R_WR;
  X_WR.translation() = ray.origin_W_m;
  return X_WR;
}

void MakeEchoSounderRayRequest(const Ray_W& ray, v1::EchoSounderSpec* spec,
                               v1::Pose* vehicle_pose_ned) {
  spec->Clear();
  ToProto(RigidTransform::Identity(), spec->mutable_mount_body());
  spec->set_cone_half_angle_rad(ray.cone_half_angle_rad);
  spec->set_max_range_m(ray.max_range_m);
  spec->set_range_resolution_m(ray.max_range_m / 256.0);
  ToProto(RayFrame_W(ray), vehicle_pose_ned);
}

}  // namespace bathyray
