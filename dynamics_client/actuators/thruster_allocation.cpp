#include "dynamics_client/actuators/thruster_allocation.h"

namespace bathyray {

Eigen::Matrix<double, 6, Eigen::Dynamic> ThrusterAllocationMatrix(const VehicleModel& model) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> B(6, static_cast<Eigen::Index>(model.thrusters.size()));
  for (std::size_t i = 0; i < model.thrusters.size(); ++i) {
    const ThrusterModel& t = model.thrusters[i];
    const Eigen::Index c = static_cast<Eigen::Index>(i);
    B.block<3, 1>(0, c) = t.direction_body;
    B.block<3, 1>(3, c) = t.position_body_m.cross(t.direction_body);
  }
  return B;
}

}  // namespace bathyray
