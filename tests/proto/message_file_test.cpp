#include "proto/message_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <google/protobuf/util/json_util.h>

#include "bathyray/v1/multibeam.pb.h"
#include "bathyray/v1/scenario.pb.h"
#include "bathyray/v1/vehicle.pb.h"

namespace bathyray {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(MessageFileTest, YamlMapsOntoProtoFields) {
  v1::Scenario scenario;
  ParseMessageText(R"(
name: "survey 1"
duration_s: 12.5
seed: 42
initial_pose_ned:
  position_m: {x: 1, y: -2.5, z: .5}
  orientation: {w: 1}
commands:
  - start_s: 0
    thruster_rpm: {motor0: 800, motor1: 800}
)", "test.yaml", &scenario);
  EXPECT_EQ(scenario.name(), "survey 1");
  EXPECT_DOUBLE_EQ(scenario.duration_s(), 12.5);
  EXPECT_EQ(scenario.seed(), 42u);
  EXPECT_DOUBLE_EQ(scenario.initial_pose_ned().position_m().y(), -2.5);
  EXPECT_DOUBLE_EQ(scenario.initial_pose_ned().position_m().z(), 0.5);
  ASSERT_EQ(scenario.commands_size(), 1);
  EXPECT_DOUBLE_EQ(scenario.commands(0).thruster_rpm().at("motor1"), 800.0);
}

TEST(MessageFileTest, JsonIsAcceptedToo) {
  v1::Scenario scenario;
  ParseMessageText(R"({"name": "j", "duration_s": 3})", "test.json", &scenario);
  EXPECT_EQ(scenario.name(), "j");
  EXPECT_DOUBLE_EQ(scenario.duration_s(), 3.0);
}

TEST(MessageFileTest, UnknownFieldIsNamedWithItsLine) {
  v1::VehicleSpec spec;
  try {
    ParseMessageText("name: uris\nmass_kg: 30\nmas_kgg: 3\n", "v.yaml", &spec);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("v.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("mas_kgg"));
    EXPECT_THAT(e.what(), HasSubstr("line 3"));
  }
}

TEST(MessageFileTest, WrongTypeIsNamed) {
  v1::VehicleSpec spec;
  EXPECT_THAT([&] { ParseMessageText("mass_kg: heavy\n", "v.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("mass_kg")));
}

// protobuf quotes the bad value in its message, which is then searched for the field.
TEST(MessageFileTest, LongBadValueIsNamedWithoutExhaustingTheStack) {
  v1::MultibeamSpec spec;
  const std::string yaml = "beam_count: 8\nspacing: " + std::string(200000, 'a') + "\n";
  EXPECT_THAT([&] { ParseMessageText(yaml, "mb.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("mb.yaml: line 2: does not match")));
  v1::VehicleSpec vehicle;
  const std::string mass = "name: uris\nmass_kg: " + std::string(200000, 'a') + "\n";
  EXPECT_THAT([&] { ParseMessageText(mass, "v.yaml", &vehicle); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("v.yaml: line 2: does not match")));
}

std::string Json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  EXPECT_TRUE(google::protobuf::util::MessageToJsonString(message, &json, options).ok());
  return json;
}

TEST(MessageFileTest, EnumFieldsReadAndPrintTheSpellingsFilesUse) {
  v1::MultibeamSpec spec;
  ParseMessageText("spacing: equidistant\nalong_track: {shape: sinc}\nacross_track: {shape: gaussian}\n",
                   "mb.yaml", &spec);
  EXPECT_EQ(spec.spacing(), v1::MultibeamSpec::equidistant);
  EXPECT_EQ(spec.along_track().shape(), v1::BeamPatternSpec::sinc);
  EXPECT_TRUE(spec.across_track().has_shape());
  EXPECT_EQ(spec.across_track().shape(), v1::BeamPatternSpec::gaussian);
  // An explicit default is echoed as written (run.json and dataset.json echo the files).
  EXPECT_EQ(Json(spec), R"({"spacing":"equidistant","along_track":{"shape":"sinc"},"across_track":{"shape":"gaussian"}})");
  ParseMessageText(R"({"spacing": "equiangular"})", "mb.json", &spec);
  EXPECT_EQ(spec.spacing(), v1::MultibeamSpec::equiangular);

  v1::MultibeamSpec unset;
  ParseMessageText("beam_count: 8\nalong_track: {beamwidth_rad: 0.5}\n", "mb.yaml", &unset);
  EXPECT_FALSE(unset.has_spacing());
  EXPECT_EQ(unset.spacing(), v1::MultibeamSpec::equiangular);
  EXPECT_FALSE(unset.along_track().has_shape());
  EXPECT_EQ(unset.along_track().shape(), v1::BeamPatternSpec::gaussian);
  EXPECT_EQ(Json(unset), R"({"beam_count":8,"along_track":{"beamwidth_rad":0.5}})");
}

TEST(MessageFileTest, BadEnumValueIsNamedWithItsLineAndTheAcceptedNames) {
  v1::MultibeamSpec spec;
  EXPECT_THAT([&] {
    ParseMessageText("beam_count: 8\nalong_track: {beamwidth_rad: 0.02}\nacross_track: {shape: box}\n", "mb.yaml",
                     &spec);
  },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("mb.yaml: line 3: does not match bathyray.v1.MultibeamSpec"),
                        HasSubstr("across_track.shape"), HasSubstr("\"box\""),
                        HasSubstr("(accepted: gaussian, sinc)"))));
  // Value names are matched exactly, letter case included.
  EXPECT_THAT([&] { ParseMessageText("beam_count: 8\nspacing: Equidistant\n", "mb.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("mb.yaml: line 2: "), HasSubstr("spacing"), HasSubstr("\"Equidistant\""),
                        HasSubstr("(accepted: equiangular, equidistant)"))));
  EXPECT_THAT([&] { ParseMessageText(R"({"spacing": "random"})", "mb.json", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("mb.json: line 1: "), HasSubstr("\"random\""),
                        HasSubstr("(accepted: equiangular, equidistant)"))));
}

TEST(MessageFileTest, BrokenYamlGivesItsLine) {
  v1::VehicleSpec spec;
  EXPECT_THAT([&] { ParseMessageText("name: a\nmass_kg: [1, 2\n", "v.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("v.yaml: line")));
}

TEST(MessageFileTest, EmptyAndMissingFiles) {
  v1::VehicleSpec spec;
  EXPECT_THAT([&] { ParseMessageText("  \n", "e.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("e.yaml: file is empty")));
  EXPECT_THAT([&] { LoadMessageFile("/nonexistent/x.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("/nonexistent/x.yaml")));
}

// "Billion laughs": each level names the one below ten times, so eight short lines
// would expand to 10^8 copies. The expansion is capped near four times the file.
TEST(MessageFileTest, AliasExpansionIsBounded) {
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 8; ++level) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on
    // "literal" + std::string temporaries here.
    const std::string level_name = std::to_string(level);
    const std::string below = std::string("*a").append(std::to_string(level - 1));
    yaml.append("a").append(level_name).append(": &a").append(level_name).append(" [").append(below);
    for (int i = 1; i < 10; ++i) yaml.append(", ").append(below);
    yaml.append("]\n");
  }
  v1::VehicleSpec spec;
  EXPECT_THAT([&] { ParseMessageText(yaml, "laughs.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(AllOf(HasSubstr("laughs.yaml: line"),
                                                                 HasSubstr("MiB of fields"))));
}

TEST(MessageFileTest, DeepNestingIsRefusedNamingTheLimit) {
  v1::VehicleSpec spec;
  const std::string json = std::string("{\"name\": ").append(100, '[').append(100, ']').append("}");
  EXPECT_THAT([&] { ParseMessageText(json, "deep.json", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("deep.json: nested deeper than 64 levels")));
  std::string yaml = "name:";
  for (int i = 0; i < 100; ++i) yaml.append("\n").append(2 * i + 2, ' ').append("- ");
  yaml += "x\n";
  EXPECT_THAT([&] { ParseMessageText(yaml, "deep.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("nested deeper than 64 levels")));
}

TEST(MessageFileTest, OversizedFileIsRefusedBeforeParsing) {
  v1::VehicleSpec spec;
  const std::string text = std::string("name: ").append(kMaxMessageFileBytes, 'x');
  EXPECT_THAT([&] { ParseMessageText(text, "big.yaml", &spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("big.yaml: " + std::to_string(text.size()) +
                                                                     " bytes; a scenario, vehicle or spec file may "
                                                                     "have at most 8 MiB")));
}

}  // namespace
}  // namespace bathyray
