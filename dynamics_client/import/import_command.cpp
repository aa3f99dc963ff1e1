#include "dynamics_client/import/import_command.h"

#include <cstdio>
#include <stdexcept>

#include "dynamics_client/import/import_result.h"
#include "dynamics_client/import/neptune_import.h"

namespace bathyray {

ImportCommand::ImportCommand(CLI::App& app) {
  import_ = app.add_subcommand("import", "convert NEPTUNE or SubSim files to Bathyray files");
  import_->require_subcommand(1);
  neptune_ = import_->add_subcommand(
      "neptune", "a NEPTUNE project folder and/or .MON, .UUV, .DYN files");
  neptune_->add_option("paths", neptune_paths_, "project folder(s) or files")
      ->required()->check(CLI::ExistingPath);
  neptune_->add_option("--out", out_dir_, "output folder")->required();
  neptune_->add_option("--mass-kg", mass_kg_,
                       "rigid-body mass in Mf (default: w / g; URIS: 30)");
  neptune_->add_option("--inertia-kgm2", neptune_options_.inertia_kgm2,
                       "rigid-body inertia Ixx Iyy Izz (or 9 values) in Mf (URIS: 0.27 0.27 0.27)")
      ->expected(3, 9)->delimiter(',');
  neptune_->add_option("--gravity", neptune_options_.gravity_mps2, "g for mass = w / g, m/s^2")
      ->capture_default_str()->check(CLI::PositiveNumber);
  neptune_->add_option("--neptune-torque", torque_,
                       "CQ reading: auto (moment about the CG when PA is perpendicular to O, "
                       "reaction torque when parallel) or reaction")
      ->capture_default_str()->check(CLI::IsMember({"auto", "reaction"}));
  neptune_->add_option("--sonar-rate-hz", neptune_options_.sonar_rate_hz, "rate of the range sonars")
      ->capture_default_str()->check(CLI::PositiveNumber);
  subsim_ = import_->add_subcommand("subsim", "a SubSim simulation file (.sub)");
  subsim_->add_option("file", sub_path_, "the .sub file")->required()->check(CLI::ExistingFile);
  subsim_->add_option("--out", out_dir_, "output folder")->required();
  subsim_->add_option("--sensor-rate-hz", subsim_options_.sensor_rate_hz, "rate of the sensors")
      ->capture_default_str()->check(CLI::PositiveNumber);
  subsim_->add_option("--psd-range-m", subsim_options_.psd_max_range_m, "range of PSDs, m")
      ->capture_default_str()->check(CLI::PositiveNumber);
}

int ImportCommand::Run() {
  ImportResult result;
  if (neptune_->parsed()) {
    NeptuneOptions options = neptune_options_;
    if (mass_kg_ != 0.0) {
      if (!(mass_kg_ > 0.0)) throw std::invalid_argument("--mass-kg must be > 0");
      options.mass_kg = mass_kg_;
    }
    if (!options.inertia_kgm2.empty() && options.inertia_kgm2.size() != 3 &&
        options.inertia_kgm2.size() != 9) {
      throw std::invalid_argument("--inertia-kgm2 takes 3 or 9 values");
    }
    options.torque = torque_ == "reaction" ? NeptuneOptions::Torque::kReaction
                                           : NeptuneOptions::Torque::kAuto;
    try {
      result = ImportNeptune(neptune_paths_, options);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());  // malformed input: exit code 2
    }
  } else {
    try {
      result = ImportSubSim(sub_path_, subsim_options_);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());
    }
  }
  WriteImport(result, out_dir_);
  std::printf("dynamics_client import: %s -> %s\n", result.scenario.name().c_str(), out_dir_.c_str());
  for (const std::string& f : result.vehicle_files) std::printf("  vehicle   %s\n", f.c_str());
  if (!result.scene_file.empty()) std::printf("  scene     %s\n", result.scene_file.c_str());
  for (const ImportedFile& f : result.files) std::printf("  file      %s\n", f.path.c_str());
  std::printf("  scenario  scenario.json (run --scenario %s/scenario.json)\n", out_dir_.c_str());
  std::printf("%s", result.report.Format().c_str());
  std::printf("  report    import_report.txt\n");
  return 0;
}

}  // namespace bathyray
