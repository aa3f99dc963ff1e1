// S(r), the skew-symmetric matrix of the cross product: S(r) x = r x x (Fossen 2011
// eq. 2.10).
#pragma once

#include <Eigen/Core>

namespace bathyray {

inline Eigen::Matrix3d Skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d S;
  S << 0.0, -r.z(), r.y(),
       r.z(), 0.0, -r.x(),
       -r.y(), r.x(), 0.0;
  return S;
}

}  // namespace bathyray
