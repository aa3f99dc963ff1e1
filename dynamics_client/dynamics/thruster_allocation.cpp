#include "dynamics_client/dynamics/thruster_allocation.h"

#include <sstream>
#include <stdexcept>

#include "dynamics_client/actuators/affine_thruster.h"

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

Vector6d TotalThrusterWrench(const VehicleModel& model, std::span<const double> rpm) {
  if (rpm.size() != model.thrusters.size()) {
    std::ostringstream os;
    os << "vehicle " << model.name << ": expected " << model.thrusters.size()
       << " thruster rpm values (model order), got " << rpm.size();
    throw std::invalid_argument(os.str());
  }
  Vector6d total = Vector6d::Zero();
  for (std::size_t i = 0; i < rpm.size(); ++i) total += ThrusterWrench(model.thrusters[i], rpm[i]);
  return total;
}

}  // namespace bathyray
