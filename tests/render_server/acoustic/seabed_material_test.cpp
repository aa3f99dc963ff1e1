#include "proto/seabed_material.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bathyray {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr SeabedMaterial kAll[] = {SeabedMaterial::kMud, SeabedMaterial::kSand, SeabedMaterial::kGravel,
                                   SeabedMaterial::kRock, SeabedMaterial::kObject};

TEST(SeabedMaterialTest, ParsesNamesInAnyCaseAndRoundTrips) {
  for (SeabedMaterial material : kAll) {
    EXPECT_EQ(ParseSeabedMaterial(MaterialName(material)), material) << MaterialName(material);
  }
  EXPECT_EQ(ParseSeabedMaterial("GRAVEL"), SeabedMaterial::kGravel);
  EXPECT_EQ(ParseSeabedMaterial("Mud"), SeabedMaterial::kMud);
  EXPECT_EQ(MaterialName(SeabedMaterial::kObject), "object");
}

TEST(SeabedMaterialTest, EmptyIsSandAndUnknownIsRejected) {
  EXPECT_EQ(ParseSeabedMaterial(""), SeabedMaterial::kSand);
  EXPECT_FALSE(ParseSeabedMaterial("clay").has_value());
  EXPECT_FALSE(ParseSeabedMaterial(" sand").has_value());
  EXPECT_FALSE(ParseSeabedMaterial("sands").has_value());
}

TEST(SeabedMaterialTest, LambertOrderingAndValues) {
  EXPECT_LT(LambertCoefficientDb(SeabedMaterial::kMud), LambertCoefficientDb(SeabedMaterial::kSand));
  EXPECT_LT(LambertCoefficientDb(SeabedMaterial::kSand), LambertCoefficientDb(SeabedMaterial::kGravel));
  EXPECT_LT(LambertCoefficientDb(SeabedMaterial::kGravel), LambertCoefficientDb(SeabedMaterial::kRock));
  EXPECT_LT(LambertCoefficientDb(SeabedMaterial::kRock), LambertCoefficientDb(SeabedMaterial::kObject));
  // Inside the published spread of seabed backscatter at oblique incidence.
  for (SeabedMaterial material : kAll) {
    EXPECT_GE(LambertCoefficientDb(material), -45.0) << MaterialName(material);
    EXPECT_LE(LambertCoefficientDb(material), -5.0) << MaterialName(material);
  }
  EXPECT_EQ(LambertCoefficientDb(SeabedMaterial::kSand), -29.0);
}

TEST(BackscatterStrengthTest, EqualsLambertCoefficientAtNormalIncidence) {
  for (SeabedMaterial material : kAll) {
    EXPECT_NEAR(BackscatterStrengthDb(material, M_PI / 2), LambertCoefficientDb(material), 1e-12);
  }
  // Beyond pi/2 it is clamped, not folded back.
  EXPECT_NEAR(BackscatterStrengthDb(SeabedMaterial::kRock, 2.0), LambertCoefficientDb(SeabedMaterial::kRock),
              1e-12);
}

// BS = 10 log10(mu) + 20 log10(sin g): 20 dB lower per decade of sin(grazing).
TEST(BackscatterStrengthTest, Falls20DbPerDecadeOfSinGrazing) {
  for (double sin_grazing : {0.5, 0.1, 0.03}) {
    const double g1 = std::asin(sin_grazing);
    const double g2 = std::asin(sin_grazing / 10.0);
    EXPECT_NEAR(BackscatterStrengthDb(SeabedMaterial::kSand, g1) - BackscatterStrengthDb(SeabedMaterial::kSand, g2),
                20.0, 1e-9)
        << sin_grazing;
  }
  EXPECT_NEAR(BackscatterStrengthDb(SeabedMaterial::kMud, 30.0 * kDeg), -38.0 + 20.0 * std::log10(0.5), 1e-12);
}

TEST(BackscatterStrengthTest, MonotonicInGrazingAngle) {
  double previous = -INFINITY;
  for (double g_deg = 0.5; g_deg <= 90.0; g_deg += 0.5) {
    const double bs = BackscatterStrengthDb(SeabedMaterial::kGravel, g_deg * kDeg);
    EXPECT_GT(bs, previous) << g_deg;
    previous = bs;
  }
}

TEST(BackscatterStrengthTest, StaysFiniteAtAndBelowGrazing) {
  const double floor_db = LambertCoefficientDb(SeabedMaterial::kSand) + 20.0 * std::log10(std::sin(kMinGrazingAngleRad));
  for (double g : {0.0, -0.3, kMinGrazingAngleRad / 2, static_cast<double>(NAN)}) {
    const double bs = BackscatterStrengthDb(SeabedMaterial::kSand, g);
    EXPECT_TRUE(std::isfinite(bs)) << g;
    EXPECT_NEAR(bs, floor_db, 1e-12) << g;
  }
  EXPECT_NEAR(floor_db, -29.0 - 60.0, 1e-4);
}

}  // namespace
}  // namespace bathyray
