// The y-up frames of VRML97 worlds (NEPTUNE's .MON topography and objects) and of
// SubSim (world and vehicle XML: gravity (0, -9.81, 0)), mapped onto Bathyray's NED world
// W and FRD body B by one proper rotation C (no mirroring, so meshes keep their winding):
//
//   north = x,  east = z,  down = -y          p_NED = C p_yup,  C = [1 0 0; 0 0 1; 0 -1 0]
//
// For a SubSim vehicle x is forward and y up, so z = x * y is starboard and the same C
// maps its body frame onto FRD: forward = x, starboard = z, down = -y. A vehicle at rest
// in SubSim's default attitude therefore heads north. y = 0 is the water surface.
// Rotations map as R_NED = C R_yup C^T.
#pragma once

#include <Eigen/Core>

namespace bathyray {

inline Eigen::Matrix3d NedFromYUp() {
  Eigen::Matrix3d C;
  C << 1, 0, 0,
       0, 0, 1,
       0, -1, 0;
  return C;
}

inline Eigen::Vector3d NedFromYUp(const Eigen::Vector3d& p_yup) { return NedFromYUp() * p_yup; }

}  // namespace bathyray
