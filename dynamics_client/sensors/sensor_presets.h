// Real instruments as sensor presets: presets/NAME.yaml, each a SensorConfig (protobuf's
// JSON mapping in YAML) whose spec holds the instrument's data-sheet numbers, with a
// `# source: ...` comment line naming the data sheet. A scenario or dataset sensor with
// `preset: NAME` (and `render --preset NAME`) starts from the preset's spec and merges its
// own fields over it: scalars and messages it sets win, lists it sets replace the
// preset's. proto3 cannot tell an explicit 0 / false from an absent field, so a preset's
// non-zero scalar cannot be set back to 0 (write a small value instead).
//
// The catalogue folder is, in order: $BATHYRAY_PRESETS_DIR when set; the install tree's
// share/bathyray/presets beside the executable's bin/ (EXE_DIR/../share/bathyray/presets);
// EXE_DIR/presets; the source tree's presets/ (build trees, tests).
#pragma once

#include <string>
#include <vector>

#include "bathyray/v1/sensors.pb.h"

namespace bathyray {

struct PresetSummary {
  std::string name;
  std::string kind;  // the SensorConfig spec field: side_scan, multibeam, fls, ...
  double frequency_hz = 0.0;  // 0 where the kind has no signal (DVL, echo sounder)
  double max_range_m = 0.0;   // 0 where the kind has none
  std::string source;
};

// The places looked in, in order, and the first that is a folder ("" when none is).
std::vector<std::string> PresetDirCandidates();
std::string FindPresetDir();

// The preset's SensorConfig (name = NAME, from the file). Throws std::invalid_argument
// naming the preset and the folders looked in when there is no such preset or the name
// is not a plain file name, std::runtime_error "FILE: ..." when the file is malformed.
v1::SensorConfig LoadPreset(const std::string& name);

// Every preset of the catalogue, sorted by name. Throws as LoadPreset.
std::vector<PresetSummary> ListPresets();
PresetSummary SummarisePreset(const v1::SensorConfig& preset, const std::string& source);

// config with its preset (config.preset()) merged under it: name and rate_hz stay
// config's when set (rate_hz falls back to the preset's); a spec of another kind than the
// preset's is std::invalid_argument naming both. No preset: config unchanged.
v1::SensorConfig ApplyPreset(const v1::SensorConfig& config);

// The spec field's name (kind) of a config, "" when none is set.
std::string SensorKindName(const v1::SensorConfig& config);

}  // namespace bathyray
