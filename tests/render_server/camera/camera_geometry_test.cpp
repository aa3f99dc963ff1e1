// The camera's geometry against independent truth: K [R|t] X for projection, Embree's
// ray distances for depth and object ids for the mask, cv::projectPoints for distortion.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "render_server/camera/camera_projection.h"
#include "tests/render_server/camera/camera_test_util.h"

namespace bathyray {
namespace {

using testing::ForwardLookingR_BC;
using testing::RenderFrame;
using testing::SmallCameraSpec;

// R_WC looking from p_W at target_W with image y as close to NED down as possible, then
// turned about the camera's own axes: roll about z_C, pitch about x_C, yaw about y_C.
Eigen::Matrix3d LookAt(const Eigen::Vector3d& p_W, const Eigen::Vector3d& target_W, double roll,
                       double dpitch, double dyaw) {
  const Eigen::Vector3d z = (target_W - p_W).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_WC;
  R_WC << x, y, z;
  return R_WC * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
         Eigen::AngleAxisd(dpitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
         Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// X_WB that puts the camera (mounted with spec's X_BC) at X_WC.
RigidTransform BodyPoseFor(const RigidTransform& X_WC, const v1::CameraSpec& spec) {
  return X_WC * ToEigen(spec.mount_body()).inverse();
}

struct ViewCase {
  Eigen::Vector3d offset_m;  // camera position minus object centre, NED
  double roll, dpitch, dyaw;
};

const ViewCase kViews[] = {
    {{-8.0, 0.0, -3.0}, 0.0, 0.0, 0.0},
    {{-5.0, 4.0, -4.0}, 0.5, -0.1, 0.2},
    {{3.0, -7.0, -2.0}, -1.0, 0.15, -0.25},
    {{0.5, 0.3, -9.0}, 2.0, 0.2, 0.1},
    {{-2.0, -6.0, -1.0}, 3.0, -0.2, 0.3},
};

class CameraGeometryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // A 0.2 m cube standing on a flat seabed 30 m deep at (200, 200).
    box_scene_ = BuildScene(testing::FlatSceneWithBox(30.0, 200.0, 200.0, 0.2, 0.2, 0.2));
    plane_scene_ = BuildScene(testing::PlaneScene(20.0, 0.05, -0.03));
    big_box_scene_ = BuildScene(testing::FlatSceneWithBox(30.0, 200.0, 200.0, 2.0, 1.5, 1.0));
  }
  static inline std::shared_ptr<const Scene> box_scene_, plane_scene_, big_box_scene_;
  const Eigen::Vector3d box_centre_W_{200.0, 200.0, 29.9};
};

TEST_F(CameraGeometryTest, SmallObjectLandsWherePinholeProjectionPredicts) {
  v1::CameraSpec spec = SmallCameraSpec(ForwardLookingR_BC(), 320, 240);
  spec.set_want_mask(true);
  const CameraIntrinsics k = MakeCameraParams(spec).intrinsics;
  for (const ViewCase& view : kViews) {
    const Eigen::Vector3d p_WC = box_centre_W_ + view.offset_m;
    RigidTransform X_WC = RigidTransform::Identity();
    X_WC.linear() = LookAt(p_WC, box_centre_W_, view.roll, view.dpitch, view.dyaw);
    X_WC.translation() = p_WC;
    const Eigen::Vector2d predicted = ProjectPinhole(k, X_WC.inverse() * box_centre_W_);
    ASSERT_GT(predicted.x(), 10);
    ASSERT_LT(predicted.x(), 310);
    ASSERT_GT(predicted.y(), 10);
    ASSERT_LT(predicted.y(), 230);
    const v1::CameraResult r = RenderFrame(*box_scene_, BodyPoseFor(X_WC, spec), spec);
    int count = 0;
    const Eigen::Vector2d centroid = testing::MaskCentroid(r, 1, &count);
    EXPECT_GE(count, 4) << "offset " << view.offset_m.transpose();
    EXPECT_NEAR(centroid.x(), predicted.x(), 1.0) << "offset " << view.offset_m.transpose();
    EXPECT_NEAR(centroid.y(), predicted.y(), 1.0) << "offset " << view.offset_m.transpose();
  }
}

TEST_F(CameraGeometryTest, ResultCarriesCameraPoseAndSize) {
  v1::CameraSpec spec = SmallCameraSpec(ForwardLookingR_BC(), 64, 48);
  const RigidTransform X_WB = MakeTransform({190, 200, 25}, QuaternionFromRollPitchYaw({0.1, 0.2, 0.3}));
  const v1::CameraResult r = RenderFrame(*box_scene_, X_WB, spec);
  EXPECT_EQ(r.width_px(), 64u);
  EXPECT_EQ(r.height_px(), 48u);
  EXPECT_EQ(r.image().size(), 64u * 48u * 3u);
  const RigidTransform X_WC = ToEigen(r.camera_pose_ned());
  const RigidTransform expected = X_WB * ToEigen(spec.mount_body());
  EXPECT_TRUE(X_WC.isApprox(expected, 1e-9));
}

// Pixel ray of (u, v): the direction in C with z = 1.
Eigen::Vector3d PixelRay_C(const CameraIntrinsics& k, double u, double v) {
  return {(u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0};
}

TEST_F(CameraGeometryTest, DepthEqualsEmbreeRayDistanceWithinOnePercent) {
  v1::CameraSpec spec = SmallCameraSpec(ForwardLookingR_BC(), 160, 120);
  spec.set_want_depth(true);
  spec.set_far_m(150.0);
  const CameraParams params = MakeCameraParams(spec);
  const CameraIntrinsics& k = params.intrinsics;
  const RigidTransform X_WB = MakeTransform({100, 150, 12}, QuaternionFromRollPitchYaw({0.17, -0.5, 0.7}));
  const RigidTransform X_WC = X_WB * params.X_BC;
  const v1::CameraResult r = RenderFrame(*plane_scene_, X_WB, spec);
  const std::vector<float> depth = testing::DepthOf(r);
  ASSERT_EQ(depth.size(), 160u * 120u);
  int compared = 0, empty_agree = 0;
  for (int v = 0; v < 120; v += 3) {
    for (int u = 0; u < 160; u += 3) {
      const Eigen::Vector3d ray_C = PixelRay_C(k, u, v);
      const Eigen::Vector3d dir_W = (X_WC.linear() * ray_C).normalized();
      const RayHit hit = plane_scene_->bvh().Intersect(
          X_WC.translation().cast<float>(), dir_W.cast<float>(),
          static_cast<float>(params.far_m * ray_C.norm()));
      const double got = depth[static_cast<size_t>(v) * 160 + u];
      if (!hit.hit()) {
        EXPECT_EQ(got, 0.0) << "pixel " << u << "," << v;
        ++empty_agree;
        continue;
      }
      const double expected = hit.distance_m / ray_C.norm();
      if (expected > 0.98 * params.far_m) continue;  // at the far clip either may win
      EXPECT_NEAR(got, expected, 0.01 * expected) << "pixel " << u << "," << v;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST_F(CameraGeometryTest, MaskMatchesEmbreeObjectIdsExceptOnSilhouetteEdges) {
  v1::CameraSpec spec = SmallCameraSpec(ForwardLookingR_BC(), 160, 120);
  spec.set_want_mask(true);
  const CameraParams params = MakeCameraParams(spec);
  const CameraIntrinsics& k = params.intrinsics;
  RigidTransform X_WC = RigidTransform::Identity();
  const Eigen::Vector3d p_WC(194.0, 196.5, 27.0);
  X_WC.linear() = LookAt(p_WC, {200.0, 200.0, 29.5}, 0.3, 0.0, 0.0);
  X_WC.translation() = p_WC;
  const v1::CameraResult r = RenderFrame(*big_box_scene_, BodyPoseFor(X_WC, spec), spec);
  const std::vector<uint16_t> mask = testing::MaskOf(r);
  std::vector<uint16_t> truth(mask.size());
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      const Eigen::Vector3d ray_C = PixelRay_C(k, u, v);
      const Eigen::Vector3d dir_W = (X_WC.linear() * ray_C).normalized();
      const RayHit hit = big_box_scene_->bvh().Intersect(
          p_WC.cast<float>(), dir_W.cast<float>(), static_cast<float>(params.far_m * ray_C.norm()));
      truth[static_cast<size_t>(v) * 160 + u] = hit.hit() ? static_cast<uint16_t>(hit.object_id) : 65535;
    }
  }
  int object = 0, seabed = 0, off_edge_mismatches = 0, edge_mismatches = 0;
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      const size_t i = static_cast<size_t>(v) * 160 + u;
      object += mask[i] == 1;
      seabed += mask[i] == 0;
      if (mask[i] == truth[i]) continue;
      bool edge = false;
      for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= 160 || vv >= 120) continue;
        edge |= truth[static_cast<size_t>(vv) * 160 + uu] != truth[i];
      }
      (edge ? edge_mismatches : off_edge_mismatches)++;
    }
  }
  EXPECT_GT(object, 1000);
  EXPECT_GT(seabed, 1000);
  EXPECT_EQ(off_edge_mismatches, 0);
  EXPECT_LT(edge_mismatches, object / 50);
}

TEST_F(CameraGeometryTest, DistortedPointLandsWhereOpenCvProjectPointsSays) {
  v1::CameraSpec spec = SmallCameraSpec(ForwardLookingR_BC(), 320, 240);
  spec.set_fx_px(200.0);
  spec.set_fy_px(205.0);
  spec.set_cx_px(162.0);
  spec.set_cy_px(117.0);
  spec.mutable_distortion()->set_k1(-0.28);
  spec.mutable_distortion()->set_k2(0.09);
  spec.mutable_distortion()->set_p1(0.0015);
  spec.mutable_distortion()->set_p2(-0.001);
  spec.mutable_distortion()->set_k3(-0.01);
  spec.set_want_mask(true);
  const CameraParams params = MakeCameraParams(spec);
  const CameraIntrinsics& k = params.intrinsics;
  const cv::Matx33d K(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const cv::Vec<double, 5> D(-0.28, 0.09, 0.0015, -0.001, -0.01);
  // The object towards the image corners, where the lens moves it most.
  const std::pair<double, double> turns[] = {{0.0, 0.0}, {0.45, 0.35}, {-0.5, 0.3}, {0.4, -0.45}};
  for (const auto& [dyaw, dpitch] : turns) {
    const Eigen::Vector3d p_WC = box_centre_W_ + Eigen::Vector3d(-6.0, 1.0, -2.0);
    RigidTransform X_WC = RigidTransform::Identity();
    X_WC.linear() = LookAt(p_WC, box_centre_W_, 0.2, dpitch, dyaw);
    X_WC.translation() = p_WC;
    const Eigen::Vector3d p_C = X_WC.inverse() * box_centre_W_;
    std::vector<cv::Point2d> projected;
    cv::projectPoints(std::vector<cv::Point3d>{{p_C.x(), p_C.y(), p_C.z()}}, cv::Vec3d(0, 0, 0),
                      cv::Vec3d(0, 0, 0), K, D, projected);
    const Eigen::Vector2d pinhole = ProjectPinhole(k, p_C);
    const v1::CameraResult r = RenderFrame(*box_scene_, BodyPoseFor(X_WC, spec), spec);
    int count = 0;
    const Eigen::Vector2d centroid = testing::MaskCentroid(r, 1, &count);
    ASSERT_GE(count, 4) << "turn " << dyaw << "," << dpitch;
    EXPECT_NEAR(centroid.x(), projected[0].x, 1.0) << "turn " << dyaw << "," << dpitch;
    EXPECT_NEAR(centroid.y(), projected[0].y, 1.0) << "turn " << dyaw << "," << dpitch;
    if (dyaw != 0.0) {
      // The test means something only where the lens moves the point by several pixels.
      EXPECT_GT(std::hypot(pinhole.x() - projected[0].x, pinhole.y() - projected[0].y), 4.0);
    }
  }
}

TEST(CameraProjectionTest, ClipMatrixPutsPixelCentresAtOpenCvCoordinates) {
  const CameraIntrinsics k{200, 100, 150.0, 160.0, 97.0, 51.0};
  const Eigen::Matrix4d m = ClipFromCamera(k, 0.5, 50.0);
  const Eigen::Vector3d p_C(0.7, -0.4, 6.0);
  const Eigen::Vector4d clip = m * p_C.homogeneous();
  const Eigen::Vector2d uv = ProjectPinhole(k, p_C);
  // Window x = (ndc + 1) w / 2 is u + 0.5 (GL pixel centres are at i + 0.5).
  EXPECT_NEAR((clip.x() / clip.w() + 1.0) * 0.5 * k.width_px, uv.x() + 0.5, 1e-9);
  EXPECT_NEAR((clip.y() / clip.w() + 1.0) * 0.5 * k.height_px, uv.y() + 0.5, 1e-9);
  const Eigen::Vector4d near_clip = m * Eigen::Vector3d(0, 0, 0.5).homogeneous();
  const Eigen::Vector4d far_clip = m * Eigen::Vector3d(0, 0, 50.0).homogeneous();
  EXPECT_NEAR(near_clip.z() / near_clip.w(), -1.0, 1e-12);
  EXPECT_NEAR(far_clip.z() / far_clip.w(), 1.0, 1e-12);
}

TEST(CameraProjectionTest, HorizontalFovGivesFocalLength) {
  const CameraIntrinsics k = IntrinsicsFromHorizontalFov(640, 480, 90.0 * 3.14159265358979 / 180.0);
  EXPECT_NEAR(k.fx_px, 320.0, 1e-9);
  EXPECT_EQ(k.fy_px, k.fx_px);
  EXPECT_EQ(k.cx_px, 319.5);
  EXPECT_EQ(k.cy_px, 239.5);
}

}  // namespace
}  // namespace bathyray
