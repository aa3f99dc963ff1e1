#include "dynamics_client/sensors/internal/spec_check.h"

#include <stdexcept>

#include "proto/proto_conversions.h"

namespace bathyray::internal_sensors {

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
