// The import half of `run` on the originals (dynamics_client/mission/imported_run.h): a
// SubSim .sub, a NEPTUNE project (folder, .MON, .UUV or .DYN) or a .DYN/.UUV vehicle
// file converted in memory into the messages the thin client flies. The import report
// is printed to stderr so that nothing unmapped passes unnoticed. dynamics_client-import
// answers with these (--emit-run, --emit-vehicle).
#pragma once

#include <string>

#include "bathyray/v1/imported_run.pb.h"
#include "dynamics_client/import/import_result.h"
#include "dynamics_client/mission/run_setup.h"

namespace bathyray {

// The messages of an ImportResult already in memory (scene contents included).
v1::ImportedRun ImportedRunFromResult(const ImportResult& result);

// The run of an ImportResult already in memory (RunSetupFromImportedRun).
RunSetup RunSetupFromImport(const ImportResult& result, const std::string& source);

// Imports `path` for a run; a .MON takes the .UUV files in its folder. Throws like the
// importers (file:line messages).
v1::ImportedRun ImportForRun(const std::string& path);

// A NEPTUNE .DYN/.UUV vehicle file, imported (report to stderr).
v1::VehicleSpec ImportVehicleForRun(const std::string& path);

}  // namespace bathyray
