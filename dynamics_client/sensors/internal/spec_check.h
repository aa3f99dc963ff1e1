// Validation helpers shared by the internal sensors' constructors: each throws
// std::invalid_argument naming the field path and the offending value, e.g.
// "dvl.beam_angle_rad = 2: must be in (0, pi/2)".
#pragma once

#include <string>
#include <string_view>

#include "bathyray/v1/geometry.pb.h"
#include "proto/frames.h"

namespace bathyray::internal_sensors {

// Throws "<field> = <value>: <rule>" unless ok.
void Require(bool ok, std::string_view field, double value, std::string_view rule);

// Finite and >= 0.
void RequireNonNegative(std::string_view field, double value);
void RequireFinite(std::string_view field, double value);

// X_BS from a spec's mount_body: identity when unset, else the validated pose.
RigidTransform MountPose(bool has_mount, const v1::Pose& mount, std::string_view field);

// field + "." + name, for nested paths.
std::string Path(std::string_view field, std::string_view name);

}  // namespace bathyray::internal_sensors
