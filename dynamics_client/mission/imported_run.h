// `run` on the originals: a SubSim .sub, a NEPTUNE project (folder, .MON, .UUV or .DYN)
// as the scenario, or a .DYN/.UUV as a vehicle file. The importers (Coin, Assimp,
// OpenCV) live in the dynamics_client-import executable (proto/sibling_tool.h): it
// converts in memory and hands back the messages (ImportedRun, imported_run.proto),
// printing its import report to stderr so that nothing unmapped passes unnoticed; the
// run is then built and validated like any run.
//
// Errors: what the importer threw, with its type kept (std::invalid_argument for
// malformed input, std::runtime_error otherwise); std::runtime_error when the tool is
// missing or ends without an answer.
#pragma once

#include <string>

#include "bathyray/v1/imported_run.pb.h"
#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/mission/run_setup.h"

namespace bathyray {

// File kinds of the originals (by extension; a folder is a NEPTUNE project).
bool IsSubSimFile(const std::string& path);
bool IsNeptuneVehicleFile(const std::string& path);  // .DYN, .UUV
bool IsNeptunePath(const std::string& path);         // folder, .DYN, .UUV, .MON

// True when LoadScenarioRun should import `path` instead of reading YAML/JSON.
bool IsImportableScenario(const std::string& path);

// The run of imported messages (scene contents included); `source` names the input in
// validation errors.
RunSetup RunSetupFromImportedRun(const v1::ImportedRun& imported, const std::string& source);

// Imports through dynamics_client-import and builds the run; a .MON takes the .UUV files
// in its folder.
RunSetup LoadImportedRun(const std::string& path);

// A vehicle file: .DYN/.UUV through dynamics_client-import, anything else YAML/JSON.
v1::VehicleSpec LoadVehicleFileOrImport(const std::string& path);

// Rethrows a failure the tool reported, with its type.
[[noreturn]] void ThrowImportFailure(const v1::ImportFailure& failure);

}  // namespace bathyray
