// `dynamics_client import neptune PROJECT_OR_FILES... --out DIR` and
// `dynamics_client import subsim FILE.sub --out DIR`: convert NEPTUNE and SubSim files to
// Bathyray vehicle, scene and scenario files (dynamics_client/import/), print the report
// of what did not map and write it to DIR/import_report.txt.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dynamics_client/import/neptune_dyn.h"
#include "dynamics_client/import/subsim_import.h"

namespace bathyray {

class ImportCommand {
 public:
  // Registers the `import` subcommand and its two subcommands on app.
  explicit ImportCommand(CLI::App& app);
  bool parsed() const { return import_->parsed(); }
  // Runs the parsed command; returns the exit code. Throws std::invalid_argument for bad
  // options and malformed or missing files (file:line messages), std::runtime_error when
  // the output cannot be written.
  int Run();

 private:
  CLI::App* import_ = nullptr;
  CLI::App* neptune_ = nullptr;
  CLI::App* subsim_ = nullptr;
  std::vector<std::string> neptune_paths_;
  std::string sub_path_;
  std::string out_dir_;
  NeptuneOptions neptune_options_;
  double mass_kg_ = 0.0;
  std::string torque_ = "auto";
  SubSimOptions subsim_options_;
};

}  // namespace bathyray
