// Object shading and lamp shadows in rendered frames: a sphere lit by one lamp beside
// the camera follows Lambert's cosine law across its disc (smooth normals, no facets),
// and a box lit by an off-axis lamp casts its shadow on the seabed where the geometry
// puts it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "render_server/camera/jerlov_water.h"
#include "tests/render_server/camera/camera_test_util.h"

namespace bathyray {
namespace {

using testing::DownLookingR_BC;
using testing::MaskOf;
using testing::RenderFrame;
using testing::SmallCameraSpec;

constexpr double kSeabedDepth_m = 30.0;

// A UV sphere of radius_m as OFF text, vertices shared between faces, its mesh frame
// origin at the bottom of the sphere (centre at z = -radius, up in NED).
std::string SphereOff(double radius_m, int segments, int rings) {
  std::ostringstream os;
  os.precision(17);
  const int vertices = 2 + (rings - 1) * segments;
  const int faces = 2 * segments * (rings - 1);
  os << "OFF\n" << vertices << " " << faces << " 0\n";
  os << "0 0 " << -2.0 * radius_m << "\n";  // top
  for (int r = 1; r < rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double az = 2.0 * std::numbers::pi * s / segments;
      os << radius_m * std::sin(polar) * std::cos(az) << " " << radius_m * std::sin(polar) * std::sin(az)
         << " " << -radius_m - radius_m * std::cos(polar) << "\n";
    }
  }
  os << "0 0 0\n";  // bottom
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) os << "3 0 " << ring(1, s + 1) << " " << ring(1, s) << "\n";
  for (int r = 1; r < rings - 1; ++r) {
    for (int s = 0; s < segments; ++s) {
      os << "3 " << ring(r, s) << " " << ring(r, s + 1) << " " << ring(r + 1, s + 1) << "\n";
      os << "3 " << ring(r, s) << " " << ring(r + 1, s + 1) << " " << ring(r + 1, s) << "\n";
    }
  }
  for (int s = 0; s < segments; ++s) {
    os << "3 " << vertices - 1 << " " << ring(rings - 1, s) << " " << ring(rings - 1, s + 1) << "\n";
  }
  return os.str();
}

v1::CameraSpec OneLampSpec(const Eigen::Vector3d& p_BL_B, double gain, bool shadows) {
  v1::CameraSpec spec = SmallCameraSpec(DownLookingR_BC(), 320, 240);
  spec.set_water_type("I");
  spec.set_surface_irradiance(0.0);  // night: the lamp alone
  spec.set_texture_contrast(0.0);
  spec.set_want_mask(true);
  spec.mutable_noise()->set_gain(gain);
  spec.set_lamp_shadows(shadows);
  v1::CameraLamp* lamp = spec.add_lamps();
  ToProto(p_BL_B, lamp->mutable_position_body_m());
  lamp->mutable_direction_body()->set_z(1.0);
  lamp->set_cone_half_angle_rad(1.0);
  lamp->set_intensity(20.0);
  return spec;
}

uint8_t Green(const v1::CameraResult& r, int u, int v) {
  return static_cast<uint8_t>(r.image()[3 * (static_cast<size_t>(v) * r.width_px() + u) + 1]);
}

TEST(CameraShadingTest, SphereUnderOneLampFollowsLambertAcrossItsDisc) {
  constexpr double kRadius = 0.5, kAbove = 3.0;  // camera 3 m above the sphere's centre
  v1::SceneDescription description = testing::FlatScene(kSeabedDepth_m);
  v1::SceneObject* sphere = description.add_objects();
  sphere->set_id(1);
  sphere->set_name("sphere");
  sphere->mutable_mesh()->set_name("sphere.off");
  sphere->mutable_mesh()->set_content(SphereOff(kRadius, 24, 12));
  *sphere->mutable_pose_ned() = MakePoseProto({200, 200, kSeabedDepth_m}, RollPitchYaw{});
  const auto scene = BuildScene(description);
  const Eigen::Vector3d c_W(200, 200, kSeabedDepth_m - kRadius), p_WC = c_W - Eigen::Vector3d(0, 0, kAbove);
  constexpr double kGain = 0.4;
  const v1::CameraSpec spec = OneLampSpec(Eigen::Vector3d::Zero(), kGain, true);
  const v1::CameraResult r = RenderFrame(*scene, MakeTransform(p_WC, Eigen::Quaterniond::Identity()), spec);
  const std::vector<uint16_t> mask = MaskOf(r);
  const CameraParams p = MakeCameraParams(spec);
  const CameraIntrinsics& k = p.intrinsics;
  const double c_g = JerlovOptics(JerlovWater::kI).beam_attenuation_per_m()[1];
  const double albedo_g = MaterialAlbedo("object")[1];
  const Eigen::Matrix3d R_WC = DownLookingR_BC().toRotationMatrix();

  // Per pixel on the disc: the model's direct lamp light on the true sphere; the lamps'
  // veil is a near-constant offset, taken as the median difference.
  struct Sample { double rho, predicted, rendered; };
  std::vector<Sample> samples;
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      if (mask[static_cast<size_t>(v) * k.width_px + u] != 1) continue;
      const Eigen::Vector3d dir = (R_WC * Eigen::Vector3d((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0)).normalized();
      const Eigen::Vector3d oc = p_WC - c_W;
      const double b = oc.dot(dir), disc = b * b - (oc.squaredNorm() - kRadius * kRadius);
      if (disc <= 0) continue;
      const double d = -b - std::sqrt(disc);
      const Eigen::Vector3d n = (p_WC + d * dir - c_W) / kRadius;
      const double cosine = -n.dot(dir);
      // Fraction of the disc's radius: sin(angle off the centre) / sin(angular radius).
      const Eigen::Vector3d to_centre = (c_W - p_WC).normalized();
      const double rho = dir.cross(to_centre).norm() * kAbove / kRadius;
      const double e = 20.0 * cosine / (d * d) * std::exp(-c_g * d);
      const double dn = 255.0 * kGain * albedo_g * e * std::exp(-c_g * d);  // 255 g pi (rho/pi) E
      samples.push_back({rho, dn, static_cast<double>(Green(r, u, v))});
    }
  }
  ASSERT_GT(samples.size(), 2000u);
  std::vector<double> offsets;
  for (const Sample& s : samples) offsets.push_back(s.rendered - s.predicted);
  std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
  const double veil = offsets[offsets.size() / 2];
  EXPECT_GT(veil, -1.0);
  EXPECT_LT(veil, 20.0);
  // Stated tolerance: 4 % + 2 DN inside 0.9 of the disc radius (the limb's pixels mix
  // with the seabed behind); centre about 180 DN, at 0.9 of the radius about 80 DN.
  int checked = 0;
  double worst = 0.0;
  for (const Sample& s : samples) {
    if (s.rho > 0.9) continue;
    ++checked;
    const double error = std::abs(s.rendered - s.predicted - veil);
    worst = std::max(worst, error / (0.04 * s.predicted + 2.0));
  }
  EXPECT_GT(checked, 1500);
  EXPECT_LE(worst, 1.0) << "worst error in units of the tolerance; veil " << veil;
}

TEST(CameraShadingTest, BoxUnderAnOffAxisLampCastsItsShadowWhereTheGeometryPutsIt) {
  // A 1 m cube on the seabed 4 m below a level camera looking straight down; one lamp
  // 1.5 m to starboard. The cube's top west edge (east 199.5 m, 1 m up) shades the
  // seabed west of it out to east = 201.5 - 2 * 4 / 3 = 198.833 m.
  const auto scene = BuildScene(testing::FlatSceneWithBox(kSeabedDepth_m, 200, 200, 1, 1, 1));
  const RigidTransform X_WB = MakeTransform({200, 200, kSeabedDepth_m - 4.0}, Eigen::Quaterniond::Identity());
  const double edge_e = 201.5 - 2.0 * 4.0 / 3.0;
  for (const bool shadows : {true, false}) {
    const v1::CameraSpec spec = OneLampSpec({0.0, 1.5, 0.0}, 1.0, shadows);
    const v1::CameraResult r = RenderFrame(*scene, X_WB, spec);
    const CameraIntrinsics k = MakeCameraParams(spec).intrinsics;
    const double u_edge = k.cx_px + k.fx_px * (edge_e - 200.0) / 4.0;
    const int u0 = static_cast<int>(u_edge);
    double worst = 0.0, contrast = 1e9;
    for (int v = static_cast<int>(k.cy_px) - 10; v <= static_cast<int>(k.cy_px) + 10; ++v) {
      double lit = 0, shade = 0;
      for (int u = u0 - 25; u < u0 - 5; ++u) lit += Green(r, u, v) / 20.0;
      for (int u = u0 + 6; u < u0 + 21; ++u) shade += Green(r, u, v) / 15.0;
      contrast = std::min(contrast, lit - shade);
      const double half = 0.5 * (lit + shade);
      // First crossing of the half level going east, linearly interpolated.
      double crossing = -1e9;
      for (int u = u0 - 25; u < u0 + 21; ++u) {
        const double a = Green(r, u, v), b = Green(r, u + 1, v);
        if (a >= half && b < half) {
          crossing = u + (a - half) / (a - b);
          break;
        }
      }
      worst = std::max(worst, std::abs(crossing - u_edge));
    }
    if (shadows) {
      EXPECT_GT(contrast, 30.0) << "shadow darker than the lit seabed beside it, DN";
      EXPECT_LE(worst, 2.0) << "shadow edge from its predicted column " << u_edge << ", px";
    } else {
      EXPECT_LT(contrast, 10.0) << "without lamp_shadows the lamp lights through the box";
    }
  }
}

}  // namespace
}  // namespace bathyray

namespace bathyray {
namespace {

// Green minus its 9 x 9 box mean: the fine detail of a frame.
std::vector<double> HighPass(const v1::CameraResult& r) {
  const int w = static_cast<int>(r.width_px()), h = static_cast<int>(r.height_px());
  std::vector<double> out(static_cast<size_t>(w) * h, 0.0);
  for (int v = 4; v < h - 4; ++v) {
    for (int u = 4; u < w - 4; ++u) {
      double sum = 0;
      for (int dv = -4; dv <= 4; ++dv) {
        for (int du = -4; du <= 4; ++du) sum += Green(r, u + du, v + dv);
      }
      out[static_cast<size_t>(v) * w + u] = Green(r, u, v) - sum / 81.0;
    }
  }
  return out;
}

v1::CameraSpec SunLitSpec(bool detail) {
  v1::CameraSpec spec = SmallCameraSpec(DownLookingR_BC(), 160, 120);
  spec.set_water_type("I");
  spec.mutable_noise()->set_gain(3.0);
  spec.set_seabed_detail(detail);
  return spec;
}

TEST(CameraSeabedDetailTest, FineDetailIsThereAndStaysPutInTheWorld) {
  const auto scene = BuildScene(testing::FlatScene(kSeabedDepth_m));
  const double altitude = 2.0;
  const RigidTransform a = MakeTransform({200, 200, kSeabedDepth_m - altitude}, Eigen::Quaterniond::Identity());
  const v1::CameraSpec spec = SunLitSpec(true);
  const CameraIntrinsics k = MakeCameraParams(spec).intrinsics;
  // Moved east by exactly 12 pixels' worth of seabed: image x is east.
  constexpr int kShift = 12;
  const RigidTransform b = MakeTransform({200, 200 + kShift * altitude / k.fx_px, kSeabedDepth_m - altitude},
                                         Eigen::Quaterniond::Identity());
  const std::vector<double> ha = HighPass(RenderFrame(*scene, a, spec));
  const std::vector<double> hb = HighPass(RenderFrame(*scene, b, spec));
  const std::vector<double> flat = HighPass(RenderFrame(*scene, a, SunLitSpec(false)));
  double ab = 0, aa = 0, bb = 0, ff = 0;
  for (int v = 10; v < k.height_px - 10; ++v) {
    for (int u = 10; u < k.width_px - 10 - kShift; ++u) {
      const double x = ha[static_cast<size_t>(v) * k.width_px + u + kShift];
      const double y = hb[static_cast<size_t>(v) * k.width_px + u];
      const double f = flat[static_cast<size_t>(v) * k.width_px + u];
      ab += x * y;
      aa += x * x;
      bb += y * y;
      ff += f * f;
    }
  }
  // The detail adds fine contrast the two-octave texture lacks...
  EXPECT_GT(aa, 4.0 * ff);
  // ...and the same seabed point shows the same detail from the moved camera.
  EXPECT_GT(ab / std::sqrt(aa * bb), 0.9);
}

}  // namespace
}  // namespace bathyray
