#include "dynamics_client/sensors/internal/pressure_depth.h"

#include <algorithm>

#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {
namespace {

const v1::PressureDepthSpec& Checked(const v1::PressureDepthSpec& spec) {
  Require(v1::PressureDepthSpec::Output_IsValid(spec.output()), static_cast<double>(spec.output()),
          "pressure_depth.output", "unknown output", internal_sensors::kSpecCheck);
  RequireNonNegative(spec.water_density_kgpm3(), "pressure_depth.water_density_kgpm3",
                     internal_sensors::kSpecCheck);
  RequireNonNegative(spec.atmospheric_pressure_pa(), "pressure_depth.atmospheric_pressure_pa",
                     internal_sensors::kSpecCheck);
  return spec;
}

}  // namespace

PressureDepthSensor::PressureDepthSensor(const v1::PressureDepthSpec& spec, uint64_t seed)
    : X_BS_(internal_sensors::MountPose(Checked(spec).has_mount_body(), spec.mount_body(),
                                        "pressure_depth.mount_body")),
      output_(spec.output()),
      assumed_density_kgpm3_(spec.water_density_kgpm3()),
      atmospheric_pa_(spec.atmospheric_pressure_pa() > 0.0 ? spec.atmospheric_pressure_pa()
                                                           : kStandardAtmospherePa),
      error_(spec.error(), 1, seed, "pressure_depth.error") {}

bool PressureDepthSensor::Sample(const TrueMotion& motion, PressureDepthReading* out) {
  const Eigen::Vector3d p_WS_W = motion.p_WB_W_m + motion.q_WB * X_BS_.translation();
  const double depth_m = std::max(p_WS_W.z(), 0.0);
  double value = 0.0;
  if (output_ == v1::PressureDepthSpec::PRESSURE_PA) {
    value = atmospheric_pa_ + motion.water_density_kgpm3 * motion.gravity_mps2 * depth_m;
  } else {
    const double rho_assumed =
        assumed_density_kgpm3_ > 0.0 ? assumed_density_kgpm3_ : motion.water_density_kgpm3;
    value = motion.water_density_kgpm3 / rho_assumed * depth_m;
  }
  out->t_s = motion.t_s;
  out->valid = error_.Apply(motion.t_s, std::span<double>(&value, 1));
  out->value = value;
  return out->valid;
}

}  // namespace bathyray
