#include "dynamics_client/sensors/internal/spec_check.h"

#include <cmath>
#include <stdexcept>

#include "dynamics_client/output/csv_writer.h"
#include "proto/proto_conversions.h"

namespace bathyray::internal_sensors {

void Require(bool ok, std::string_view field, double value, std::string_view rule) {
  if (ok) return;
  std::string message(field);
  message += " = ";
  message += FormatDouble(value);
  message += ": ";
  message += rule;
  throw std::invalid_argument(message);
}

void RequireNonNegative(std::string_view field, double value) {
  Require(std::isfinite(value) && value >= 0.0, field, value, "must be finite and >= 0");
}

void RequireFinite(std::string_view field, double value) {
  Require(std::isfinite(value), field, value, "must be finite");
}

RigidTransform MountPose(bool has_mount, const v1::Pose& mount, std::string_view field) {
  if (!has_mount) return RigidTransform::Identity();
  const std::string error = ValidatePose(mount, field);
  if (!error.empty()) throw std::invalid_argument(error);
  return ToEigen(mount);
}

std::string Path(std::string_view field, std::string_view name) {
  std::string path(field);
  path += '.';
  path += name;
  return path;
}

}  // namespace bathyray::internal_sensors
