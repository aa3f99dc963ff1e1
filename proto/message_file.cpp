#include "proto/message_file.h"

#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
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

// protobuf names the offending field in its message; find the first YAML line that
// mentions it so the user is pointed at the line.
std::string LocateField(std::string_view text, const std::string& error) {
  static const std::regex kField(R"(([A-Za-z_][A-Za-z0-9_]*))");
  std::smatch match;
  std::string candidates = error;
  std::string best;
  for (auto it = std::sregex_iterator(candidates.begin(), candidates.end(), kField);
       it != std::sregex_iterator(); ++it) {
    const std::string word = (*it)[1];
    if (word.find('_') == std::string::npos) continue;  // field names carry units: x_m
    best = word;
    break;
  }
  if (best.empty()) return {};
  std::istringstream lines{std::string(text)};
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const auto pos = line.find(best);
    if (pos != std::string::npos) {
      return "line " + std::to_string(number) + ": ";
    }
  }
  return {};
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
                             out->GetDescriptor()->full_name() + ": " + message);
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
