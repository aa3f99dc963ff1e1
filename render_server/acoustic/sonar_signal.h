// The calibrated acoustic chain shared by side-scan and multibeam: the transmitted
// signal and the water (from SonarSignalSpec), and the last step of every ping —
// range-binned echo intensity to levels: speckle, noise floor, TVG, quantisation.
//
// Levels are dB re 1 uPa. Absorption and the nominal sound speed are evaluated at the
// sensor's depth (Francois-Garrison, Mackenzie) unless a profile gives the speed.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <google/protobuf/repeated_field.h>

#include "bathyray/v1/sonar.pb.h"
#include "proto/random.h"
#include "render_server/acoustic/beam_pattern.h"
#include "proto/seabed_material.h"
#include "render_server/acoustic/seawater.h"
#include "render_server/acoustic/sonar_equation.h"
#include "render_server/acoustic/sound_speed_profile.h"
#include "render_server/scene/scene.h"

namespace bathyray {

struct SonarSignal {
  double frequency_hz = 0.0;
  double source_level_db = 0.0;
  double pulse_length_s = 0.0;
  TvgMode tvg = TvgMode::kOff;
  double noise_floor_db = 0.0;
  bool speckle = false;
  Quantisation quantisation{0.0, 0.0};
  uint32_t quantisation_bits = 16;
  WaterProperties water;
  double absorption_db_per_m = 0.0;
  // Nominal speed that turns travel time into the reported slant range.
  double sound_speed_mps = 1500.0;
  // Set only for a profile that is not constant: rays then bend.
  std::optional<SoundSpeedProfile> profile;
};

// "" or a message naming field and value.
// Points of a water.sound_speed_profile (a CTD cast at 1 m steps to 4 km fits).
inline constexpr int kMaxSoundSpeedPoints = 4096;

std::string ValidateSonarSignalSpec(const v1::SonarSignalSpec& spec, std::string_view field);
std::string ValidateBeamPatternSpec(const v1::BeamPatternSpec& spec, std::string_view field);

// The spec must be valid.
SonarSignal MakeSonarSignal(const v1::SonarSignalSpec& spec, double sensor_depth_m);
BeamPattern MakeBeamPattern(const v1::BeamPatternSpec& spec);

// Material of every mesh of the scene (index = geometry index), into a reused vector.
// Terrain: its material name, sand when empty or unknown; objects: their material
// when it names a seabed material, else kObject.
void SceneMaterials(const Scene& scene, std::vector<SeabedMaterial>* materials);

// intensity[k] (linear, re 1 uPa^2, bin k covering [k, k+1) * bin_m) to levels:
// the pulse's spread (each echo lasts c * pulse_length / 2 of range when that exceeds a
// bin), optional speckle on the echo, exponential noise of the noise floor's mean, TVG at the
// bin centre, quantisation. Writes level_db and quantised (resized to the bin count).
void FinishLevels(const SonarSignal& signal, std::span<const double> intensity, double bin_m,
                  SplitMix64* rng, google::protobuf::RepeatedField<float>* level_db,
                  google::protobuf::RepeatedField<uint32_t>* quantised);

}  // namespace bathyray
