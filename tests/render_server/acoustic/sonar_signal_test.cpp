// The schema's beam shape and TVG law into the acoustic chain: every value maps, unset is
// the documented default, anything else is refused naming the field and the value.
#include "render_server/acoustic/sonar_signal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace bathyray {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

v1::BeamPatternSpec Beam(double beamwidth_rad) {
  v1::BeamPatternSpec spec;
  spec.set_beamwidth_rad(beamwidth_rad);
  return spec;
}

v1::SonarSignalSpec Signal(const std::string& tvg) {
  v1::SonarSignalSpec spec;
  spec.set_frequency_hz(300e3);
  spec.set_source_level_db(210.0);
  spec.set_tvg(tvg);
  return spec;
}

TEST(SonarSignalTest, BeamShapeMapsEverySchemaValueAndUnsetIsGaussian) {
  v1::BeamPatternSpec spec = Beam(0.02);
  EXPECT_EQ(MakeBeamPattern(spec).shape, BeamShape::kGaussian);
  spec.set_shape(v1::BeamPatternSpec::sinc);
  spec.set_side_lobes(true);
  EXPECT_THAT(ValidateBeamPatternSpec(spec, "across_track"), IsEmpty());
  const BeamPattern sinc = MakeBeamPattern(spec);
  EXPECT_EQ(sinc.shape, BeamShape::kSinc);
  EXPECT_EQ(sinc.beamwidth_rad, 0.02);
  EXPECT_TRUE(sinc.side_lobes);
  spec.set_shape(v1::BeamPatternSpec::gaussian);
  EXPECT_EQ(MakeBeamPattern(spec).shape, BeamShape::kGaussian);
}

TEST(SonarSignalTest, BeamShapeNumberOutsideTheSchemaIsRefusedNamingFieldAndValue) {
  v1::BeamPatternSpec spec = Beam(0.02);
  spec.set_shape(static_cast<v1::BeamPatternSpec::Shape>(5));
  EXPECT_EQ(ValidateBeamPatternSpec(spec, "spec.along_track"),
            "spec.along_track.shape must be gaussian or sinc, got 5");
}

TEST(SonarSignalTest, TvgNamesAreReadInAnyCaseAndEmptyIsOff) {
  EXPECT_EQ(MakeSonarSignal(Signal(""), 10.0).tvg, TvgMode::kOff);
  EXPECT_EQ(MakeSonarSignal(Signal("off"), 10.0).tvg, TvgMode::kOff);
  EXPECT_EQ(MakeSonarSignal(Signal("20log"), 10.0).tvg, TvgMode::k20LogR);
  EXPECT_EQ(MakeSonarSignal(Signal("30LOG"), 10.0).tvg, TvgMode::k30LogR);
  EXPECT_EQ(MakeSonarSignal(Signal("40log"), 10.0).tvg, TvgMode::k40LogRPlusAlpha);
  EXPECT_THAT(ValidateSonarSignalSpec(Signal(""), "signal"), IsEmpty());
  EXPECT_THAT(ValidateSonarSignalSpec(Signal("50log"), "signal"),
              HasSubstr("signal.tvg must be one of off, 20log, 30log, 40log, got \"50log\""));
}

}  // namespace
}  // namespace bathyray
