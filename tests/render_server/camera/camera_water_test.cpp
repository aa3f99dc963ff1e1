// The water model in rendered frames against its analytic form (jerlov_water.h): seabed
// brightness against altitude, spectral fall-off, turbidity, lamps' inverse-square law,
// vignetting and the procedural texture.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render_server/camera/jerlov_water.h"
#include "tests/render_server/camera/camera_test_util.h"

namespace bathyray {
namespace {

using testing::ChannelMean;
using testing::DownLookingR_BC;
using testing::RenderFrame;
using testing::SmallCameraSpec;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSeabedDepth_m = 12.0;

class CameraWaterTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { flat_ = BuildScene(testing::FlatScene(kSeabedDepth_m)); }
  static inline std::shared_ptr<const Scene> flat_;

  // A level vehicle at altitude_m above (200, 200) with the camera looking straight down.
  static RigidTransform Above(double altitude_m) {
    return MakeTransform({200.0, 200.0, kSeabedDepth_m - altitude_m}, Eigen::Quaterniond::Identity());
  }

  static v1::CameraSpec DownSpec(const std::string& water, double gain, double contrast) {
    v1::CameraSpec spec = SmallCameraSpec(DownLookingR_BC(), 96, 72);
    spec.set_water_type(water);
    spec.mutable_noise()->set_gain(gain);
    spec.set_texture_contrast(contrast);
    return spec;
  }

  // Mean DN per channel the model predicts for the flat, untextured sand seabed seen
  // straight down from altitude_m: every pixel at its own slant distance.
  static Eigen::Array3d PredictedMeanDn(const v1::CameraSpec& spec, double altitude_m) {
    const CameraParams p = MakeCameraParams(spec);
    const WaterOptics water = JerlovOptics(p.water);
    const Eigen::Array3d albedo = MaterialAlbedo("sand");
    Eigen::Array3d sum = Eigen::Array3d::Zero();
    const CameraIntrinsics& k = p.intrinsics;
    for (int v = 0; v < k.height_px; ++v) {
      for (int u = 0; u < k.width_px; ++u) {
        const Eigen::Vector3d ray((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0);
        const Eigen::Array3d radiance =
            SunLitRadiance(water, p.surface_irradiance, albedo, kSeabedDepth_m, 1.0,
                           altitude_m * ray.norm(), kSeabedDepth_m - altitude_m,
                           1.0 / ray.norm());
        const Eigen::Array3d dn = (255.0 * p.gain * kPi * radiance).min(255.0).round();
        sum += dn;
      }
    }
    return sum / (k.width_px * k.height_px);
  }

  static Eigen::Array3d RenderedMeanDn(const v1::CameraResult& r) {
    return {ChannelMean(r, 0), ChannelMean(r, 1), ChannelMean(r, 2)};
  }
};

TEST_F(CameraWaterTest, SeabedBrightnessFallsWithAltitudeAsTheModelPredicts) {
  for (const char* water : {"I", "IB", "III", "3C"}) {
    const v1::CameraSpec spec = DownSpec(water, 2.0, 0.0);
    for (double altitude : {1.0, 3.0, 6.0, 10.0}) {
      const Eigen::Array3d predicted = PredictedMeanDn(spec, altitude);
      const Eigen::Array3d rendered = RenderedMeanDn(RenderFrame(*flat_, Above(altitude), spec));
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(rendered[ch], predicted[ch], 0.05 * predicted[ch] + 1.0)
            << water << " altitude " << altitude << " channel " << ch;
      }
    }
  }
}

TEST_F(CameraWaterTest, RedFallsFasterThanBlueInJerlovI) {
  const v1::CameraSpec spec = DownSpec("I", 2.0, 0.0);
  const Eigen::Array3d near = RenderedMeanDn(RenderFrame(*flat_, Above(1.0), spec));
  const Eigen::Array3d far = RenderedMeanDn(RenderFrame(*flat_, Above(10.0), spec));
  ASSERT_GT(near[0], 10.0);
  ASSERT_GT(near[2], 20.0);
  const double red_ratio = far[0] / near[0], blue_ratio = far[2] / near[2];
  EXPECT_LT(red_ratio, blue_ratio);
  EXPECT_LT(red_ratio, 0.8 * blue_ratio);
}

// Mean luminance and contrast (standard deviation over mean of green) of the textured seabed.
std::pair<double, double> LuminanceAndContrast(const v1::CameraResult& r) {
  const size_t n = r.image().size() / 3;
  double sum = 0, sum2 = 0, luminance = 0;
  for (size_t i = 0; i < n; ++i) {
    const double g = static_cast<uint8_t>(r.image()[3 * i + 1]);
    sum += g;
    sum2 += g * g;
    for (int ch = 0; ch < 3; ++ch) luminance += static_cast<uint8_t>(r.image()[3 * i + ch]);
  }
  const double mean = sum / static_cast<double>(n);
  const double stddev = std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
  return {luminance / (3.0 * static_cast<double>(n)), stddev / mean};
}

TEST_F(CameraWaterTest, TurbidTypesAreDarkerAndFlatter) {
  double last_luminance = 1e9, last_contrast = 1e9;
  for (const char* water : {"I", "IB", "III", "3C"}) {
    const v1::CameraSpec spec = DownSpec(water, 2.0, 0.3);
    const auto [luminance, contrast] = LuminanceAndContrast(RenderFrame(*flat_, Above(3.0), spec));
    EXPECT_LT(luminance, last_luminance) << water;
    EXPECT_LT(contrast, last_contrast) << water;
    last_luminance = luminance;
    last_contrast = contrast;
  }
  // The most turbid coastal water is darker still.
  for (const char* water : {"5C", "9C"}) {
    const auto [luminance, contrast] =
        LuminanceAndContrast(RenderFrame(*flat_, Above(3.0), DownSpec(water, 2.0, 0.3)));
    EXPECT_LT(luminance, last_luminance) << water;
    last_luminance = luminance;
  }
}

TEST_F(CameraWaterTest, FlatSeabedIsNotAFlatColour) {
  const auto [mean_flat, contrast_flat] =
      LuminanceAndContrast(RenderFrame(*flat_, Above(3.0), DownSpec("I", 2.0, 0.0)));
  const auto [mean_textured, contrast_textured] =
      LuminanceAndContrast(RenderFrame(*flat_, Above(3.0), DownSpec("I", 2.0, 0.3)));
  EXPECT_GT(contrast_textured, 3.0 * contrast_flat + 0.03);
  // The texture modulates albedo about its mean: the mean brightness stays put.
  EXPECT_NEAR(mean_textured, mean_flat, 0.08 * mean_flat);
}

TEST_F(CameraWaterTest, LampFollowsInverseSquareLawAndPathAttenuation) {
  v1::CameraSpec spec = DownSpec("I", 1.5, 0.0);
  spec.set_surface_irradiance(0.0);  // night: the lamp is the only light
  v1::CameraLamp* lamp = spec.add_lamps();
  constexpr double kOffset_m = 0.5;  // to starboard of the camera, pointing down
  lamp->mutable_position_body_m()->set_y(kOffset_m);
  lamp->mutable_direction_body()->set_z(1.0);
  lamp->set_cone_half_angle_rad(1.0);
  lamp->set_intensity(1.0);
  const WaterOptics w = JerlovOptics(JerlovWater::kI);
  const Eigen::Array3d c = w.beam_attenuation_per_m();
  const Eigen::Array3d albedo = MaterialAlbedo("sand");
  for (double h : {1.0, 2.0, 4.0}) {
    // Lamp light scattered back along the optical axis (fine midpoint quadrature; the
    // lamp's axis is 0.5 m away, so the integrand is smooth).
    Eigen::Array3d veil = Eigen::Array3d::Zero();
    constexpr int kSteps = 4000;
    for (int s = 0; s < kSteps; ++s) {
      const double t = (s + 0.5) * h / kSteps;
      const double r2 = kOffset_m * kOffset_m + t * t;
      veil += 1.0 / r2 * (-c * (std::sqrt(r2) + t)).exp() * (h / kSteps);
    }
    veil *= w.scattering_per_m * kLampVeilPhasePerSr;
    const v1::CameraResult r = RenderFrame(*flat_, Above(h), spec);
    // The 4 x 4 pixels about the optical axis (cx, cy = 47.5, 35.5).
    Eigen::Array3d centre = Eigen::Array3d::Zero();
    for (int v = 34; v < 38; ++v) {
      for (int u = 46; u < 50; ++u) {
        for (int ch = 0; ch < 3; ++ch) centre[ch] += static_cast<uint8_t>(r.image()[3 * (v * 96 + u) + ch]);
      }
    }
    centre /= 16.0;
    // E = I cos / r^2 exp(-c r) with r the lamp-to-seabed distance, cos = h / r;
    // L = rho / pi E exp(-c h) + veil, DN = 255 gain pi L.
    const double lamp_range_m = std::hypot(h, kOffset_m);
    const Eigen::Array3d e =
        (h / lamp_range_m) / (lamp_range_m * lamp_range_m) * (-c * lamp_range_m).exp();
    const Eigen::Array3d predicted =
        255.0 * 1.5 * (albedo * e * (-c * h).exp() + kPi * veil);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(centre[ch], predicted[ch], 0.05 * predicted[ch] + 0.6) << "h " << h << " ch " << ch;
    }
  }
}

TEST_F(CameraWaterTest, IdenticalLampsAddUp) {
  // Lamp counts compile their own shader variants on first use; each count must light.
  v1::CameraSpec spec = DownSpec("I", 1.0, 0.0);
  spec.set_surface_irradiance(0.0);
  double last = 0.0;
  for (int lamps = 1; lamps <= 4; ++lamps) {
    spec.clear_lamps();
    for (int i = 0; i < lamps; ++i) {
      v1::CameraLamp* lamp = spec.add_lamps();
      lamp->mutable_position_body_m()->set_y(0.5);
      lamp->mutable_direction_body()->set_z(1.0);
      lamp->set_cone_half_angle_rad(1.0);
      lamp->set_intensity(1.0);
    }
    const double green = ChannelMean(RenderFrame(*flat_, Above(2.0), spec), 1);
    if (lamps == 1) {
      ASSERT_GT(green, 10.0);
      ASSERT_LT(green, 60.0);
      last = green;
    } else {
      EXPECT_NEAR(green / lamps, last, 0.03 * last + 0.5) << lamps << " lamps";
    }
  }
}

TEST_F(CameraWaterTest, VignettingFollowsCosFourth) {
  v1::CameraSpec plain = DownSpec("I", 3.0, 0.0);
  v1::CameraSpec vignetted = plain;
  vignetted.mutable_noise()->set_vignetting(true);
  const v1::CameraResult a = RenderFrame(*flat_, Above(2.0), plain);
  const v1::CameraResult b = RenderFrame(*flat_, Above(2.0), vignetted);
  const CameraIntrinsics k = MakeCameraParams(plain).intrinsics;
  // Corner pixel (0, 0): cos theta = 1 / |ray|.
  const Eigen::Vector3d ray((0 - k.cx_px) / k.fx_px, (0 - k.cy_px) / k.fy_px, 1.0);
  const double cos4 = std::pow(1.0 / ray.norm(), 4);
  const double ratio = static_cast<double>(static_cast<uint8_t>(b.image()[1])) /
                       static_cast<uint8_t>(a.image()[1]);
  ASSERT_GT(static_cast<uint8_t>(a.image()[1]), 100);
  EXPECT_NEAR(ratio, cos4, 0.02);
  // The centre is untouched (within rounding).
  const size_t centre = 3 * (36 * 96 + 48) + 1;
  EXPECT_NEAR(static_cast<uint8_t>(b.image()[centre]), static_cast<uint8_t>(a.image()[centre]), 1.0);
}

TEST(JerlovWaterTest, ParsesEveryTypeAndRejectsOthers) {
  for (const char* name : {"I", "IA", "IB", "II", "III", "1C", "3C", "5C", "7C", "9C", "ib", ""}) {
    EXPECT_TRUE(ParseJerlovWater(name).has_value()) << name;
  }
  EXPECT_FALSE(ParseJerlovWater("IV").has_value());
  EXPECT_FALSE(ParseJerlovWater("2C").has_value());
  EXPECT_EQ(*ParseJerlovWater(""), JerlovWater::kIB);
}

TEST(JerlovWaterTest, CoefficientsAreConsistentWithKd) {
  for (int t = 0; t <= static_cast<int>(JerlovWater::k9C); ++t) {
    const WaterOptics w = JerlovOptics(static_cast<JerlovWater>(t));
    for (int ch = 0; ch < 3; ++ch) {
      // Gordon: Kd = 1.0395 (a + 0.019 b), unless pure water absorption wins.
      const double kd = 1.0395 * (w.absorption_per_m[ch] + 0.019 * w.scattering_per_m[ch]);
      EXPECT_GE(kd, w.diffuse_attenuation_per_m[ch] - 1e-12) << t << " " << ch;
      EXPECT_GT(w.beam_attenuation_per_m()[ch], w.diffuse_attenuation_per_m[ch] * 0.9);
    }
  }
  // Clear ocean water is bluest: red attenuates most.
  const WaterOptics clear = JerlovOptics(JerlovWater::kI);
  EXPECT_GT(clear.beam_attenuation_per_m()[0], 5.0 * clear.beam_attenuation_per_m()[2]);
}

}  // namespace
}  // namespace bathyray
