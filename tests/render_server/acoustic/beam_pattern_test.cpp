#include "render_server/acoustic/beam_pattern.h"

#include <gtest/gtest.h>

#include <numbers>

#include <cmath>

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

BeamPattern Beam(BeamShape shape, double beamwidth_rad, bool side_lobes = false) {
  BeamPattern beam;
  beam.shape = shape;
  beam.beamwidth_rad = beamwidth_rad;
  beam.side_lobes = side_lobes;
  return beam;
}

double Sinc(double x) { return x == 0.0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x); }

TEST(BeamPatternTest, ZeroOnAxisMinus3DbAtHalfBeamwidthAndSymmetric) {
  for (const BeamPattern& beam : {Beam(BeamShape::kGaussian, 1.5 * kDeg), Beam(BeamShape::kSinc, 1.5 * kDeg),
                                  Beam(BeamShape::kSinc, 40.0 * kDeg, true), Beam(BeamShape::kGaussian, 0.6)}) {
    EXPECT_EQ(OneWayBeamGainDb(beam, 0.0), 0.0);
    EXPECT_NEAR(OneWayBeamGainDb(beam, beam.beamwidth_rad / 2), -3.0, 1e-9);
    EXPECT_NEAR(OneWayBeamGainDb(beam, -beam.beamwidth_rad / 2), -3.0, 1e-9);
    for (double theta : {0.1, 0.37, 0.9, 1.6, 2.7}) {
      const double off_axis = theta * beam.beamwidth_rad;
      EXPECT_EQ(OneWayBeamGainDb(beam, off_axis), OneWayBeamGainDb(beam, -off_axis)) << theta;
      EXPECT_LE(OneWayBeamGainDb(beam, off_axis), 0.0) << theta;
    }
  }
}

TEST(BeamPatternTest, GaussianIsQuadraticInDb) {
  const BeamPattern beam = Beam(BeamShape::kGaussian, 2.0 * kDeg);
  // -3 (2 theta / bw)^2: -12 dB at a full beamwidth, -27 at 1.5 beamwidths.
  EXPECT_NEAR(OneWayBeamGainDb(beam, 2.0 * kDeg), -12.0, 1e-9);
  EXPECT_NEAR(OneWayBeamGainDb(beam, 3.0 * kDeg), -27.0, 1e-9);
  // Strictly falling until it reaches the floor at sqrt(200 / 3) / 2 = 4.08 beamwidths.
  double previous = 1.0;
  for (double theta_deg = 0.0; theta_deg < 8.1; theta_deg += 0.1) {
    const double gain = OneWayBeamGainDb(beam, theta_deg * kDeg);
    EXPECT_LT(gain, previous) << theta_deg;
    previous = gain;
  }
  EXPECT_EQ(OneWayBeamGainDb(beam, 8.2 * kDeg), kBeamGainFloorDb);
  EXPECT_EQ(OneWayBeamGainDb(beam, 90.0 * kDeg), kBeamGainFloorDb);
}

// The uniform line array: first null at sinc argument 1, first side lobe at x = 1.4303
// with |sinc| = 0.2172 (-13.26 dB), second at x = 2.4590 (-17.83 dB).
TEST(BeamPatternTest, SincNullAndSideLobes) {
  const double bw = 3.0 * kDeg;
  const double k = 2.0 * kSincMinus3DbArgument / bw;
  const double first_null_rad = 1.0 / k;
  const BeamPattern truncated = Beam(BeamShape::kSinc, bw, false);
  const BeamPattern full = Beam(BeamShape::kSinc, bw, true);

  // The first null lies at 1.13 beamwidths; the pattern falls all the way to it.
  EXPECT_NEAR(first_null_rad / bw, 0.5 / 0.4422433896262681, 1e-12);
  EXPECT_EQ(OneWayBeamGainDb(full, first_null_rad), kBeamGainFloorDb);
  EXPECT_LT(OneWayBeamGainDb(truncated, 0.999 * first_null_rad), -50.0);
  double previous = 1.0;
  for (int i = 0; i < 1000; ++i) {
    const double gain = OneWayBeamGainDb(full, i * first_null_rad / 1000.0);
    EXPECT_LT(gain, previous) << i;
    previous = gain;
  }

  // Beyond the null: the truncated pattern is silent, the full one has side lobes.
  EXPECT_EQ(OneWayBeamGainDb(truncated, 1.01 * first_null_rad), kBeamGainFloorDb);
  EXPECT_EQ(OneWayBeamGainDb(truncated, 1.4303 * first_null_rad), kBeamGainFloorDb);
  double side_lobe_peak_db = -INFINITY;
  double side_lobe_peak_x = 0.0;
  for (int i = 0; i <= 10000; ++i) {
    const double x = 1.0 + i * 1e-4;  // first side lobe: 1 < x < 2
    const double gain = OneWayBeamGainDb(full, x * first_null_rad);
    if (gain > side_lobe_peak_db) {
      side_lobe_peak_db = gain;
      side_lobe_peak_x = x;
    }
  }
  EXPECT_NEAR(side_lobe_peak_db, -13.26, 0.01);
  EXPECT_NEAR(side_lobe_peak_x, 1.4303, 2e-4);
  EXPECT_EQ(OneWayBeamGainDb(full, 2.0 * first_null_rad), kBeamGainFloorDb);
  EXPECT_NEAR(OneWayBeamGainDb(full, 2.4590 * first_null_rad), -17.83, 0.01);

  // Everywhere it is 20 log10 |sinc(k theta)|.
  for (double x : {0.2, 0.7, 1.2, 1.9, 2.3, 3.6}) {
    EXPECT_NEAR(OneWayBeamGainDb(full, x / k), 20.0 * std::log10(std::abs(Sinc(x))), 1e-9) << x;
  }
}

TEST(BeamPatternTest, RayExtentCoversTheBeam) {
  const double bw = 2.0 * kDeg;
  const BeamPattern gaussian = Beam(BeamShape::kGaussian, bw);
  const BeamPattern sinc = Beam(BeamShape::kSinc, bw);
  const BeamPattern sinc_lobes = Beam(BeamShape::kSinc, bw, true);
  // Main lobe down to -20 dB one-way.
  EXPECT_NEAR(OneWayBeamGainDb(gaussian, RayExtentRad(gaussian)), kRayExtentLevelDb, 1e-9);
  EXPECT_NEAR(OneWayBeamGainDb(sinc, RayExtentRad(sinc)), kRayExtentLevelDb, 1e-9);
  EXPECT_GT(RayExtentRad(gaussian), bw / 2);
  EXPECT_GT(RayExtentRad(sinc), bw / 2);
  // With side lobes: out to the third null, past the second side lobe's peak.
  const double k = 2.0 * kSincMinus3DbArgument / bw;
  EXPECT_NEAR(RayExtentRad(sinc_lobes), 3.0 / k, 1e-12);
  EXPECT_GT(RayExtentRad(sinc_lobes), 2.4590 / k);
  // Never past 90 degrees off axis; nothing for a degenerate beam.
  EXPECT_EQ(RayExtentRad(Beam(BeamShape::kSinc, 80.0 * kDeg, true)), std::numbers::pi / 2);
  EXPECT_EQ(RayExtentRad(Beam(BeamShape::kGaussian, 0.0)), 0.0);
}

TEST(BeamPatternTest, TwoWayIsTwiceTheSumOfOneWay) {
  const BeamPattern along = Beam(BeamShape::kGaussian, 1.0 * kDeg);
  const BeamPattern across = Beam(BeamShape::kSinc, 50.0 * kDeg, true);
  EXPECT_EQ(TwoWayBeamGainDb(along, across, 0.0, 0.0), 0.0);
  EXPECT_NEAR(TwoWayBeamGainDb(along, across, 0.5 * kDeg, 0.0), -6.0, 1e-9);
  EXPECT_NEAR(TwoWayBeamGainDb(along, across, 0.5 * kDeg, 25.0 * kDeg), -12.0, 1e-9);
  for (double a : {0.1, 0.7}) {
    for (double c : {3.0, 31.0}) {
      EXPECT_DOUBLE_EQ(TwoWayBeamGainDb(along, across, a * kDeg, c * kDeg),
                       2.0 * (OneWayBeamGainDb(along, a * kDeg) + OneWayBeamGainDb(across, c * kDeg)));
    }
  }
}

TEST(BeamPatternTest, DegenerateBeamwidthIsADelta) {
  const BeamPattern beam = Beam(BeamShape::kSinc, 0.0);
  EXPECT_EQ(OneWayBeamGainDb(beam, 0.0), 0.0);
  EXPECT_EQ(OneWayBeamGainDb(beam, 1e-6), kBeamGainFloorDb);
}

}  // namespace
}  // namespace bathyray
