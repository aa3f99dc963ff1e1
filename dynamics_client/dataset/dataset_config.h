// A dataset config file (DatasetConfig of proto/bathyray/v1/dataset.proto, YAML or
// JSON) read and checked before anything is generated, with the files it names: the
// vehicle and the object catalogue.
#pragma once

#include <string>

#include "bathyray/v1/dataset.pb.h"
#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/dataset/object_catalogue.h"

namespace bathyray {

struct DatasetSetup {
  v1::DatasetConfig config;
  std::string config_path;
  std::string config_dir;  // files named by the config are relative to it
  v1::VehicleSpec vehicle;
  LoadedCatalogue catalogue;
};

// The shipped vehicle (REMUS 100) used when the config names none.
std::string DefaultDatasetVehicleFile();

// Reads and validates the config; the sensors get the ground truth the labels need
// (side-scan ground_truth, camera want_mask and want_depth). Throws std::runtime_error
// naming the file and the field.
DatasetSetup LoadDatasetSetup(const std::string& config_path);

// Checks a config in memory (the sensors, output and counts; the world generator checks
// its own parts). `source` names it in errors.
void ValidateDatasetConfig(const v1::DatasetConfig& config, const std::string& source);

// The widest horizontal side-scan or multibeam reach of the config's sensors, metres;
// 0 when it has neither.
double SwathHalfWidthM(const v1::DatasetConfig& config);

}  // namespace bathyray
