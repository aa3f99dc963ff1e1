#include "dynamics_client/ui/json_schema.h"

#include <cstdint>
#include <limits>
#include <set>

#include "dynamics_client/ui/name_units.h"

namespace bathyray {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using nlohmann::ordered_json;

std::string Ref(const Descriptor* message) { return "#/$defs/" + message->full_name(); }

ordered_json ValueSchema(const FieldDescriptor* field, std::vector<const Descriptor*>* pending) {
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT:
      return {{"type", "number"}};
    case FieldDescriptor::CPPTYPE_INT32:
      return {{"type", "integer"},
              {"minimum", std::numeric_limits<int32_t>::min()},
              {"maximum", std::numeric_limits<int32_t>::max()}};
    case FieldDescriptor::CPPTYPE_UINT32:
      return {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<uint32_t>::max()}};
    case FieldDescriptor::CPPTYPE_INT64:
      return {{"type", ordered_json::array({"string", "integer"})}, {"pattern", "^-?[0-9]+$"}};
    case FieldDescriptor::CPPTYPE_UINT64:
      return {{"type", ordered_json::array({"string", "integer"})}, {"pattern", "^[0-9]+$"}};
    case FieldDescriptor::CPPTYPE_BOOL:
      return {{"type", "boolean"}};
    case FieldDescriptor::CPPTYPE_STRING:
      if (field->type() == FieldDescriptor::TYPE_BYTES) {
        return {{"type", "string"}, {"contentEncoding", "base64"}};
      }
      return {{"type", "string"}};
    case FieldDescriptor::CPPTYPE_ENUM: {
      ordered_json names = ordered_json::array();
      for (int i = 0; i < field->enum_type()->value_count(); ++i) {
        names.push_back(field->enum_type()->value(i)->name());
      }
      return {{"type", "string"}, {"enum", names}};
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      pending->push_back(field->message_type());
      return {{"$ref", Ref(field->message_type())}};
  }
  return {};
}

ordered_json MessageSchema(const Descriptor* message, std::vector<const Descriptor*>* pending) {
  ordered_json properties = ordered_json::object();
  for (int i = 0; i < message->field_count(); ++i) {
    const FieldDescriptor* field = message->field(i);
    ordered_json schema;
    if (field->is_map()) {
      const FieldDescriptor* value = field->message_type()->map_value();
      schema = {{"type", "object"}, {"additionalProperties", ValueSchema(value, pending)}};
    } else if (field->is_repeated()) {
      schema = {{"type", "array"}, {"items", ValueSchema(field, pending)}};
    } else {
      schema = ValueSchema(field, pending);
    }
    const std::string_view unit = UnitOfName(field->name());
    if (!unit.empty()) schema["x-unit"] = std::string(unit);
    properties[field->name()] = std::move(schema);
  }
  ordered_json out = {{"type", "object"}, {"title", message->name()}, {"properties", properties}};
  ordered_json oneofs = ordered_json::object();
  for (int i = 0; i < message->oneof_decl_count(); ++i) {
    const google::protobuf::OneofDescriptor* oneof = message->oneof_decl(i);
    if (oneof->is_synthetic()) continue;  // proto3 optional
    ordered_json members = ordered_json::array();
    for (int j = 0; j < oneof->field_count(); ++j) members.push_back(oneof->field(j)->name());
    oneofs[oneof->name()] = members;
  }
  if (!oneofs.empty()) out["x-oneof"] = oneofs;
  out["additionalProperties"] = false;
  return out;
}

}  // namespace

ordered_json MessagesJsonSchema(const std::vector<const Descriptor*>& roots,
                                const ordered_json& root_names) {
  ordered_json defs = ordered_json::object();
  std::set<std::string> done;
  std::vector<const Descriptor*> pending(roots.begin(), roots.end());
  while (!pending.empty()) {
    const Descriptor* message = pending.front();
    pending.erase(pending.begin());
    if (!done.insert(message->full_name()).second) continue;
    defs[message->full_name()] = MessageSchema(message, &pending);
  }
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"x-root", root_names},
          {"$defs", defs}};
}

}  // namespace bathyray
