// The JSON Schema generated from the console's descriptors (dynamics_client/ui/
// json_schema.h): every $ref resolves; the oneof and units the page builds its forms
// from are there; and real messages, printed with protobuf's JSON mapping, validate
// against it with a small validator of the keywords the generator writes.
#include "dynamics_client/ui/json_schema.h"

#include <gtest/gtest.h>

#include <google/protobuf/util/json_util.h>

#include <string>

#include "bathyray/v1/console.pb.h"
#include "dynamics_client/ui/name_units.h"

namespace bathyray {
namespace {

using nlohmann::ordered_json;

ordered_json ConsoleSchema() {
  return MessagesJsonSchema({v1::ConsoleUpdate::descriptor(), v1::ConsoleCommand::descriptor()},
                            {{"update", "bathyray.v1.ConsoleUpdate"}});
}

const ordered_json& Resolve(const ordered_json& root, const ordered_json& schema) {
  if (!schema.contains("$ref")) return schema;
  const std::string ref = schema["$ref"];
  const std::string prefix = "#/$defs/";
  return root["$defs"][ref.substr(prefix.size())];
}

// Appends to *errors every place `value` breaks `schema` (types, properties,
// additionalProperties false, enum, items, x-oneof at most one).
void Validate(const ordered_json& root, const ordered_json& schema_or_ref, const nlohmann::json& value,
              const std::string& path, std::vector<std::string>* errors) {
  const ordered_json& schema = Resolve(root, schema_or_ref);
  const auto type_ok = [&](const std::string& type) {
    if (type == "object") return value.is_object();
    if (type == "array") return value.is_array();
    if (type == "string") return value.is_string();
    if (type == "boolean") return value.is_boolean();
    if (type == "integer") return value.is_number_integer();
    if (type == "number") return value.is_number() || value.is_string();  // "NaN", "Infinity"
    return false;
  };
  if (schema.contains("type")) {
    bool ok = false;
    if (schema["type"].is_array()) {
      for (const auto& t : schema["type"]) ok = ok || type_ok(t.get<std::string>());
    } else {
      ok = type_ok(schema["type"].get<std::string>());
    }
    if (!ok) {
      errors->push_back(path + ": " + value.dump() + " is not " + schema["type"].dump());
      return;
    }
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == value;
    if (!found) errors->push_back(path + ": " + value.dump() + " not in enum");
  }
  if (value.is_array() && schema.contains("items")) {
    for (size_t i = 0; i < value.size(); ++i) {
      Validate(root, schema["items"], value[i], path + "[" + std::to_string(i) + "]", errors);
    }
  }
  if (value.is_object() && schema.contains("properties")) {
    for (const auto& [key, member] : value.items()) {
      if (!schema["properties"].contains(key)) {
        errors->push_back(path + "." + key + ": not in the schema");
        continue;
      }
      Validate(root, schema["properties"][key], member, path + "." + key, errors);
    }
    if (schema.contains("x-oneof")) {
      for (const auto& [group, members] : schema["x-oneof"].items()) {
        int present = 0;
        for (const auto& m : members) present += value.contains(m.get<std::string>()) ? 1 : 0;
        if (present > 1) errors->push_back(path + ": oneof " + group + " has " + std::to_string(present));
      }
    }
  } else if (value.is_object() && schema.contains("additionalProperties") &&
             schema["additionalProperties"].is_object()) {
    for (const auto& [key, member] : value.items()) {
      Validate(root, schema["additionalProperties"], member, path + "." + key, errors);
    }
  }
}

std::vector<std::string> ValidateMessage(const ordered_json& root, const google::protobuf::Message& m) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  EXPECT_TRUE(google::protobuf::util::MessageToJsonString(m, &json, options).ok());
  std::vector<std::string> errors;
  Validate(root, {{"$ref", "#/$defs/" + m.GetDescriptor()->full_name()}}, nlohmann::json::parse(json),
           m.GetDescriptor()->name(), &errors);
  return errors;
}

TEST(NameUnitsTest, SuffixIsTheUnitOnlyWhenKnown) {
  EXPECT_EQ(UnitOfName("depth_m"), "m");
  EXPECT_EQ(UnitOfName("wz_radps"), "radps");
  EXPECT_EQ(UnitOfName("ax_mps2"), "mps2");
  EXPECT_EQ(UnitOfName("coverage_m2"), "m2");
  EXPECT_EQ(UnitOfName("nu_B"), "");
  EXPECT_EQ(UnitOfName("valid"), "");
  EXPECT_EQ(UnitOfName("beams_locked"), "");
  EXPECT_EQ(UnitOfName("x_"), "");
}

TEST(JsonSchemaTest, EveryReferenceResolvesAndEveryMessageIsDefined) {
  const ordered_json schema = ConsoleSchema();
  EXPECT_EQ(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
  ASSERT_TRUE(schema["$defs"].contains("bathyray.v1.ConsoleUpdate"));
  ASSERT_TRUE(schema["$defs"].contains("bathyray.v1.ConsoleCommand"));
  // Reachable from ConsoleUpdate through Hello and TrueState (vehicle_service.proto).
  EXPECT_TRUE(schema["$defs"].contains("bathyray.v1.Hello"));
  EXPECT_TRUE(schema["$defs"].contains("bathyray.v1.OperatingArea"));
  int refs = 0;
  std::function<void(const ordered_json&)> walk = [&](const ordered_json& node) {
    if (node.is_object()) {
      if (node.contains("$ref")) {
        ++refs;
        const std::string ref = node["$ref"];
        EXPECT_TRUE(schema["$defs"].contains(ref.substr(8))) << ref;
      }
      for (const auto& [key, child] : node.items()) walk(child);
    } else if (node.is_array()) {
      for (const auto& child : node) walk(child);
    }
  };
  walk(schema);
  EXPECT_GT(refs, 20);
}

TEST(JsonSchemaTest, CommandsOneofUnitsMapsBytesAndEnums) {
  const ordered_json schema = ConsoleSchema();
  const ordered_json& command = schema["$defs"]["bathyray.v1.ConsoleCommand"];
  const std::vector<std::string> members = command["x-oneof"]["command"];
  EXPECT_EQ(members, (std::vector<std::string>{"take_control", "release_control", "pause", "resume",
                                               "abort", "actuators", "autopilot", "comment"}));
  EXPECT_EQ(command["properties"]["pause"]["type"], "boolean");
  EXPECT_EQ(command["additionalProperties"], false);
  const ordered_json& autopilot = schema["$defs"]["bathyray.v1.AutopilotSetpoint"];
  EXPECT_EQ(autopilot["properties"]["depth_m"]["x-unit"], "m");
  EXPECT_EQ(autopilot["properties"]["heading_rad"]["x-unit"], "rad");
  EXPECT_EQ(autopilot["properties"]["speed_mps"]["x-unit"], "mps");
  const ordered_json& actuators = schema["$defs"]["bathyray.v1.ActuatorSetpoint"];
  EXPECT_EQ(actuators["properties"]["thruster_command"]["type"], "object");
  EXPECT_EQ(actuators["properties"]["thruster_command"]["additionalProperties"]["type"], "number");
  const ordered_json& camera = schema["$defs"]["bathyray.v1.CameraImage"];
  EXPECT_EQ(camera["properties"]["jpeg"]["contentEncoding"], "base64");
  const ordered_json& status = schema["$defs"]["bathyray.v1.InterfaceStatus"];
  EXPECT_EQ(status["properties"]["state"]["enum"].size(), 4u);
  EXPECT_EQ(status["properties"]["state"]["enum"][3], "INTERFACE_STATE_ERROR");
  const ordered_json& values = schema["$defs"]["bathyray.v1.FieldValues"];
  EXPECT_EQ(values["properties"]["values"]["type"], "array");
  EXPECT_EQ(values["properties"]["values"]["items"]["type"], "number");
}

TEST(JsonSchemaTest, RealMessagesValidate) {
  const ordered_json schema = ConsoleSchema();
  v1::ConsoleUpdate update;
  v1::ConsoleState* state = update.mutable_state();
  state->set_t_s(1.5);
  state->set_driver("mission");
  state->mutable_state()->add_nu_b(0.5);
  v1::FieldValues* values = state->add_values();
  values->set_interface("dvl");
  values->add_values(1.0);
  values->add_values(std::numeric_limits<double>::quiet_NaN());
  v1::InterfaceStatus* status = state->add_interfaces();
  status->set_name("dvl");
  status->set_state(v1::INTERFACE_STATE_WARNING);
  EXPECT_EQ(ValidateMessage(schema, update), std::vector<std::string>{});

  v1::ConsoleUpdate camera;
  camera.mutable_camera()->set_jpeg(std::string("\xff\xd8\x00", 3));
  EXPECT_EQ(ValidateMessage(schema, camera), std::vector<std::string>{});

  v1::ConsoleCommand command;
  command.set_command_id(4);
  (*command.mutable_actuators()->mutable_thruster_command())["propeller"] = 900;
  EXPECT_EQ(ValidateMessage(schema, command), std::vector<std::string>{});

  // The validator is not blind: a field the schema lacks and a wrong type are caught.
  std::vector<std::string> errors;
  Validate(schema, {{"$ref", "#/$defs/bathyray.v1.ConsoleCommand"}},
           nlohmann::json::parse(R"({"pause": 1, "steer": true})"), "c", &errors);
  EXPECT_EQ(errors.size(), 2u);
}

}  // namespace
}  // namespace bathyray
