// JSON Schema (draft 2020-12) of protobuf messages, generated from their descriptors, for
// the protobuf JSON mapping with proto field names (what the browser console sends and
// receives: console.proto). Every message reachable from the roots is one entry of
// "$defs", keyed by its full name; fields reference nested messages with "$ref".
//   scalars     double/float: number; 32-bit ints: integer with minimum/maximum; 64-bit
//               ints: string of digits or integer (the JSON mapping writes strings);
//               bool: boolean; string: string; bytes: string with contentEncoding base64
//   enums       string with "enum" of the value names
//   repeated    array of the element
//   maps        object with additionalProperties of the value
//   oneof       "x-oneof": {"GROUP": [member field names]} (at most one is present)
//   units       "x-unit" from the field name (name_units.h)
// Messages have additionalProperties false: the server rejects unknown fields.
#pragma once

#include <string>
#include <vector>

#include <google/protobuf/descriptor.h>
#include <nlohmann/json.hpp>

namespace bathyray {

// roots: message descriptors; root_names: the "x-root" object (e.g. {"update":
// "bathyray.v1.ConsoleUpdate"}), written as given.
nlohmann::ordered_json MessagesJsonSchema(
    const std::vector<const google::protobuf::Descriptor*>& roots,
    const nlohmann::ordered_json& root_names);

}  // namespace bathyray
