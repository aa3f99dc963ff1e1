// Reading schema messages from YAML or JSON files (protobuf's JSON mapping): vehicle,
// scenario and scene files share the RPCs' one definition.
//
// YAML is turned into JSON node by node (plain scalars that read as numbers or
// booleans become numbers or booleans, quoted scalars stay strings) and parsed with
// google::protobuf::util::JsonStringToMessage, which rejects unknown fields.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <google/protobuf/message.h>

namespace bathyray {

// Bounds on a message file, so a hostile one fails in bounded time and memory: its size,
// and the nesting of its mappings and lists. A YAML file may expand (through aliases) to
// at most four times its size in JSON plus 1 MiB.
inline constexpr std::size_t kMaxMessageFileBytes = 8u << 20;
inline constexpr int kMaxMessageFileDepth = 64;

// Throws std::runtime_error "FILE: ..." naming the file, and the line and field where
// they are known, when the file cannot be read, is not valid YAML/JSON, is over the
// bounds above, or does not match the message.
void LoadMessageFile(const std::string& path, google::protobuf::Message* out);

// The same for text already in memory; `source_name` names it in errors.
void ParseMessageText(std::string_view text, std::string_view source_name,
                      google::protobuf::Message* out);

// Reads a whole file; throws std::runtime_error naming the path on failure.
std::string ReadFileBytes(const std::string& path);

}  // namespace bathyray
