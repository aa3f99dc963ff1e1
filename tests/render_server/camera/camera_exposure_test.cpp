// The physical exposure model (sensor_exposure.h): auto-exposure keeps frames of a lamp-lit
// seabed between 20 % and 60 % of full scale with < 1 % clipped pixels over altitudes
// 1-8 m and every oceanic and the clearer coastal Jerlov types, day and night; manual
// exposure follows the signal chain; determinism; the old linear path is untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render_server/camera/sensor_exposure.h"
#include "tests/render_server/camera/camera_test_util.h"

namespace bathyray {
namespace {

using testing::DownLookingR_BC;
using testing::RenderFrame;
using testing::SmallCameraSpec;

constexpr double kSeabedDepth_m = 30.0;

class CameraExposureTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { flat_ = BuildScene(testing::FlatScene(kSeabedDepth_m)); }
  static inline std::shared_ptr<const Scene> flat_;

  static RigidTransform Above(double altitude_m) {
    return MakeTransform({200.0, 200.0, kSeabedDepth_m - altitude_m}, Eigen::Quaterniond::Identity());
  }

  // The default camera's two lamps (0.3 m to port and starboard, pointing down).
  static v1::CameraSpec LampSpec(const std::string& water, double surface_irradiance) {
    v1::CameraSpec spec = SmallCameraSpec(DownLookingR_BC(), 128, 96);
    spec.set_horizontal_fov_deg(70.0);
    spec.set_water_type(water);
    spec.set_surface_irradiance(surface_irradiance);
    for (double y : {-0.3, 0.3}) {
      v1::CameraLamp* lamp = spec.add_lamps();
      lamp->mutable_position_body_m()->set_y(y);
      lamp->mutable_direction_body()->set_z(1.0);
      lamp->set_cone_half_angle_rad(0.6);
      lamp->set_intensity(20.0);
    }
    spec.mutable_exposure()->set_mode(v1::EXPOSURE_MODE_AUTO);
    return spec;
  }

  struct Frame {
    double mean = 0.0;     // fraction of full scale, over pixels and channels
    double clipped = 0.0;  // fraction of pixels with a channel at 255
  };
  static Frame Measure(const v1::CameraResult& r) {
    const std::string& image = r.image();
    const size_t pixels = image.size() / 3;
    double sum = 0.0;
    size_t clipped = 0;
    for (size_t i = 0; i < pixels; ++i) {
      bool clip = false;
      for (size_t ch = 0; ch < 3; ++ch) {
        const uint8_t v = static_cast<uint8_t>(image[3 * i + ch]);
        sum += v;
        clip = clip || v == 255;
      }
      clipped += clip ? 1 : 0;
    }
    return {sum / (255.0 * 3.0 * static_cast<double>(pixels)),
            static_cast<double>(clipped) / static_cast<double>(pixels)};
  }
};

// The goal. The current shading has no specular term, so every clipped pixel counts.
TEST_F(CameraExposureTest, AutoExposureKeepsLampLitFramesWithinRangeOverAltitudeAndWater) {
  for (const char* water : {"I", "IA", "IB", "II", "III", "1C", "3C"}) {
    for (const double sun : {0.0, 1.0}) {
      const v1::CameraSpec spec = LampSpec(water, sun);
      for (const double altitude : {1.0, 2.0, 3.0, 4.0, 6.0, 8.0}) {
        const v1::CameraResult r = RenderFrame(*flat_, Above(altitude), spec, 7);
        const Frame f = Measure(r);
        EXPECT_GE(f.mean, 0.20) << water << " sun " << sun << " altitude " << altitude;
        EXPECT_LE(f.mean, 0.60) << water << " sun " << sun << " altitude " << altitude;
        EXPECT_LT(f.clipped, 0.01) << water << " sun " << sun << " altitude " << altitude;
        // The result reports what the image shows.
        EXPECT_NEAR(r.exposure().mean(), f.mean, 1e-9);
        EXPECT_NEAR(r.exposure().clipped_fraction(), f.clipped, 1e-9);
        EXPECT_GT(r.exposure().exposure_time_s(), 0.0);
        EXPECT_GE(r.exposure().gain(), 1.0);
      }
    }
  }
}

TEST_F(CameraExposureTest, ABrightBoxCloseUnderTheLampsIsNotClippedAway) {
  // The saturated white square: a 1.5 m box, its top 1 m below the lamps, seen
  // over a darker seabed 2.5 m down; the clip limit, not the mean, sets the exposure.
  const auto scene = BuildScene(testing::FlatSceneWithBox(kSeabedDepth_m, 200, 200, 1.5, 1.5, 1.5));
  for (const char* water : {"I", "IB", "3C"}) {
    const v1::CameraResult r = RenderFrame(*scene, Above(2.5), LampSpec(water, 1.0));
    const Frame f = Measure(r);
    EXPECT_GE(f.mean, 0.20) << water;
    EXPECT_LE(f.mean, 0.60) << water;
    EXPECT_LT(f.clipped, 0.01) << water;
  }
}

TEST_F(CameraExposureTest, WithoutAutoExposureTheSameFramesAreBlackOrClipped) {
  // The check above can fail: the linear model at gain 1 is far outside the range.
  v1::CameraSpec spec = LampSpec("IB", 0.0);
  spec.clear_exposure();
  const Frame near = Measure(RenderFrame(*flat_, Above(1.0), spec));
  const Frame far = Measure(RenderFrame(*flat_, Above(8.0), spec));
  EXPECT_TRUE(near.clipped > 0.01 || near.mean > 0.6);
  EXPECT_LT(far.mean, 0.2);
}

TEST_F(CameraExposureTest, AutoExposureLengthensTimeThenRaisesGainWithAltitude) {
  const v1::CameraSpec spec = LampSpec("II", 0.0);
  const v1::CameraResult near = RenderFrame(*flat_, Above(1.0), spec);
  const v1::CameraResult far = RenderFrame(*flat_, Above(8.0), spec);
  const double near_s = near.exposure().exposure_time_s() * near.exposure().gain();
  const double far_s = far.exposure().exposure_time_s() * far.exposure().gain();
  EXPECT_GT(far_s, 2.0 * near_s);
  EXPECT_LE(far.exposure().exposure_time_s(), 0.02);
}

TEST_F(CameraExposureTest, ManualExposureFollowsTheSignalChain) {
  // Night, no lamps, only a sunlit seabed 30 m down: x = pi L from the frame itself at
  // two exposure times; twice the time gives about 2^(1/2.2) the encoded value.
  v1::CameraSpec spec = LampSpec("I", 1.0);
  spec.clear_lamps();
  v1::CameraExposure* e = spec.mutable_exposure();
  e->set_mode(v1::EXPOSURE_MODE_MANUAL);
  e->set_read_noise_e(0.0);
  e->set_exposure_time_s(0.002);
  const double a = Measure(RenderFrame(*flat_, Above(2.0), spec)).mean;
  e->set_exposure_time_s(0.004);
  const double b = Measure(RenderFrame(*flat_, Above(2.0), spec)).mean;
  ASSERT_GT(a, 0.05);
  ASSERT_LT(b, 0.9);
  EXPECT_NEAR(b / a, std::pow(2.0, 1.0 / 2.2), 0.03);
  // Gain 2 at 0.002 s is the same signal as 0.004 s at gain 1 (noise aside).
  e->set_exposure_time_s(0.002);
  e->set_gain(2.0);
  EXPECT_NEAR(Measure(RenderFrame(*flat_, Above(2.0), spec)).mean, b, 0.01);
}

TEST_F(CameraExposureTest, ShotAndReadNoiseGrowAsTheLightFalls) {
  // A uniform linear frame exposed directly: the encoded standard deviation of a dim
  // frame at high gain is larger than that of a bright frame at unit gain.
  ExposureParams p;
  p.enabled = true;
  p.automatic = false;
  p.gamma = 1.0;
  auto stddev = [&](float x, double gain) {
    std::vector<float> linear(3 * 4096, x);
    std::vector<uint8_t> rgb(linear.size());
    ExposureScratch scratch;
    ExposeFrame(linear, p, {0.005, gain}, 3, rgb, &scratch);
    double sum = 0, sum2 = 0;
    for (uint8_t v : rgb) {
      sum += v;
      sum2 += double(v) * v;
    }
    const double n = static_cast<double>(rgb.size());
    return std::sqrt(sum2 / n - (sum / n) * (sum / n));
  };
  // Signal per unit x at 5 ms, gain 1: 5e-3 * 2e7 / (4 * 2.8^2 * 1e4) = 0.319.
  EXPECT_NEAR(SignalPerUnitRadiance(p, {0.005, 1.0}), 0.005 * 2e7 / (4 * 2.8 * 2.8 * 1e4), 1e-12);
  const double bright = stddev(1.5f, 1.0);   // ~4800 e: sigma 69 e = 1.8 DN
  const double dim = stddev(0.015f, 32.0);   // ~48 e: sigma ~7.6 e * 32 / 1e4 * 255 = 6 DN
  EXPECT_NEAR(bright, 255.0 * std::sqrt(4785.0 + 9.0) / 1e4, 0.4);
  EXPECT_NEAR(dim, 255.0 * 32.0 * std::sqrt(47.85 + 9.0) / 1e4, 0.8);
}

TEST_F(CameraExposureTest, SameSeedSameBytesOtherSeedOtherNoise) {
  const v1::CameraSpec spec = LampSpec("IB", 1.0);
  const v1::CameraResult a = RenderFrame(*flat_, Above(3.0), spec, 11);
  const v1::CameraResult b = RenderFrame(*flat_, Above(3.0), spec, 11);
  const v1::CameraResult c = RenderFrame(*flat_, Above(3.0), spec, 12);
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  EXPECT_NE(a.image(), c.image());
}

TEST_F(CameraExposureTest, WorksWithLensDistortion) {
  v1::CameraSpec spec = LampSpec("IB", 0.0);
  spec.mutable_distortion()->set_k1(-0.2);
  const Frame f = Measure(RenderFrame(*flat_, Above(3.0), spec));
  EXPECT_GE(f.mean, 0.2);
  EXPECT_LE(f.mean, 0.6);
}

}  // namespace
}  // namespace bathyray
