#include "dynamics_client/dataset/dataset_config.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "dynamics_client/dataset/world_generator.h"
#include "dynamics_client/sensors/sensor_presets.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

bool IsFileSafeName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string Resolve(const std::string& dir, const std::string& name) {
  const std::filesystem::path path(name);
  return path.is_absolute() ? name : (std::filesystem::path(dir) / path).lexically_normal().string();
}

}  // namespace

std::string DefaultDatasetVehicleFile() {
  return std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/remus100.yaml";
}

void ValidateDatasetConfig(const v1::DatasetConfig& config, const std::string& source) {
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(source + ": " + what);
  };
  if (config.samples() < 1) fail("samples must be >= 1, got " + std::to_string(config.samples()));
  if (config.sensors_size() == 0) fail("sensors: at least one rendered sensor is needed");
  if (!(config.step_s() >= 0.0) || config.step_s() > 0.1) {
    fail("step_s must be in (0, 0.1] (0 means 0.01), got " + std::to_string(config.step_s()));
  }
  std::set<std::string> names;
  for (int i = 0; i < config.sensors_size(); ++i) {
    const v1::SensorConfig& sensor = config.sensors(i);
    const std::string field = "sensors[" + std::to_string(i) + "]";
    if (!IsFileSafeName(sensor.name())) {
      fail(field + ".name '" + sensor.name() + "' must be 1-64 characters of [A-Za-z0-9_-]");
    }
    if (!names.insert(sensor.name()).second) fail(field + ".name '" + sensor.name() + "' is repeated");
    if (!(sensor.rate_hz() > 0.0) || !std::isfinite(sensor.rate_hz())) {
      fail(field + ".rate_hz must be > 0, got " + std::to_string(sensor.rate_hz()));
    }
    if (!sensor.has_side_scan() && !sensor.has_multibeam() && !sensor.has_camera() &&
        !sensor.has_echo_sounder()) {
      fail(field + " ('" + sensor.name() +
           "'): datasets fly rendered sensors only (side_scan, multibeam, camera, echo_sounder)");
    }
  }
  const v1::DatasetOutput& out = config.output();
  if (out.side_scan_bits() != 0 && out.side_scan_bits() != 8 && out.side_scan_bits() != 16) {
    fail("output.side_scan_bits must be 8 or 16, got " + std::to_string(out.side_scan_bits()));
  }
  if ((out.side_scan_min_db() != 0.0 || out.side_scan_max_db() != 0.0) &&
      !(out.side_scan_min_db() < out.side_scan_max_db())) {
    fail("output.side_scan_min_db must be < side_scan_max_db, got " +
         std::to_string(out.side_scan_min_db()) + " and " + std::to_string(out.side_scan_max_db()));
  }
}

double SwathHalfWidthM(const v1::DatasetConfig& config) {
  double reach_m = 0.0;
  for (const v1::SensorConfig& sensor : config.sensors()) {
    if (sensor.has_side_scan()) reach_m = std::max(reach_m, sensor.side_scan().max_range_m());
    if (sensor.has_multibeam()) {
      reach_m = std::max(reach_m, sensor.multibeam().max_range_m() *
                                      std::sin(0.5 * sensor.multibeam().swath_angle_rad()));
    }
  }
  return reach_m;
}

DatasetSetup LoadDatasetSetup(const std::string& config_path) {
  DatasetSetup setup;
  setup.config_path = config_path;
  std::filesystem::path config_dir = std::filesystem::path(config_path).parent_path();
  if (config_dir.empty()) config_dir = std::filesystem::path(".");
  setup.config_dir = config_dir.string();
  LoadMessageFile(config_path, &setup.config);
  v1::DatasetConfig& config = setup.config;
  for (v1::SensorConfig& sensor : *config.mutable_sensors()) {
    try {
      sensor = ApplyPreset(sensor);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(config_path + ": " + e.what());
    }
  }
  ValidateDatasetConfig(config, config_path);
  ValidateDatasetWorldConfig(config, config_path);
  for (v1::SensorConfig& sensor : *config.mutable_sensors()) {
    if (sensor.has_side_scan()) sensor.mutable_side_scan()->set_ground_truth(true);
    if (sensor.has_camera()) {
      sensor.mutable_camera()->set_want_mask(true);
      sensor.mutable_camera()->set_want_depth(true);
      sensor.mutable_camera()->set_want_timing(false);
      if (config.output().camera_encoding() != v1::IMAGE_ENCODING_UNSPECIFIED) {
        sensor.mutable_camera()->set_encoding(config.output().camera_encoding());
      }
    }
  }
  const std::string vehicle_file = config.vehicle_file().empty()
                                       ? DefaultDatasetVehicleFile()
                                       : Resolve(setup.config_dir, config.vehicle_file());
  try {
    LoadMessageFile(vehicle_file, &setup.vehicle);
  } catch (const std::exception& e) {
    throw std::runtime_error(config_path + ": vehicle_file: " + e.what());
  }
  const std::string catalogue_file = CataloguePath(config, setup.config_dir);
  setup.catalogue = LoadObjectCatalogue(catalogue_file);
  for (int i = 0; i < config.objects().classes_size(); ++i) {
    const std::string& name = config.objects().classes(i).class_name();
    bool known = false;
    for (const v1::CatalogueObject& object : setup.catalogue.spec.objects()) known |= object.class_name() == name;
    if (!known) {
      throw std::runtime_error(config_path + ": objects.classes[" + std::to_string(i) +
                               "].class_name '" + name + "' is not in the catalogue " + catalogue_file);
    }
  }
  return setup;
}

}  // namespace bathyray
