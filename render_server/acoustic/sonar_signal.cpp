#include "render_server/acoustic/sonar_signal.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "proto/checks.h"
#include "render_server/acoustic/speckle.h"

namespace bathyray {
namespace {

std::string Field(std::string_view prefix, std::string_view name) {
  std::string out(prefix);
  if (!out.empty()) out += '.';
  out += name;
  return out;
}

template <typename T>
std::string Bad(const std::string& field, const char* rule, T value) {
  return CheckMessage(field, rule, value);
}

// Water properties from the spec, with the documented defaults; depth as given.
WaterProperties WaterFromSpec(const v1::WaterSpec& water, double depth_m) {
  WaterProperties properties;
  if (water.has_temperature_c()) properties.temperature_c = water.temperature_c();
  if (water.has_salinity_psu()) properties.salinity_psu = water.salinity_psu();
  if (water.has_ph()) properties.ph = water.ph();
  properties.depth_m = depth_m;
  return properties;
}

// Throws std::invalid_argument naming the bad point (SoundSpeedProfile::Make).
SoundSpeedProfile ProfileFromSpec(const v1::WaterSpec& water) {
  std::vector<double> depth, speed;
  for (const auto& p : water.sound_speed_profile()) {
    depth.push_back(p.depth_m());
    speed.push_back(p.speed_mps());
  }
  return SoundSpeedProfile::Make(std::move(depth), std::move(speed));
}

// The schema's shape; nullopt for a number the schema does not name (a request built
// from another schema version, or by hand), which validation refuses.
std::optional<BeamShape> BeamShapeOf(v1::BeamPatternSpec::Shape shape) {
  switch (shape) {
    case v1::BeamPatternSpec::gaussian:
      return BeamShape::kGaussian;
    case v1::BeamPatternSpec::sinc:
      return BeamShape::kSinc;
    default:
      return std::nullopt;
  }
}

// tvg names the law, empty meaning off; nullopt for any other text.
std::optional<TvgMode> TvgModeOf(const v1::SonarSignalSpec& spec) {
  return spec.tvg().empty() ? TvgMode::kOff : ParseTvgMode(spec.tvg());
}

// TvgGainDb at the centres of bins 0 .. bins - 1 of bin_m, from a per-thread table
// rebuilt when the settings change.
const double* TvgTable(TvgMode mode, double bin_m, double absorption_db_per_m, int bins) {
  struct Table {
    TvgMode mode = TvgMode::kOff;
    double bin_m = 0.0;
    double absorption_db_per_m = 0.0;
    std::vector<double> gain_db;
  };
  thread_local Table table;
  if (table.mode != mode || table.bin_m != bin_m ||
      table.absorption_db_per_m != absorption_db_per_m ||
      table.gain_db.size() != static_cast<size_t>(bins)) {
    table.mode = mode;
    table.bin_m = bin_m;
    table.absorption_db_per_m = absorption_db_per_m;
    table.gain_db.resize(static_cast<size_t>(bins));
    for (int k = 0; k < bins; ++k) {
      table.gain_db[k] = TvgGainDb(mode, (k + 0.5) * bin_m, absorption_db_per_m);
    }
  }
  return table.gain_db.data();
}

}  // namespace

std::string ValidateBeamPatternSpec(const v1::BeamPatternSpec& spec, std::string_view field) {
  if (!BeamShapeOf(spec.shape())) {
    return Bad(Field(field, "shape"), "must be gaussian or sinc", static_cast<int>(spec.shape()));
  }
  const double bw = spec.beamwidth_rad();
  if (!(bw > 0.0 && bw < std::numbers::pi)) {
    return Bad(Field(field, "beamwidth_rad"), "must be in (0, pi)", bw);
  }
  return {};
}

std::string ValidateSonarSignalSpec(const v1::SonarSignalSpec& spec, std::string_view field) {
  if (!(spec.frequency_hz() >= 1000.0 && spec.frequency_hz() <= 2.0e6)) {
    return Bad(Field(field, "frequency_hz"), "must be in [1 kHz, 2 MHz]", spec.frequency_hz());
  }
  if (!std::isfinite(spec.source_level_db()) || spec.source_level_db() < 0.0 ||
      spec.source_level_db() > 260.0) {
    return Bad(Field(field, "source_level_db"), "must be in [0, 260] dB re 1 uPa at 1 m",
               spec.source_level_db());
  }
  if (!(spec.pulse_length_s() >= 0.0 && spec.pulse_length_s() <= 1.0)) {
    return Bad(Field(field, "pulse_length_s"), "must be in [0, 1] s", spec.pulse_length_s());
  }
  if (!TvgModeOf(spec)) {
    return Field(field, "tvg") + " must be one of off, 20log, 30log, 40log, got \"" + spec.tvg() + "\"";
  }
  if (!std::isfinite(spec.noise_floor_db())) {
    return Bad(Field(field, "noise_floor_db"), "must be finite", spec.noise_floor_db());
  }
  if (!std::isfinite(spec.quantisation_min_db()) || !std::isfinite(spec.quantisation_max_db()) ||
      spec.quantisation_max_db() < spec.quantisation_min_db()) {
    std::ostringstream os;
    os << Field(field, "quantisation_max_db") << " must be finite and >= quantisation_min_db, got "
       << spec.quantisation_min_db() << " .. " << spec.quantisation_max_db();
    return os.str();
  }
  const uint32_t bits = spec.quantisation_bits();
  if (bits != 0 && bits != 8 && bits != 16) {
    return Bad(Field(field, "quantisation_bits"), "must be 8 or 16 (0 means 16)", bits);
  }
  const v1::WaterSpec& water = spec.water();
  std::string error = ValidateWaterProperties(WaterFromSpec(water, 0.0), Field(field, "water"));
  if (!error.empty()) return error;
  if (water.sound_speed_profile_size() > kMaxSoundSpeedPoints) {
    return Field(field, "water.sound_speed_profile") + " has " + std::to_string(water.sound_speed_profile_size()) +
           " points; at most " + std::to_string(kMaxSoundSpeedPoints) + " are accepted";
  }
  if (water.sound_speed_profile_size() > 0) {
    try {
      (void)ProfileFromSpec(water);
    } catch (const std::invalid_argument& e) {
      return Field(field, "water.sound_speed_profile") + ": " + e.what();
    }
  }
  return {};
}

BeamPattern MakeBeamPattern(const v1::BeamPatternSpec& spec) {
  BeamPattern pattern;
  pattern.shape = BeamShapeOf(spec.shape()).value_or(BeamShape::kGaussian);
  pattern.beamwidth_rad = spec.beamwidth_rad();
  pattern.side_lobes = spec.side_lobes();
  return pattern;
}

SonarSignal MakeSonarSignal(const v1::SonarSignalSpec& spec, double sensor_depth_m) {
  SonarSignal s;
  s.frequency_hz = spec.frequency_hz();
  s.source_level_db = spec.source_level_db();
  s.pulse_length_s = spec.pulse_length_s();
  s.tvg = TvgModeOf(spec).value_or(TvgMode::kOff);
  s.noise_floor_db = spec.noise_floor_db();
  s.speckle = spec.speckle();
  s.quantisation = Quantisation{spec.quantisation_min_db(), spec.quantisation_max_db()};
  s.quantisation_bits = spec.quantisation_bits() == 0 ? 16 : spec.quantisation_bits();
  const v1::WaterSpec& water = spec.water();
  s.water = WaterFromSpec(water, std::max(0.0, sensor_depth_m));
  s.absorption_db_per_m = FrancoisGarrisonAbsorptionDbPerKm(s.frequency_hz, s.water) / 1000.0;
  s.sound_speed_mps =
      MackenzieSoundSpeedMps(s.water.temperature_c, s.water.salinity_psu, s.water.depth_m);
  if (water.sound_speed_profile_size() > 0) {
    SoundSpeedProfile profile = ProfileFromSpec(water);
    s.sound_speed_mps = profile.SpeedAt(s.water.depth_m);
    if (!profile.IsConstant()) s.profile = std::move(profile);
  }
  return s;
}

void SceneMaterials(const Scene& scene, std::vector<SeabedMaterial>* materials) {
  materials->clear();
  for (const SceneMesh& mesh : scene.meshes()) {
    const auto parsed = ParseSeabedMaterial(mesh.material);
    if (mesh.object_id == 0) {
      materials->push_back(parsed.value_or(SeabedMaterial::kSand));
    } else {
      materials->push_back(parsed && *parsed != SeabedMaterial::kSand ? *parsed
                                                                      : SeabedMaterial::kObject);
    }
  }
}

void FinishLevels(const SonarSignal& signal, std::span<const double> intensity, double bin_m,
                  SplitMix64* rng, google::protobuf::RepeatedField<float>* level_db,
                  google::protobuf::RepeatedField<uint32_t>* quantised) {
  const int bins = static_cast<int>(intensity.size());
  level_db->Resize(bins, 0.0f);
  quantised->Resize(bins, 0u);
  const double noise_intensity = DbToIntensity(signal.noise_floor_db);
  // A pulse of length tau spreads each echo over c tau / 2 of range: sum the echoes
  // within that window behind every bin (the matched sampling of a boxcar pulse).
  const int pulse_bins = static_cast<int>(
      std::lround(signal.sound_speed_mps * signal.pulse_length_s / 2.0 / bin_m));
  thread_local std::vector<double> spread;
  std::span<const double> echoes = intensity;
  if (pulse_bins > 1) {
    spread.assign(intensity.size(), 0.0);
    double window = 0.0;
    for (int k = 0; k < bins; ++k) {
      window += intensity[k];
      if (k >= pulse_bins) window -= intensity[k - pulse_bins];
      spread[k] = std::max(0.0, window);
    }
    echoes = spread;
  }
  // The TVG at every bin centre depends on the ping's settings only: kept per thread for
  // as long as they repeat (the same values as evaluating it per bin).
  const double* const tvg_db = TvgTable(signal.tvg, bin_m, signal.absorption_db_per_m, bins);
  float* const levels = level_db->mutable_data();
  uint32_t* const codes = quantised->mutable_data();
  const bool eight_bit = signal.quantisation_bits == 8;
  for (int k = 0; k < bins; ++k) {
    double echo = echoes[k];
    if (signal.speckle && echo > 0.0) echo *= SpeckleIntensityFactor(*rng);
    // Ambient and electronic noise is itself a random (exponential) intensity.
    const double noise = noise_intensity * SpeckleIntensityFactor(*rng);
    const double level = IntensityToDb(echo + noise) + tvg_db[k];
    levels[k] = static_cast<float>(level);
    codes[k] = eight_bit ? QuantiseTo8Bit(level, signal.quantisation)
                         : QuantiseTo16Bit(level, signal.quantisation);
  }
}

}  // namespace bathyray
