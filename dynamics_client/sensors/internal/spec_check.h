// Validation helpers shared by the internal sensors' constructors. Their checks are the
// Require family of proto/checks.h in the wording kSpecCheck, std::invalid_argument
// naming the field path and the offending value, e.g.
// "dvl.beam_angle_rad = 2: must be in (0, pi/2)".
#pragma once

#include <string>
#include <string_view>

#include "bathyray/v1/geometry.pb.h"
#include "proto/checks.h"
#include "proto/frames.h"

namespace bathyray::internal_sensors {

// "FIELD = VALUE: RULE", VALUE as the shortest text that reads back the same.
inline constexpr CheckWording kSpecCheck = CheckWording::kValueIs;

// X_BS from a spec's mount_body: identity when unset, else the validated pose.
RigidTransform MountPose(bool has_mount, const v1::Pose& mount, std::string_view field);

// field + "." + name, for nested paths.
std::string Path(std::string_view field, std::string_view name);

}  // namespace bathyray::internal_sensors
