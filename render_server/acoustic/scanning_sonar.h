// A mechanically scanned head (MSIS; the profiler is the same head with a pencil beam):
// one beam per ping, rendered as one beam of the imaging sonar (imaging_sonar.h), at a
// head angle that the ping index sets, so every request is stateless. The profile point
// is the first bin whose noise-free echo stands detection_snr_db above the noise floor.
//
// Thread safety: any number of threads, each with its own ImagingScratch.
#pragma once

#include <cstdint>

#include "bathyray/v1/imaging_sonar.pb.h"
#include "render_server/acoustic/imaging_sonar.h"

namespace bathyray {

inline constexpr double kDefaultDetectionSnrDb = 10.0;

struct ScanningSonarParams {
  RigidTransform X_BS = RigidTransform::Identity();
  double step_angle_rad = 0.0;
  double sector_start_rad = 0.0;
  // 0: turning continuously.
  double sector_width_rad = 0.0;
  double beam_tilt_rad = 0.0;
  double detection_snr_db = kDefaultDetectionSnrDb;
  ImagingBeamParams beam;
};

ScanningSonarParams MakeScanningSonarParams(const v1::ScanningSonarSpec& spec);  // spec valid

// Head angle of ping `ping`, radians, wrapped to (-pi, pi]: start + ping step when
// turning continuously (sector 0 or >= 2 pi), else sweeping start .. start + n step and
// back (n = floor(sector / step), at least 1).
double ScanningHeadAngle(const ScanningSonarParams& params, uint64_t ping);

void RenderScanningSonar(const Scene& scene, const RigidTransform& X_WB,
                         const ScanningSonarParams& params, uint64_t ping, uint64_t seed,
                         double t_s, ImagingScratch* scratch, v1::ScanningSonarResult* result);

}  // namespace bathyray
