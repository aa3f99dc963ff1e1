#include "dynamics_client/sensors/sensor_presets.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "proto/message_file.h"
#include "proto/sibling_tool.h"

#ifndef BATHYRAY_PRESETS_SOURCE_DIR
#error "BATHYRAY_PRESETS_SOURCE_DIR must name the source tree's presets/ folder"
#endif

namespace bathyray {
namespace {

namespace fs = std::filesystem;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

std::string Joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

bool PlainName(const std::string& name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
  });
}

// The `# source: ...` line of a preset file.
std::string SourceLine(const std::string& text) {
  constexpr std::string_view kTag = "# source:";
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + at, end - at);
    if (line.substr(0, kTag.size()) == kTag) {
      line.remove_prefix(kTag.size());
      while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
      return std::string(line);
    }
    at = end + 1;
  }
  return {};
}

// Repeated fields that `over` sets replace base's; then MergeFrom does the rest.
void ClearListsSetIn(const Message& over, Message* base) {
  const auto* reflection = over.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(over, &fields);
  for (const FieldDescriptor* field : fields) {
    if (field->is_repeated()) {
      base->GetReflection()->ClearField(base, field);
    } else if (field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE &&
               base->GetReflection()->HasField(*base, field)) {
      ClearListsSetIn(reflection->GetMessage(over, field),
                      base->GetReflection()->MutableMessage(base, field));
    }
  }
}

const Message* SpecOf(const v1::SensorConfig& config) {
  const FieldDescriptor* field = v1::SensorConfig::GetDescriptor()->FindFieldByNumber(config.spec_case());
  return field == nullptr ? nullptr : &config.GetReflection()->GetMessage(config, field);
}

}  // namespace

std::vector<std::string> PresetDirCandidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("BATHYRAY_PRESETS_DIR"); env != nullptr && *env != '\0') {
    out.emplace_back(env);
  }
  const std::string exe = ExecutableDir();
  if (!exe.empty()) {
    out.push_back((fs::path(exe) / ".." / "share" / "bathyray" / "presets").lexically_normal().string());
    out.push_back((fs::path(exe) / "presets").string());
  }
  out.emplace_back(BATHYRAY_PRESETS_SOURCE_DIR);
  return out;
}

std::string FindPresetDir() {
  for (const std::string& dir : PresetDirCandidates()) {
    std::error_code ec;
    if (fs::is_directory(dir, ec)) return dir;
  }
  return {};
}

std::string SensorKindName(const v1::SensorConfig& config) {
  const FieldDescriptor* field = v1::SensorConfig::GetDescriptor()->FindFieldByNumber(config.spec_case());
  return field == nullptr ? std::string() : field->name();
}

v1::SensorConfig LoadPreset(const std::string& name) {
  if (!PlainName(name)) {
    throw std::invalid_argument("preset '" + name + "' must be a plain name (letters, digits, _ and -)");
  }
  const std::string dir = FindPresetDir();
  const fs::path path = fs::path(dir) / (name + ".yaml");
  std::error_code ec;
  if (dir.empty() || !fs::is_regular_file(path, ec)) {
    throw std::invalid_argument("preset '" + name + "' not found (looked in: " +
                                Joined(PresetDirCandidates()) +
                                "; `dynamics_client presets` lists them)");
  }
  v1::SensorConfig preset;
  LoadMessageFile(path.string(), &preset);
  if (preset.spec_case() == v1::SensorConfig::SPEC_NOT_SET) {
    throw std::runtime_error(path.string() + ": the preset sets no sensor spec");
  }
  if (!preset.preset().empty()) {
    throw std::runtime_error(path.string() + ": a preset may not name another preset");
  }
  preset.set_name(name);
  return preset;
}

PresetSummary SummarisePreset(const v1::SensorConfig& preset, const std::string& source) {
  PresetSummary s;
  s.name = preset.name();
  s.kind = SensorKindName(preset);
  s.source = source;
  const Message* spec = SpecOf(preset);
  if (spec == nullptr) return s;
  const auto* d = spec->GetDescriptor();
  if (const FieldDescriptor* range = d->FindFieldByName("max_range_m");
      range != nullptr && range->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
    s.max_range_m = spec->GetReflection()->GetDouble(*spec, range);
  }
  if (const FieldDescriptor* signal = d->FindFieldByName("signal");
      signal != nullptr && signal->message_type() == v1::SonarSignalSpec::descriptor()) {
    const auto& sig = static_cast<const v1::SonarSignalSpec&>(spec->GetReflection()->GetMessage(*spec, signal));
    s.frequency_hz = sig.frequency_hz();
  }
  return s;
}

std::vector<PresetSummary> ListPresets() {
  std::vector<PresetSummary> out;
  const std::string dir = FindPresetDir();
  if (dir.empty()) {
    throw std::invalid_argument("no presets folder (looked in: " + Joined(PresetDirCandidates()) + ")");
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const v1::SensorConfig preset = LoadPreset(name);
    out.push_back(SummarisePreset(preset, SourceLine(ReadFileBytes((fs::path(dir) / (name + ".yaml")).string()))));
  }
  return out;
}

v1::SensorConfig ApplyPreset(const v1::SensorConfig& config) {
  if (config.preset().empty()) return config;
  v1::SensorConfig merged = LoadPreset(config.preset());
  if (config.spec_case() != v1::SensorConfig::SPEC_NOT_SET && config.spec_case() != merged.spec_case()) {
    throw std::invalid_argument("sensor '" + config.name() + "': preset '" + config.preset() +
                                "' is a " + SensorKindName(merged) + ", but the sensor sets " +
                                SensorKindName(config));
  }
  merged.clear_name();
  ClearListsSetIn(config, &merged);
  merged.MergeFrom(config);
  return merged;
}

}  // namespace bathyray
