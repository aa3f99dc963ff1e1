#include "render_server/acoustic/side_scan.h"

#include <gtest/gtest.h>

#include <numbers>

#include <cmath>

#include "proto/proto_conversions.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNoiseDb = 40.0;
const Eigen::Vector3d kVehicleNed(200.0, 200.0, 20.0);

v1::SideScanSpec Spec(double max_range_m, uint32_t samples) {
  v1::SideScanSpec spec;
  spec.mutable_port()->set_depression_angle_rad(20.0 * kDeg);
  spec.mutable_starboard()->set_depression_angle_rad(20.0 * kDeg);
  spec.set_max_range_m(max_range_m);
  spec.set_samples_per_channel(samples);
  spec.mutable_along_track()->set_beamwidth_rad(1.0 * kDeg);
  spec.mutable_across_track()->set_beamwidth_rad(50.0 * kDeg);
  spec.set_rays_per_sample(8);
  v1::SonarSignalSpec* signal = spec.mutable_signal();
  signal->set_frequency_hz(400e3);
  signal->set_source_level_db(210.0);
  signal->set_noise_floor_db(kNoiseDb);
  signal->set_tvg("off");
  signal->set_quantisation_min_db(40.0);
  signal->set_quantisation_max_db(160.0);
  return spec;
}

v1::SideScanResult Ping(const Scene& scene, const v1::SideScanSpec& spec, uint64_t seed = 1,
                        const Eigen::Vector3d& p_ned = kVehicleNed) {
  SideScanScratch scratch;
  v1::SideScanResult result;
  RenderSideScan(scene, MakeTransform(p_ned, Eigen::Quaterniond::Identity()),
                 MakeSideScanParams(spec), seed, 0.0, &scratch, &result);
  return result;
}

int FirstBinAbove(const google::protobuf::RepeatedField<float>& levels, double threshold_db) {
  for (int k = 0; k < levels.size(); ++k) {
    if (levels[k] > threshold_db) return k;
  }
  return -1;
}

class SideScanFlatTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = BuildScene(testing::FlatScene(30.0)); }
  static void TearDownTestSuite() { scene_.reset(); }
  static std::shared_ptr<const Scene> scene_;
};
std::shared_ptr<const Scene> SideScanFlatTest::scene_;

// Altitude h: the first return is at slant range h on both channels, and nothing rises
// above the noise before it.
TEST_F(SideScanFlatTest, FirstReturnAtTheAltitudeOnBothChannels) {
  const v1::SideScanSpec spec = Spec(75.0, 1500);
  const v1::SideScanResult r = Ping(*scene_, spec);
  const double h = 30.0 - kVehicleNed.z();
  ASSERT_EQ(r.port_size(), 1500);
  ASSERT_EQ(r.starboard_size(), 1500);
  for (const auto* levels : {&r.port(), &r.starboard()}) {
    const int first = FirstBinAbove(*levels, kNoiseDb + 15.0);
    ASSERT_GE(first, 0);
    EXPECT_NEAR(first * r.sample_spacing_m(), h, r.sample_spacing_m() + 1e-9);
    // Exponential noise exceeds 10x its mean with probability e^-10 per sample.
    for (int k = 0; k < first; ++k) EXPECT_LT((*levels)[k], kNoiseDb + 10.0) << k;
  }
  EXPECT_EQ(r.port_quantised_size(), 1500);
}

// TVG off: the mean level falls with range as the sonar equation says. The model is
// an independent integral of SL - TL + BS + BP over the flat seabed, bin by bin.
TEST_F(SideScanFlatTest, LevelFallsWithRangeAsTheSonarEquationPredicts) {
  v1::SideScanSpec spec = Spec(75.0, 150);
  spec.set_rays_per_sample(64);  // a Monte Carlo estimate: enough rays for +-1 dB
  const SideScanParams params = MakeSideScanParams(spec);
  const SonarSignal signal = MakeSonarSignal(spec.signal(), kVehicleNed.z());
  const double h = 30.0 - kVehicleNed.z();
  const double bin_m = 0.5;
  std::vector<double> model(150, 0.0);
  // Integrate over the seabed ground plane, starboard: y ground range, x along track.
  const double dx = 0.02, dy = 0.02;
  for (double y = 0.0; y < 75.0; y += dy) {
    for (double x = -3.0; x <= 3.0; x += dx) {
      const double r = std::sqrt(x * x + y * y + h * h);
      const auto bin = static_cast<size_t>(r / bin_m);
      if (bin >= model.size()) continue;
      const double grazing = std::asin(h / r);
      const double chi = std::asin(x / r);
      const double phi = std::atan2(h, y);
      const double level = signal.source_level_db -
                           TwoWayTransmissionLossDb(r, signal.absorption_db_per_m) +
                           BackscatterStrengthDb(SeabedMaterial::kSand, grazing) +
                           10.0 * std::log10(dx * dy) +
                           TwoWayBeamGainDb(params.along_track, params.across_track, chi,
                                            phi - 20.0 * kDeg);
      model[bin] += DbToIntensity(level);
    }
  }
  const v1::SideScanResult r = Ping(*scene_, spec);
  std::vector<double> xs, errors;
  for (size_t k = 0; k < model.size(); ++k) {
    const double range = (k + 0.5) * bin_m;
    if (range < 1.5 * h || range > 70.0) continue;
    const double expected = IntensityToDb(model[k] + DbToIntensity(kNoiseDb));
    EXPECT_NEAR(r.starboard(static_cast<int>(k)), expected, 1.0) << "range " << range;
    xs.push_back(std::log10(range));
    errors.push_back(r.starboard(static_cast<int>(k)) - expected);
  }
  // Slope of the error against log10(range): the rendered fall-off is the model's.
  double n = xs.size(), sx = 0, se = 0, sxx = 0, sxe = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    sx += xs[i]; se += errors[i]; sxx += xs[i] * xs[i]; sxe += xs[i] * errors[i];
  }
  EXPECT_NEAR((n * sxe - sx * se) / (n * sxx - sx * sx), 0.0, 2.0) << "dB per decade";
}

// A symmetric seabed gives statistically equal channels (with speckle); the channels
// use their own rays and random streams.
TEST_F(SideScanFlatTest, SymmetricSeabedGivesEqualChannels) {
  v1::SideScanSpec spec = Spec(75.0, 1500);
  spec.mutable_signal()->set_speckle(true);
  const v1::SideScanResult r = Ping(*scene_, spec, 5);
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int k = 300; k < 1500; ++k) {
    const double d = r.port(k) - r.starboard(k);
    sum += d;
    sum_sq += d * d;
    ++n;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * sd / std::sqrt(n));
  EXPECT_NE(r.port(700), r.starboard(700));  // independent speckle
}

TEST(SideScanObjectTest, AnObjectOnOneSideChangesOnlyThatChannel) {
  const auto flat = BuildScene(testing::FlatScene(30.0));
  const auto with_box = BuildScene(testing::FlatSceneWithBox(30.0, 200.0, 225.0, 20.0, 2.0, 2.0));
  const v1::SideScanSpec spec = Spec(75.0, 1500);
  const v1::SideScanResult a = Ping(*flat, spec, 9);
  const v1::SideScanResult b = Ping(*with_box, spec, 9);
  EXPECT_EQ(a.port().size(), b.port().size());
  for (int k = 0; k < a.port_size(); ++k) ASSERT_EQ(a.port(k), b.port(k)) << k;
  int changed = 0;
  for (int k = 0; k < a.starboard_size(); ++k) changed += a.starboard(k) != b.starboard(k);
  EXPECT_GT(changed, 50);
}

// Shadow of a box of height H at ground range X, altitude h: on the seabed the shadow
// runs from the box's far top edge to ground range X_far h / (h - H).
TEST(SideScanObjectTest, ShadowLengthMatchesTheGeometry) {
  const double h = 10.0, box_h = 2.0, x_far = 16.0;
  const Eigen::Vector3d p_ned(200.0, 200.0, 30.0 - h);
  // Long along track (40 m) so every along-track ray sees it; 2 m across, 14..16 m out.
  const auto scene = BuildScene(testing::FlatSceneWithBox(30.0, 200.0, 215.0, 40.0, 2.0, box_h));
  v1::SideScanSpec spec = Spec(40.0, 800);
  spec.mutable_signal()->set_noise_floor_db(0.0);
  spec.set_ground_truth(true);
  const v1::SideScanResult r = Ping(*scene, spec, 3, p_ned);
  const double bin = r.sample_spacing_m();
  const double r_start = std::hypot(x_far, h - box_h);
  const double x_end = x_far * h / (h - box_h);
  const double r_end = std::hypot(x_end, h);
  // Measure: the dark run (no echo above 30 dB) after the box's echo.
  int k = static_cast<int>(std::hypot(14.0, h) / bin);
  while (k < r.starboard_size() && r.starboard(k) > 30.0) ++k;
  const int dark_start = k;
  while (k < r.starboard_size() && r.starboard(k) <= 30.0) ++k;
  const double shadow_m = (k - dark_start) * bin;
  EXPECT_NEAR(shadow_m, r_end - r_start, 0.05 * (r_end - r_start));
  EXPECT_NEAR(dark_start * bin, r_start, 2 * bin);
  // Ground truth names the box where it echoes and the seabed beyond the shadow.
  const int box_bin = static_cast<int>((r_start - 0.3) / bin);
  EXPECT_EQ(r.truth().starboard(box_bin).object_id(), 1u);
  EXPECT_EQ(r.truth().starboard(k + 5).object_id(), 0u);
  EXPECT_EQ(r.truth().starboard(k + 5).hit_ned_m_size(), 3);
}

TEST_F(SideScanFlatTest, SameSeedSameBytes) {
  v1::SideScanSpec spec = Spec(75.0, 512);
  spec.mutable_signal()->set_speckle(true);
  EXPECT_EQ(Ping(*scene_, spec, 4).SerializeAsString(), Ping(*scene_, spec, 4).SerializeAsString());
  EXPECT_NE(Ping(*scene_, spec, 4).SerializeAsString(), Ping(*scene_, spec, 5).SerializeAsString());
}

}  // namespace
}  // namespace bathyray

namespace bathyray {
namespace {

// A long pulse smears the first return: the leading edge stays at the altitude and the
// level right after it rises by the number of bins the pulse spans (energy adds up).
TEST(SideScanPulseTest, PulseLengthSpreadsEchoesOverCTauOverTwo) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  v1::SideScanSpec spec = Spec(75.0, 1500);
  const v1::SideScanResult short_pulse = Ping(*scene, spec, 2);
  const double c = MakeSonarSignal(spec.signal(), kVehicleNed.z()).sound_speed_mps;
  spec.mutable_signal()->set_pulse_length_s(10 * 2 * 0.05 / c);  // 10 bins of 5 cm
  const v1::SideScanResult long_pulse = Ping(*scene, spec, 2);
  const int first_short = FirstBinAbove(short_pulse.starboard(), kNoiseDb + 15.0);
  const int first_long = FirstBinAbove(long_pulse.starboard(), kNoiseDb + 15.0);
  EXPECT_EQ(first_long, first_short);
  // Far from nadir the seabed echo is smooth, so the summed window is ~10x (10 dB).
  double gain_db = 0.0;
  for (int k = 1000; k < 1100; ++k) gain_db += long_pulse.starboard(k) - short_pulse.starboard(k);
  EXPECT_NEAR(gain_db / 100.0, 10.0, 0.5);
}

}  // namespace
}  // namespace bathyray
