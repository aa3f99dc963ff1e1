// `run` on the originals: a SubSim .sub, a NEPTUNE project (folder, .MON, .UUV or .DYN)
// as the scenario, or a .DYN/.UUV as a vehicle file, converted in memory by the
// importers (neptune_import.h, subsim_import.h) and validated like any run. The import
// report is printed to stderr so that nothing unmapped passes unnoticed.
#pragma once

#include <string>

#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/import/import_result.h"
#include "dynamics_client/mission/run_setup.h"

namespace bathyray {

// True when LoadScenarioRun should import `path` instead of reading YAML/JSON.
bool IsImportableScenario(const std::string& path);

// Imports and builds the run; a .MON takes the .UUV files in its folder. Throws like
// LoadScenarioRun (file:line messages).
RunSetup LoadImportedRun(const std::string& path);

// The run of an ImportResult already in memory (scene contents included).
RunSetup RunSetupFromImport(const ImportResult& result, const std::string& source);

// A vehicle file: .DYN/.UUV through the NEPTUNE importer, anything else YAML/JSON.
v1::VehicleSpec LoadVehicleFileOrImport(const std::string& path);

}  // namespace bathyray
