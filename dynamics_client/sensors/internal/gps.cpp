#include "dynamics_client/sensors/internal/gps.h"

#include <array>

#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {
namespace {

double CheckedDepth(const v1::GpsSpec& spec) {
  return RequireNonNegative(spec.max_fix_depth_m(), "gps.max_fix_depth_m",
                            internal_sensors::kSpecCheck);
}

}  // namespace

GpsSensor::GpsSensor(const v1::GpsSpec& spec, uint64_t seed)
    : X_BS_(internal_sensors::MountPose(spec.has_mount_body(), spec.mount_body(),
                                        "gps.mount_body")),
      max_fix_depth_m_(CheckedDepth(spec)),
      error_(spec.error(), 2, seed, "gps.error") {}

bool GpsSensor::Sample(const TrueMotion& motion, GpsReading* out) {
  const Eigen::Vector3d p_WS_W = motion.p_WB_W_m + motion.q_WB * X_BS_.translation();
  out->t_s = motion.t_s;
  out->fix = p_WS_W.z() <= max_fix_depth_m_;
  out->valid = false;
  out->x_m = p_WS_W.x();
  out->y_m = p_WS_W.y();
  if (!out->fix) return false;
  std::array<double, 2> values = {p_WS_W.x(), p_WS_W.y()};
  out->valid = error_.Apply(motion.t_s, values);
  out->x_m = values[0];
  out->y_m = values[1];
  return out->valid;
}

}  // namespace bathyray
