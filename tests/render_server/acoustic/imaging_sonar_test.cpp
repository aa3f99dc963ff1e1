#include "render_server/acoustic/imaging_sonar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "proto/proto_conversions.h"
#include "render_server/acoustic/beam_pattern.h"
#include "render_server/acoustic/beam_sampler.h"
#include "render_server/acoustic/sonar_equation.h"
#include "render_server/acoustic/sonar_signal.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A head tilted down by depression_rad: 64 beams over 90 deg, 1 deg x 20 deg Gaussian
// beams, 50 m in 0.1 m bins, no speckle, noise 0 dB, no TVG.
v1::ImagingSonarSpec ForwardLooking(double depression_rad, bool truth = true) {
  v1::ImagingSonarSpec spec;
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -depression_rad, 0.0});
  spec.set_beam_count(64);
  spec.set_horizontal_aperture_rad(90.0 * kDeg);
  spec.mutable_horizontal()->set_beamwidth_rad(1.0 * kDeg);
  spec.mutable_vertical()->set_beamwidth_rad(20.0 * kDeg);
  spec.set_elevation_rays(64);
  spec.set_max_range_m(50.0);
  spec.set_range_resolution_m(0.1);
  spec.mutable_signal()->set_frequency_hz(900e3);
  spec.mutable_signal()->set_source_level_db(200.0);
  spec.mutable_signal()->set_noise_floor_db(0.0);
  spec.set_truth(truth);
  return spec;
}

v1::ImagingSonarResult Frame(const Scene& scene, const v1::ImagingSonarSpec& spec,
                             const Eigen::Vector3d& p_ned, uint64_t seed = 1) {
  ImagingScratch scratch;
  v1::ImagingSonarResult result;
  RenderImagingSonar(scene, MakeTransform(p_ned, Eigen::Quaterniond::Identity()),
                     MakeImagingSonarParams(spec), seed, 0.0, &scratch, &result);
  return result;
}

float Cell(const v1::ImagingSonarResult& r, int beam, int bin) {
  return r.image_db(beam * static_cast<int>(r.bin_count()) + bin);
}

// The first bin of a beam above the threshold, or -1.
int FirstBinAbove(const v1::ImagingSonarResult& r, int beam, double threshold_db) {
  for (int k = 0; k < static_cast<int>(r.bin_count()); ++k) {
    if (Cell(r, beam, k) > threshold_db) return k;
  }
  return -1;
}

// Flat seabed, altitude h: every bearing's first return is at h / sin(depression of its
// steepest ray), within a bin. The steepest ray of bearing psi is at elevation E (the
// vertical pattern's ray extent) in S; with the head pitched down by d its down
// component is sin(d) cos(E) cos(psi) + cos(d) sin(E).
TEST(ImagingSonarTest, FlatSeabedFirstReturnPerBearingIsAltitudeOverSinDepression) {
  const double depth_m = 30.0, altitude_m = 10.0, d = 20.0 * kDeg;
  const auto scene = BuildScene(testing::FlatScene(depth_m));
  const v1::ImagingSonarSpec spec = ForwardLooking(d);
  const v1::ImagingSonarResult r = Frame(*scene, spec, {200.0, 200.0, depth_m - altitude_m});
  ASSERT_EQ(r.bearings_rad_size(), 64);
  ASSERT_EQ(r.bin_count(), 500u);
  ASSERT_EQ(r.image_db_size(), 64 * 500);
  EXPECT_NEAR(r.bearings_rad(0), -45.0 * kDeg, 1e-12);
  EXPECT_NEAR(r.bearings_rad(63), 45.0 * kDeg, 1e-12);
  const double e = RayExtentRad(MakeBeamPattern(spec.vertical()));
  for (int b = 0; b < 64; ++b) {
    const double psi = r.bearings_rad(b);
    const double sin_depression = std::sin(d) * std::cos(e) * std::cos(psi) + std::cos(d) * std::sin(e);
    const double expected_m = altitude_m / sin_depression;
    const int first = FirstBinAbove(r, b, 30.0);
    ASSERT_GE(first, 0) << "beam " << b;
    EXPECT_NEAR((first + 0.5) * r.bin_size_m(), expected_m, r.bin_size_m()) << "beam " << b;
    // Nothing before it but noise.
    EXPECT_LT(Cell(r, b, first / 2), 30.0f);
    // And the seabed fills the image behind it without holes (every bin has echo).
    for (int k = first; k < first + 40; ++k) EXPECT_GT(Cell(r, b, k), 30.0f) << b << " " << k;
  }
}

// A box at a known range and bearing appears in the cells of that bearing and range,
// and its truth says which object it is.
TEST(ImagingSonarTest, BoxAppearsInTheCellOfItsRangeAndBearing) {
  const double depth_m = 30.0, altitude_m = 5.0;
  const Eigen::Vector3d p_ned(200.0, 200.0, depth_m - altitude_m);
  const double bearing = 20.0 * kDeg, horizontal_m = 20.0;
  const auto scene = BuildScene(testing::FlatSceneWithBox(
      depth_m, p_ned.x() + horizontal_m * std::cos(bearing), p_ned.y() + horizontal_m * std::sin(bearing),
      1.0, 1.0, 2.0));
  const v1::ImagingSonarResult r = Frame(*scene, ForwardLooking(15.0 * kDeg), p_ned);
  const int bins = static_cast<int>(r.bin_count());
  const double beam_step = r.bearings_rad(1) - r.bearings_rad(0);
  int box_cells = 0;
  double box_db = 0.0, mirror_db = 0.0;
  for (int b = 0; b < 64; ++b) {
    for (int k = 0; k < bins; ++k) {
      if (r.truth().object_id(b * bins + k) != 1u) continue;
      ++box_cells;
      // The box spans +-1.5 deg about its bearing (a 1 m box, corners at 20.7 m).
      EXPECT_NEAR(r.bearings_rad(b), bearing, 1.5 * kDeg + beam_step) << b;
      const double range_m = (k + 0.5) * r.bin_size_m();
      EXPECT_GT(range_m, std::hypot(horizontal_m - 0.71, altitude_m - 2.0) - 0.2);
      EXPECT_LT(range_m, std::hypot(horizontal_m + 0.71, altitude_m) + 0.2);
      box_db += Cell(r, b, k);
      mirror_db += Cell(r, 63 - b, k);
    }
  }
  ASSERT_GT(box_cells, 3);
  // Its near face gathers a 6 deg slice of the vertical aperture into a few bins:
  // brighter than the seabed at the same range on the mirrored bearing.
  EXPECT_GT(box_db / box_cells, mirror_db / box_cells + 6.0);
}

// Elevation ambiguity: an object in mid-water at the same slant range as a seabed patch
// in the same beam lands in the same cell; the truth gives the object and an elevation
// pulled from the seabed's towards the object's.
TEST(ImagingSonarTest, ObjectAboveTheSeabedSharesTheCellOfTheSeabedAtItsRange) {
  const double depth_m = 30.0, altitude_m = 5.0, d = 15.0 * kDeg;
  const Eigen::Vector3d p_ned(200.0, 200.0, depth_m - altitude_m);
  const double near_face_m = 14.75;
  v1::SceneDescription with_box = testing::FlatSceneWithBox(depth_m, p_ned.x() + near_face_m + 0.25,
                                                           p_ned.y(), 0.5, 0.5, 0.5);
  // Float the box at the sensor's depth (its base 0.25 m below, top 0.25 m above).
  *with_box.mutable_objects(0)->mutable_pose_ned() =
      MakePoseProto({p_ned.x() + near_face_m + 0.25, p_ned.y(), p_ned.z() + 0.25}, RollPitchYaw{});
  const auto seabed = BuildScene(testing::FlatScene(depth_m));
  const auto boxed = BuildScene(with_box);
  v1::ImagingSonarSpec spec = ForwardLooking(d);
  spec.set_beam_count(63);  // a centre beam at bearing 0
  const v1::ImagingSonarResult plain = Frame(*seabed, spec, p_ned);
  const v1::ImagingSonarResult ambiguous = Frame(*boxed, spec, p_ned);
  const int bins = static_cast<int>(plain.bin_count());
  const int beam = 31;
  ASSERT_NEAR(plain.bearings_rad(beam), 0.0, 1e-12);
  const int cell = beam * bins + static_cast<int>(near_face_m / plain.bin_size_m());
  // Seabed alone: an echo in that cell, from below (S elevation asin(h / r) - d).
  const double seabed_elevation = std::asin(altitude_m / near_face_m) - d;
  ASSERT_GT(plain.image_db(cell), 30.0f);
  EXPECT_EQ(plain.truth().object_id(cell), 0u);
  EXPECT_NEAR(plain.truth().elevation_rad(cell), seabed_elevation, 1.0 * kDeg);
  // With the box: the same cell, stronger, the box's id, and an elevation between the
  // seabed's and the box's (-d: it is level with the sensor).
  EXPECT_GT(ambiguous.image_db(cell), plain.image_db(cell) + 3.0f);
  EXPECT_EQ(ambiguous.truth().object_id(cell), 1u);
  EXPECT_LT(ambiguous.truth().elevation_rad(cell), seabed_elevation - 2.0 * kDeg);
  EXPECT_GT(ambiguous.truth().elevation_rad(cell), -d - 2.0 * kDeg);
  // The box is in no other beam far from bearing 0.
  for (int k = 0; k < bins; ++k) EXPECT_NE(ambiguous.truth().object_id(10 * bins + k), 1u);
}

// Levels on a flat seabed follow the sonar equation: in the centre beam, bin k at slant r
// holds EL = SL - TL(r) + BS(g) + 10 log A + G_v(theta), where the bin's echo comes from
// the seabed strip its range spans: solid angle W_h cos(theta) |dtheta/dr| dr (W_h the
// horizontal pattern's integral), A = r^2 dOmega / sin g, g = asin(h / r), theta = g - d.
TEST(ImagingSonarTest, FlatSeabedLevelsFollowTheSonarEquation) {
  const double depth_m = 30.0, altitude_m = 10.0, d = 20.0 * kDeg;
  const auto scene = BuildScene(testing::FlatScene(depth_m));
  v1::ImagingSonarSpec spec = ForwardLooking(d, false);
  spec.set_beam_count(63);
  spec.set_elevation_rays(256);
  const Eigen::Vector3d p(200.0, 200.0, depth_m - altitude_m);
  const v1::ImagingSonarResult r = Frame(*scene, spec, p);
  const SonarSignal signal = MakeSonarSignal(spec.signal(), p.z());
  const BeamPattern vertical = MakeBeamPattern(spec.vertical());
  const double w_h = BeamSampler(MakeBeamPattern(spec.horizontal())).integral_rad();
  const double bin = r.bin_size_m();
  int checked = 0;
  for (double range_m = 16.0; range_m < 40.0; range_m += 3.0) {
    const int k = static_cast<int>(range_m / bin);
    const double rc = (k + 0.5) * bin;
    const double g = std::asin(altitude_m / rc);
    const double theta = g - d;
    const double dtheta_dr = altitude_m / (rc * rc * std::cos(g));
    const double omega_sr = w_h * std::cos(theta) * dtheta_dr * bin;
    const double expected_db =
        EchoLevelDb(signal.source_level_db, TwoWayTransmissionLossDb(rc, signal.absorption_db_per_m),
                    BackscatterStrengthDb(SeabedMaterial::kSand, g), rc * rc * omega_sr / std::sin(g),
                    2.0 * OneWayBeamGainDb(vertical, theta));
    EXPECT_NEAR(Cell(r, 31, k), expected_db, 0.5) << "range " << rc;
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

// The same request gives the same bytes; another seed other speckle.
TEST(ImagingSonarTest, SeededAndDeterministic) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  v1::ImagingSonarSpec spec = ForwardLooking(20.0 * kDeg, false);
  spec.mutable_signal()->set_speckle(true);
  spec.set_azimuth_rays(3);
  const Eigen::Vector3d p(200.0, 200.0, 20.0);
  const v1::ImagingSonarResult a = Frame(*scene, spec, p, 7), b = Frame(*scene, spec, p, 7),
                               c = Frame(*scene, spec, p, 8);
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  EXPECT_NE(a.SerializeAsString(), c.SerializeAsString());
  EXPECT_EQ(a.truth().object_id_size(), 0);
  EXPECT_EQ(a.rays_traced(), 64u * 3u * 65u);
}

// gain_db adds to every level.
TEST(ImagingSonarTest, GainAddsToEveryLevel) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  v1::ImagingSonarSpec spec = ForwardLooking(20.0 * kDeg, false);
  const v1::ImagingSonarResult plain = Frame(*scene, spec, {200.0, 200.0, 20.0});
  spec.set_gain_db(12.5);
  const v1::ImagingSonarResult gained = Frame(*scene, spec, {200.0, 200.0, 20.0});
  ASSERT_EQ(plain.image_db_size(), gained.image_db_size());
  for (int i = 0; i < plain.image_db_size(); i += 97) {
    EXPECT_NEAR(gained.image_db(i), plain.image_db(i) + 12.5f, 1e-3) << i;
  }
}

}  // namespace
}  // namespace bathyray
