#include "proto/message_file.h"

#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace bathyray {
namespace {

void AppendJsonString(std::string_view s, std::string* out) {
  out->push_back('"');
  for (char c : s) {
    switch (c) {
      case '"': *out += "\\\""; break;
      case '\\': *out += "\\\\"; break;
      case '\n': *out += "\\n"; break;
      case '\t': *out += "\\t"; break;
      case '\r': *out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          *out += buf;
        } else {
          out->push_back(c);
        }
    }
  }
  out->push_back('"');
}

bool IsJsonNumber(const std::string& s) {
  static const std::regex kNumber(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
  return std::regex_match(s, kNumber);
}

// libstdc++'s std::regex recurses once per character: an unquoted scalar of some 20 000
// characters overflowed the stack (tests/fuzz/regressions). No number is that long; a longer
// scalar stays a string and protobuf's JSON parser judges it.
constexpr std::size_t kMaxNumberChars = 256;

// YAML allows numbers JSON does not (leading '+', '.5', '5.'); normalise those.
bool NormaliseYamlNumber(const std::string& s, std::string* json_number) {
  if (s.size() > kMaxNumberChars) return false;
  if (IsJsonNumber(s)) {
    *json_number = s;
    return true;
  }
  static const std::regex kYamlNumber(R"([-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  if (!std::regex_match(s, kYamlNumber)) return false;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(s.c_str(), &end);
  if (errno != 0 || end == s.c_str() || *end != '\0' || !std::isfinite(value)) return false;
  std::ostringstream os;
  os.precision(17);
  os << value;
  *json_number = os.str();
  return IsJsonNumber(*json_number);
}

// Aliases (*a) repeat a node without repeating its text, so a few lines can expand into
// gigabytes of JSON ("billion laughs"); the JSON is capped, and so is the nesting.
struct JsonBudget {
  std::size_t max_bytes = 0;
  int depth = 0;
};

void CheckJsonBudget(const YAML::Node& node, const std::string& out, const JsonBudget& budget) {
  if (out.size() > budget.max_bytes) {
    throw YAML::Exception(node.Mark(), "expands to more than " + std::to_string(budget.max_bytes >> 20) +
                                           " MiB of fields (aliases repeating large nodes?)");
  }
  if (budget.depth > kMaxMessageFileDepth) {
    throw YAML::Exception(node.Mark(), "nested deeper than " + std::to_string(kMaxMessageFileDepth) + " levels");
  }
}

void YamlToJson(const YAML::Node& node, std::string* out, JsonBudget* budget) {
  CheckJsonBudget(node, *out, *budget);
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      *out += "null";
      return;
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (node.Tag() == "!") {  // quoted: always a string
        AppendJsonString(s, out);
        return;
      }
      std::string number;
      if (s == "true" || s == "false") {
        *out += s;
      } else if (NormaliseYamlNumber(s, &number)) {
        *out += number;
      } else {
        // Unquoted text (enum names, file names, "NaN", "Infinity") stays a string;
        // protobuf's JSON parser decides whether the field accepts it.
        AppendJsonString(s, out);
      }
      return;
    }
    case YAML::NodeType::Sequence: {
      out->push_back('[');
      bool first = true;
      for (const auto& item : node) {
        if (!first) out->push_back(',');
        first = false;
        ++budget->depth;
        YamlToJson(item, out, budget);
        --budget->depth;
      }
      out->push_back(']');
      return;
    }
    case YAML::NodeType::Map: {
      out->push_back('{');
      bool first = true;
      for (const auto& kv : node) {
        if (!first) out->push_back(',');
        first = false;
        // A complex key ("? [a, b]") would make as<std::string>() throw a bare "bad conversion".
        if (!kv.first.IsScalar()) throw YAML::Exception(kv.first.Mark(), "mapping keys must be field names");
        AppendJsonString(kv.first.as<std::string>(), out);
        out->push_back(':');
        ++budget->depth;
        YamlToJson(kv.second, out, budget);
        --budget->depth;
      }
      out->push_back('}');
      return;
    }
  }
}

// protobuf's JSON parser reports a value a field does not take as
// `(path.to.field[2]): invalid value "V" for type T`, T being
// `type.googleapis.com/package.Enum` for an enum. Parsed by hand: std::regex recurses per
// character, and V is the user's text, of any length.
struct InvalidValue {
  std::string field;  // the path's last field name
  std::string value;
  std::string type;
};

std::optional<InvalidValue> ParseInvalidValue(const std::string& error) {
  constexpr std::string_view kValue = "): invalid value \"";
  constexpr std::string_view kType = "\" for type ";
  if (error.empty() || error[0] != '(') return std::nullopt;
  const auto path_end = error.find(kValue);
  const auto value_end = error.rfind(kType);
  if (path_end == std::string::npos || value_end == std::string::npos || value_end < path_end + kValue.size()) {
    return std::nullopt;
  }
  const std::string path = error.substr(1, path_end - 1);
  const auto dot = path.rfind('.');
  InvalidValue parts;
  parts.field = dot == std::string::npos ? path : path.substr(dot + 1);
  parts.field = parts.field.substr(0, parts.field.find('['));  // materials[2]
  parts.value = error.substr(path_end + kValue.size(), value_end - path_end - kValue.size());
  parts.type = error.substr(value_end + kType.size());
  return parts;
}

// For a bad enum value, the names the field takes, e.g. " (accepted: gaussian, sinc)".
std::string AcceptedEnumNames(const std::string& error, const google::protobuf::Message& message) {
  constexpr std::string_view kTypeUrl = "type.googleapis.com/";
  const std::optional<InvalidValue> invalid = ParseInvalidValue(error);
  if (!invalid || invalid->type.rfind(kTypeUrl, 0) != 0) return {};
  const google::protobuf::EnumDescriptor* type =
      message.GetDescriptor()->file()->pool()->FindEnumTypeByName(invalid->type.substr(kTypeUrl.size()));
  if (type == nullptr) return {};
  std::string names;
  for (int i = 0; i < type->value_count(); ++i) {
    names += i == 0 ? " (accepted: " : ", ";
    names += type->value(i)->name();
  }
  return names.empty() ? names : names + ")";
}

// The number of the first line of text containing every needle, or 0.
int FirstLineWith(std::string_view text, std::initializer_list<std::string_view> needles) {
  std::istringstream lines{std::string(text)};
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (std::all_of(needles.begin(), needles.end(),
                    [&](std::string_view needle) { return line.find(needle) != std::string::npos; })) {
      return number;
    }
  }
  return 0;
}

// protobuf names the offending field in its message; find the first YAML line that
// mentions it (with the bad value, when the message quotes one) so the user is pointed
// at the line.
std::string LocateField(std::string_view text, const std::string& error) {
  int number = 0;
  if (const std::optional<InvalidValue> invalid = ParseInvalidValue(error)) {
    number = FirstLineWith(text, {invalid->field, invalid->value});
  }
  // Else the message's first word with an underscore (field names carry units: x_m).
  // Scanned by hand, not with std::regex: the message may quote a long value.
  const auto starts_word = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  const auto in_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (std::size_t begin = 0; number == 0 && begin < error.size();) {
    if (!starts_word(error[begin])) {
      ++begin;
      continue;
    }
    std::size_t end = begin;
    while (end < error.size() && in_word(error[end])) ++end;
    const std::string_view word = std::string_view(error).substr(begin, end - begin);
    if (word.find('_') != std::string_view::npos) {
      number = FirstLineWith(text, {word});
      break;
    }
    begin = end;
  }
  return number > 0 ? "line " + std::to_string(number) + ": " : std::string();
}

}  // namespace

namespace {

// Deepest nesting of {} and [] outside strings.
int JsonNestingDepth(std::string_view text) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      deepest = std::max(deepest, ++depth);
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  }
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return os.str();
}

void ParseMessageText(std::string_view text, std::string_view source_name,
                      google::protobuf::Message* out) {
  const std::string name(source_name);
  std::string json;
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) {
    throw std::runtime_error(name + ": file is empty");
  }
  if (text.size() > kMaxMessageFileBytes) {
    throw std::runtime_error(name + ": " + std::to_string(text.size()) + " bytes; a scenario, vehicle or spec " +
                             "file may have at most " + std::to_string(kMaxMessageFileBytes >> 20) + " MiB");
  }
  if (text[first] == '{') {
    if (const int depth = JsonNestingDepth(text); depth > kMaxMessageFileDepth) {
      throw std::runtime_error(name + ": nested deeper than " + std::to_string(kMaxMessageFileDepth) +
                               " levels (" + std::to_string(depth) + ")");
    }
    json = std::string(text);
  } else {
    YAML::Node root;
    try {
      root = YAML::Load(std::string(text));
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(name + ": line " + std::to_string(e.mark.line + 1) +
                               ": invalid YAML: " + e.msg);
    }
    if (!root.IsMap()) {
      throw std::runtime_error(name + ": expected a mapping of " +
                               out->GetDescriptor()->full_name() + " fields at the top level");
    }
    try {
      JsonBudget budget{4 * text.size() + (1u << 20), 0};
      YamlToJson(root, &json, &budget);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(name + ": line " + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
    }
  }
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(json, out, options);
  if (!status.ok()) {
    const std::string message(status.message());
    throw std::runtime_error(name + ": " + LocateField(text, message) + "does not match " +
                             out->GetDescriptor()->full_name() + ": " + message +
                             AcceptedEnumNames(message, *out));
  }
}

void LoadMessageFile(const std::string& path, google::protobuf::Message* out) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxMessageFileBytes) {
    throw std::runtime_error(path + ": " + std::to_string(size) + " bytes; a scenario, vehicle or spec file " +
                             "may have at most " + std::to_string(kMaxMessageFileBytes >> 20) + " MiB");
  }
  ParseMessageText(ReadFileBytes(path), path, out);
}

}  // namespace bathyray
