#include "render_server/service/request_validation.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "proto/checks.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/echo_sounder.h"
#include "render_server/acoustic/imaging_sonar.h"
#include "render_server/acoustic/multibeam.h"
#include "render_server/acoustic/range_bins.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/camera/camera_params.h"
#include "render_server/camera/jerlov_water.h"
#include "render_server/acoustic/sonar_signal.h"

namespace bathyray {
namespace {

std::string Join(std::string_view prefix, std::string_view name) {
  std::string out(prefix);
  if (!out.empty()) out += '.';
  out += name;
  return out;
}

grpc::Status Invalid(const std::string& message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, message);
}

template <typename T>
std::string Describe(const std::string& field, const char* rule, T value) {
  return CheckMessage(field, rule, value);
}

}  // namespace

grpc::Status ValidateFrameContext(const v1::FrameContext& context, std::string_view field) {
  if (context.scene_id().empty()) return Invalid(Join(field, "scene_id must be set"));
  const std::string pose_field = Join(field, "vehicle_pose_ned");
  if (!context.has_vehicle_pose_ned()) return Invalid(pose_field + " must be set");
  const std::string error = ValidatePose(context.vehicle_pose_ned(), pose_field);
  if (!error.empty()) return Invalid(error);
  if (!std::isfinite(context.t_s())) return Invalid(Describe(Join(field, "t_s"), "must be finite", context.t_s()));
  return grpc::Status::OK;
}

grpc::Status ValidateEchoSounderSpec(const v1::EchoSounderSpec& spec, const ServiceLimits& limits,
                                     std::string_view field) {
  const std::string mount = Join(field, "mount_body");
  if (!spec.has_mount_body()) return Invalid(mount + " must be set");
  std::string error = ValidatePose(spec.mount_body(), mount);
  if (!error.empty()) return Invalid(error);

  const double half_angle = spec.cone_half_angle_rad();
  if (!(half_angle > 0.0 && half_angle < std::numbers::pi / 2)) {
    return Invalid(Describe(Join(field, "cone_half_angle_rad"), "must be in (0, pi/2)", half_angle));
  }
  const double max_range = spec.max_range_m();
  if (!(max_range > 0.0) || !std::isfinite(max_range)) {
    return Invalid(Describe(Join(field, "max_range_m"), "must be > 0", max_range));
  }
  if (max_range > limits.max_range_m) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        Describe(Join(field, "max_range_m"),
                                 ("must be <= " + std::to_string(limits.max_range_m)).c_str(),
                                 max_range));
  }
  const double resolution = spec.range_resolution_m();
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    return Invalid(Describe(Join(field, "range_resolution_m"), "must be > 0", resolution));
  }
  const double bins = RangeBinCount(max_range, resolution);
  if (!(bins >= 1.0)) {  // e.g. max_range_m 1e-300: zero bins leave the echo envelope empty
    std::ostringstream os;
    os << Join(field, "range_resolution_m") << " " << resolution << " gives no range bin for max_range_m "
       << max_range;
    return Invalid(os.str());
  }
  if (bins > limits.max_range_bins) {
    std::ostringstream os;
    os << Join(field, "range_resolution_m") << " " << resolution << " gives " << bins
       << " range bins for max_range_m " << max_range << "; the limit is " << limits.max_range_bins;
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, os.str());
  }
  if (spec.ray_count() > limits.max_rays_per_request) {
    std::ostringstream os;
    os << Join(field, "ray_count") << " " << spec.ray_count() << " exceeds the limit of "
       << limits.max_rays_per_request << " rays per request";
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, os.str());
  }
  const double noise = spec.range_noise_stddev_m();
  if (!(noise >= 0.0) || !std::isfinite(noise)) {
    return Invalid(Describe(Join(field, "range_noise_stddev_m"), "must be >= 0", noise));
  }
  const double sound_speed = spec.sound_speed_mps();
  if (!std::isfinite(sound_speed) || (sound_speed != 0.0 && !(sound_speed >= 1000.0 && sound_speed <= 2000.0))) {
    return Invalid(Describe(Join(field, "sound_speed_mps"), "must be 0 (default 1500) or in [1000, 2000]",
                            sound_speed));
  }
  return grpc::Status::OK;
}

grpc::Status ValidateEchoSounderRequest(const v1::EchoSounderRequest& request,
                                        const ServiceLimits& limits, std::string_view field) {
  if (!request.has_context()) return Invalid(Join(field, "context must be set"));
  grpc::Status status = ValidateFrameContext(request.context(), Join(field, "context"));
  if (!status.ok()) return status;
  if (!request.has_spec()) return Invalid(Join(field, "spec must be set"));
  return ValidateEchoSounderSpec(request.spec(), limits, Join(field, "spec"));
}

namespace {

grpc::Status Exhausted(const std::string& message) {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, message);
}

grpc::Status CheckRange(const std::string& field, double max_range_m, const ServiceLimits& limits) {
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) {
    return Invalid(Describe(field, "must be > 0", max_range_m));
  }
  if (max_range_m > limits.max_range_m) {
    return Exhausted(Describe(field, ("must be <= " + std::to_string(limits.max_range_m)).c_str(),
                              max_range_m));
  }
  return grpc::Status::OK;
}

grpc::Status CheckSonarCommon(const v1::BeamPatternSpec& along, const v1::BeamPatternSpec& across,
                              const v1::SonarSignalSpec& signal, std::string_view field) {
  std::string error = ValidateBeamPatternSpec(along, Join(field, "along_track"));
  if (error.empty()) error = ValidateBeamPatternSpec(across, Join(field, "across_track"));
  if (error.empty()) error = ValidateSonarSignalSpec(signal, Join(field, "signal"));
  return error.empty() ? grpc::Status::OK : Invalid(error);
}

// range_resolution_m > 0 giving at least one bin and at most the limit; *bins the count.
grpc::Status CheckRangeBins(const std::string& f, double max_range_m, double resolution_m,
                            const ServiceLimits& limits, double* bins) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return Invalid(Describe(Join(f, "range_resolution_m"), "must be > 0", resolution_m));
  }
  *bins = RangeBinCount(max_range_m, resolution_m);
  if (!(*bins >= 1.0)) {
    std::ostringstream os;
    os << Join(f, "range_resolution_m") << " " << resolution_m << " gives no range bin for max_range_m "
       << max_range_m;
    return Invalid(os.str());
  }
  if (*bins > limits.max_range_bins) {
    std::ostringstream os;
    os << Join(f, "range_resolution_m") << " " << resolution_m << " gives " << *bins
       << " range bins; the limit is " << limits.max_range_bins;
    return Exhausted(os.str());
  }
  return grpc::Status::OK;
}

grpc::Status CheckTransducer(const v1::SideScanTransducer& t, std::string_view field) {
  std::string error = ValidateVector3(t.position_body_m(), Join(field, "position_body_m"));
  if (!error.empty()) return Invalid(error);
  const double d = t.depression_angle_rad();
  if (!(d >= 0.0 && d < std::numbers::pi / 2)) {
    return Invalid(Describe(Join(field, "depression_angle_rad"), "must be in [0, pi/2)", d));
  }
  return grpc::Status::OK;
}

}  // namespace

grpc::Status ValidateSideScanRequest(const v1::SideScanRequest& request, const ServiceLimits& limits,
                                     std::string_view field) {
  if (!request.has_context()) return Invalid(Join(field, "context must be set"));
  grpc::Status status = ValidateFrameContext(request.context(), Join(field, "context"));
  if (!status.ok()) return status;
  const v1::SideScanSpec& spec = request.spec();
  const std::string f = Join(field, "spec");
  if (!request.has_spec()) return Invalid(f + " must be set");
  if (!(status = CheckTransducer(spec.port(), Join(f, "port"))).ok()) return status;
  if (!(status = CheckTransducer(spec.starboard(), Join(f, "starboard"))).ok()) return status;
  if (!(status = CheckRange(Join(f, "max_range_m"), spec.max_range_m(), limits)).ok()) return status;
  if (spec.samples_per_channel() == 0) return Invalid(Join(f, "samples_per_channel must be >= 1"));
  if (spec.samples_per_channel() > limits.max_range_bins) {
    std::ostringstream os;
    os << Join(f, "samples_per_channel") << " " << spec.samples_per_channel()
       << " exceeds the limit of " << limits.max_range_bins;
    return Exhausted(os.str());
  }
  if (!(status = CheckSonarCommon(spec.along_track(), spec.across_track(), spec.signal(), f)).ok()) {
    return status;
  }
  const uint64_t rays = SideScanRayBudget(spec.rays_per_sample(), spec.samples_per_channel());
  if (rays > limits.max_rays_per_request) {
    std::ostringstream os;
    os << Join(f, "rays_per_sample") << " " << spec.rays_per_sample() << " x samples_per_channel "
       << spec.samples_per_channel() << " needs up to " << rays << " rays; the limit is "
       << limits.max_rays_per_request;
    return Exhausted(os.str());
  }
  return grpc::Status::OK;
}

grpc::Status ValidateMultibeamRequest(const v1::MultibeamRequest& request,
                                      const ServiceLimits& limits, std::string_view field) {
  if (!request.has_context()) return Invalid(Join(field, "context must be set"));
  grpc::Status status = ValidateFrameContext(request.context(), Join(field, "context"));
  if (!status.ok()) return status;
  const v1::MultibeamSpec& spec = request.spec();
  const std::string f = Join(field, "spec");
  if (!request.has_spec()) return Invalid(f + " must be set");
  if (!spec.has_mount_body()) return Invalid(Join(f, "mount_body") + " must be set");
  std::string error = ValidatePose(spec.mount_body(), Join(f, "mount_body"));
  if (!error.empty()) return Invalid(error);
  if (spec.beam_count() == 0) return Invalid(Join(f, "beam_count must be >= 1"));
  if (spec.beam_count() > limits.max_beams) {
    std::ostringstream os;
    os << Join(f, "beam_count") << " " << spec.beam_count() << " exceeds the limit of "
       << limits.max_beams;
    return Exhausted(os.str());
  }
  if (!(spec.swath_angle_rad() > 0.0 && spec.swath_angle_rad() < std::numbers::pi)) {
    return Invalid(Describe(Join(f, "swath_angle_rad"), "must be in (0, pi)", spec.swath_angle_rad()));
  }
  const std::optional<bool> equidistant = IsEquidistantSpacing(spec.spacing());
  if (!equidistant) {
    return Invalid(Describe(Join(f, "spacing"), "must be equiangular or equidistant",
                            static_cast<int>(spec.spacing())));
  }
  if (*equidistant && spec.swath_angle_rad() >= 3.0) {
    return Invalid(Describe(Join(f, "swath_angle_rad"), "must be < 3 rad for equidistant spacing",
                            spec.swath_angle_rad()));
  }
  if (!(status = CheckRange(Join(f, "max_range_m"), spec.max_range_m(), limits)).ok()) return status;
  double bins = 0.0;
  status = CheckRangeBins(f, spec.max_range_m(), spec.range_resolution_m(), limits, &bins);
  if (!status.ok()) return status;
  if (spec.water_column() && bins * spec.beam_count() > limits.max_image_cells) {
    std::ostringstream os;
    os << Join(f, "water_column") << ": " << spec.beam_count() << " beams x " << bins
       << " bins exceeds the limit of " << limits.max_image_cells << " cells";
    return Exhausted(os.str());
  }
  const uint64_t rays = static_cast<uint64_t>(spec.beam_count()) *
                        (spec.rays_per_beam() == 0 ? kDefaultRaysPerBeam : spec.rays_per_beam());
  if (spec.rays_per_beam() == 1) return Invalid(Join(f, "rays_per_beam must be 0 (16) or >= 2"));
  if (rays > limits.max_rays_per_request) {
    std::ostringstream os;
    os << Join(f, "rays_per_beam") << " x beam_count needs " << rays << " rays; the limit is "
       << limits.max_rays_per_request;
    return Exhausted(os.str());
  }
  return CheckSonarCommon(spec.along_track(), spec.across_track(), spec.signal(), f);
}

namespace {

// What the FLS and the scanning head share: one beam's patterns and rays, the range
// bins, the gain and the signal; `beams` beams of `bins` cells each.
grpc::Status CheckImagingBeams(const v1::BeamPatternSpec& horizontal,
                               const v1::BeamPatternSpec& vertical, uint32_t elevation_rays,
                               uint32_t azimuth_rays, double max_range_m, double resolution_m,
                               double gain_db, const v1::SonarSignalSpec& signal, uint32_t beams,
                               const ServiceLimits& limits, const std::string& f) {
  grpc::Status status = CheckRange(Join(f, "max_range_m"), max_range_m, limits);
  if (!status.ok()) return status;
  double bins = 0.0;
  status = CheckRangeBins(f, max_range_m, resolution_m, limits, &bins);
  if (!status.ok()) return status;
  if (bins * beams > static_cast<double>(limits.max_image_cells)) {
    std::ostringstream os;
    os << f << ": " << beams << " beams x " << bins << " bins exceeds the limit of "
       << limits.max_image_cells << " cells";
    return Exhausted(os.str());
  }
  if (elevation_rays == 1 || elevation_rays > kMaxElevationRays) {
    return Invalid(Describe(Join(f, "elevation_rays"), "must be 0 (64) or in 2 .. 4096",
                            elevation_rays));
  }
  if (azimuth_rays > 256) {
    return Invalid(Describe(Join(f, "azimuth_rays"), "must be 0 (1) or in 1 .. 256", azimuth_rays));
  }
  const double rays = static_cast<double>(beams) * AzimuthRaysOf(azimuth_rays) *
                      (ElevationRaysOf(elevation_rays) + 1.0);
  if (rays > limits.max_rays_per_request) {
    std::ostringstream os;
    os << Join(f, "elevation_rays") << " + 1 x azimuth_rays x beams needs " << rays
       << " rays; the limit is " << limits.max_rays_per_request;
    return Exhausted(os.str());
  }
  if (!std::isfinite(gain_db)) return Invalid(Describe(Join(f, "gain_db"), "must be finite", gain_db));
  std::string error = ValidateBeamPatternSpec(horizontal, Join(f, "horizontal"));
  if (error.empty()) error = ValidateBeamPatternSpec(vertical, Join(f, "vertical"));
  if (error.empty()) error = ValidateSonarSignalSpec(signal, Join(f, "signal"));
  return error.empty() ? grpc::Status::OK : Invalid(error);
}

// The context, the spec's presence and its mount_body; *spec_field gets "FIELD.spec".
template <typename Request>
grpc::Status CheckImagingFrame(const Request& request, std::string_view field,
                               std::string* spec_field) {
  if (!request.has_context()) return Invalid(Join(field, "context must be set"));
  grpc::Status status = ValidateFrameContext(request.context(), Join(field, "context"));
  if (!status.ok()) return status;
  *spec_field = Join(field, "spec");
  if (!request.has_spec()) return Invalid(*spec_field + " must be set");
  const std::string mount = Join(*spec_field, "mount_body");
  if (!request.spec().has_mount_body()) return Invalid(mount + " must be set");
  const std::string error = ValidatePose(request.spec().mount_body(), mount);
  return error.empty() ? grpc::Status::OK : Invalid(error);
}

}  // namespace

grpc::Status ValidateImagingSonarRequest(const v1::ImagingSonarRequest& request,
                                         const ServiceLimits& limits, std::string_view field) {
  std::string f;
  const grpc::Status status = CheckImagingFrame(request, field, &f);
  if (!status.ok()) return status;
  const v1::ImagingSonarSpec& spec = request.spec();
  if (spec.beam_count() == 0) return Invalid(Join(f, "beam_count must be >= 1"));
  if (spec.beam_count() > limits.max_beams) {
    std::ostringstream os;
    os << Join(f, "beam_count") << " " << spec.beam_count() << " exceeds the limit of "
       << limits.max_beams;
    return Exhausted(os.str());
  }
  const double aperture = spec.horizontal_aperture_rad();
  if (!(aperture > 0.0 && aperture < std::numbers::pi)) {
    return Invalid(Describe(Join(f, "horizontal_aperture_rad"), "must be in (0, pi)", aperture));
  }
  return CheckImagingBeams(spec.horizontal(), spec.vertical(), spec.elevation_rays(),
                           spec.azimuth_rays(), spec.max_range_m(), spec.range_resolution_m(),
                           spec.gain_db(), spec.signal(), spec.beam_count(), limits, f);
}

grpc::Status ValidateScanningSonarRequest(const v1::ScanningSonarRequest& request,
                                          const ServiceLimits& limits, std::string_view field) {
  std::string f;
  const grpc::Status status = CheckImagingFrame(request, field, &f);
  if (!status.ok()) return status;
  const v1::ScanningSonarSpec& spec = request.spec();
  const double step = spec.step_angle_rad();
  if (!(step > 0.0 && step <= std::numbers::pi)) {
    return Invalid(Describe(Join(f, "step_angle_rad"), "must be in (0, pi]", step));
  }
  if (!std::isfinite(spec.sector_start_rad())) {
    return Invalid(Describe(Join(f, "sector_start_rad"), "must be finite", spec.sector_start_rad()));
  }
  const double sector = spec.sector_width_rad();
  if (!(sector >= 0.0) || !std::isfinite(sector)) {
    return Invalid(Describe(Join(f, "sector_width_rad"), "must be >= 0 (0: continuous)", sector));
  }
  const double tilt = spec.beam_tilt_rad();
  if (!(std::abs(tilt) < std::numbers::pi / 2)) {
    return Invalid(Describe(Join(f, "beam_tilt_rad"), "must be in (-pi/2, pi/2)", tilt));
  }
  const double snr = spec.detection_snr_db();
  if (!std::isfinite(snr)) return Invalid(Describe(Join(f, "detection_snr_db"), "must be finite", snr));
  return CheckImagingBeams(spec.horizontal(), spec.vertical(), spec.elevation_rays(),
                           spec.azimuth_rays(), spec.max_range_m(), spec.range_resolution_m(),
                           spec.gain_db(), spec.signal(), 1, limits, f);
}

namespace {

// Largest image side: the distortion view may be up to twice as large, within
// llvmpipe's 16384-pixel render-buffer limit.
constexpr uint32_t kMaxCameraSidePx = 8192;

bool Finite(double v) { return std::isfinite(v); }

grpc::Status CheckLamp(const v1::CameraLamp& lamp, const std::string& f) {
  std::string error = ValidateVector3(lamp.position_body_m(), Join(f, "position_body_m"));
  if (error.empty()) error = ValidateVector3(lamp.direction_body(), Join(f, "direction_body"));
  if (!error.empty()) return Invalid(error);
  const v1::Vector3& d = lamp.direction_body();
  if (d.x() == 0 && d.y() == 0 && d.z() == 0) return Invalid(Join(f, "direction_body must not be zero"));
  const double cone = lamp.cone_half_angle_rad();
  if (!(cone > 0.0 && cone <= std::numbers::pi / 2)) {
    return Invalid(Describe(Join(f, "cone_half_angle_rad"), "must be in (0, pi/2]", cone));
  }
  if (!(lamp.intensity() > 0.0) || !Finite(lamp.intensity())) {
    return Invalid(Describe(Join(f, "intensity"), "must be > 0", lamp.intensity()));
  }
  return grpc::Status::OK;
}

// CameraSpec.exposure: each field in its range, 0 meaning the default where it may.
grpc::Status CheckExposure(const v1::CameraExposure& e, const std::string& f) {
  if (!v1::ExposureMode_IsValid(e.mode())) {
    return Invalid(Describe(Join(f, "mode"), "must be AUTO or MANUAL", e.mode()));
  }
  struct Range {
    const char* name;
    double value, lo, hi;
    bool lo_open, zero_ok;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const bool manual = e.mode() == v1::EXPOSURE_MODE_MANUAL;
  const Range ranges[] = {
      {"exposure_time_s", e.exposure_time_s(), 0.0, inf, true, !manual},
      {"f_number", e.f_number(), 0.0, inf, true, true},
      {"gain", e.gain(), 1.0, inf, false, true},
      {"full_well_e", e.full_well_e(), 0.0, inf, true, true},
      {"read_noise_e", e.read_noise_e(), 0.0, inf, false, true},
      {"gamma", e.gamma(), 1.0, inf, false, true},
      {"responsivity_e", e.responsivity_e(), 0.0, inf, true, true},
      {"target_mean", e.target_mean(), 0.0, 1.0, true, true},
      {"max_exposure_time_s", e.max_exposure_time_s(), 0.0, inf, true, true},
      {"min_exposure_time_s", e.min_exposure_time_s(), 0.0, inf, true, true},
      {"max_gain", e.max_gain(), 1.0, inf, false, true},
      {"clip_fraction", e.clip_fraction(), 0.0, 0.5, true, true},
  };
  for (const Range& r : ranges) {
    if (r.zero_ok && r.value == 0.0) continue;
    const bool above = r.lo_open ? r.value > r.lo : r.value >= r.lo;
    if (!above || !(r.value < r.hi) || !Finite(r.value)) {
      std::ostringstream os;
      os << "must be in " << (r.lo_open ? "(" : "[") << r.lo << ", " << r.hi << ")"
         << (r.zero_ok ? " (0 means the default)" : "");
      return Invalid(Describe(Join(f, r.name), os.str().c_str(), r.value));
    }
  }
  const double t_min = e.min_exposure_time_s() == 0.0 ? 1e-5 : e.min_exposure_time_s();
  const double t_max = e.max_exposure_time_s() == 0.0 ? 0.02 : e.max_exposure_time_s();
  if (!manual && t_min > t_max) {
    return Invalid(Describe(Join(f, "min_exposure_time_s"), "must be <= max_exposure_time_s", t_min));
  }
  return grpc::Status::OK;
}

}  // namespace

grpc::Status ValidateCameraRequest(const v1::CameraRequest& request, const ServiceLimits& limits,
                                   std::string_view field) {
  if (!request.has_context()) return Invalid(Join(field, "context must be set"));
  grpc::Status status = ValidateFrameContext(request.context(), Join(field, "context"));
  if (!status.ok()) return status;
  const std::string f = Join(field, "spec");
  if (!request.has_spec()) return Invalid(f + " must be set");
  const v1::CameraSpec& spec = request.spec();
  if (!spec.has_mount_body()) return Invalid(Join(f, "mount_body") + " must be set");
  std::string error = ValidatePose(spec.mount_body(), Join(f, "mount_body"));
  if (!error.empty()) return Invalid(error);

  if (spec.width_px() == 0) return Invalid(Join(f, "width_px must be >= 1"));
  if (spec.height_px() == 0) return Invalid(Join(f, "height_px must be >= 1"));
  const uint64_t pixels = static_cast<uint64_t>(spec.width_px()) * spec.height_px();
  if (pixels > limits.max_camera_pixels) {
    std::ostringstream os;
    os << Join(f, "width_px") << " x height_px = " << spec.width_px() << " x " << spec.height_px()
       << " = " << pixels << " pixels exceeds the limit of " << limits.max_camera_pixels;
    return Exhausted(os.str());
  }
  if (spec.width_px() > kMaxCameraSidePx || spec.height_px() > kMaxCameraSidePx) {
    std::ostringstream os;
    os << Join(f, "width_px") << " / height_px " << spec.width_px() << " x " << spec.height_px()
       << ": each side must be <= " << kMaxCameraSidePx;
    return Exhausted(os.str());
  }
  const bool no_intrinsics =
      spec.fx_px() == 0 && spec.fy_px() == 0 && spec.cx_px() == 0 && spec.cy_px() == 0;
  if (no_intrinsics) {
    const double fov = spec.horizontal_fov_deg();
    if (!(fov > 0.0 && fov < 170.0)) {
      return Invalid(Describe(Join(f, "horizontal_fov_deg"),
                              "must be in (0, 170) when fx_px, fy_px, cx_px, cy_px are all 0", fov));
    }
  } else {
    if (!(spec.fx_px() > 0.0) || !Finite(spec.fx_px())) {
      return Invalid(Describe(Join(f, "fx_px"), "must be > 0", spec.fx_px()));
    }
    if (!(spec.fy_px() > 0.0) || !Finite(spec.fy_px())) {
      return Invalid(Describe(Join(f, "fy_px"), "must be > 0", spec.fy_px()));
    }
    if (!Finite(spec.cx_px())) return Invalid(Describe(Join(f, "cx_px"), "must be finite", spec.cx_px()));
    if (!Finite(spec.cy_px())) return Invalid(Describe(Join(f, "cy_px"), "must be finite", spec.cy_px()));
  }
  if (!(spec.near_m() > 0.0) || !Finite(spec.near_m())) {
    return Invalid(Describe(Join(f, "near_m"), "must be > 0", spec.near_m()));
  }
  if (!(spec.far_m() > spec.near_m()) || !Finite(spec.far_m())) {
    return Invalid(Describe(Join(f, "far_m"), "must be finite and > near_m", spec.far_m()));
  }
  if (spec.far_m() > limits.max_range_m) {
    return Exhausted(Describe(Join(f, "far_m"),
                              ("must be <= " + std::to_string(limits.max_range_m)).c_str(),
                              spec.far_m()));
  }
  if (!ParseJerlovWater(spec.water_type())) {
    return Invalid(Join(f, "water_type") + " must be one of I, IA, IB, II, III, 1C, 3C, 5C, 7C, 9C, got \"" +
                   spec.water_type() + "\"");
  }
  if (spec.has_surface_irradiance() &&
      (!(spec.surface_irradiance() >= 0.0) || !Finite(spec.surface_irradiance()))) {
    return Invalid(Describe(Join(f, "surface_irradiance"), "must be >= 0", spec.surface_irradiance()));
  }
  if (spec.lamps_size() > kMaxCameraLamps) {
    std::ostringstream os;
    os << Join(f, "lamps") << " has " << spec.lamps_size() << " lamps; at most " << kMaxCameraLamps;
    return Invalid(os.str());
  }
  for (int i = 0; i < spec.lamps_size(); ++i) {
    status = CheckLamp(spec.lamps(i), Join(f, "lamps[" + std::to_string(i) + "]"));
    if (!status.ok()) return status;
  }
  const v1::CameraDistortion& d = spec.distortion();
  const std::pair<const char*, double> coefficients[] = {
      {"k1", d.k1()}, {"k2", d.k2()}, {"p1", d.p1()}, {"p2", d.p2()}, {"k3", d.k3()}};
  for (const auto& [name, value] : coefficients) {
    if (!Finite(value)) return Invalid(Describe(Join(Join(f, "distortion"), name), "must be finite", value));
  }
  const v1::CameraNoise& n = spec.noise();
  const std::string nf = Join(f, "noise");
  if (!(n.gain() >= 0.0) || !Finite(n.gain())) {
    return Invalid(Describe(Join(nf, "gain"), "must be >= 0 (0 means 1)", n.gain()));
  }
  if (!(n.gaussian_stddev_dn() >= 0.0) || !Finite(n.gaussian_stddev_dn())) {
    return Invalid(Describe(Join(nf, "gaussian_stddev_dn"), "must be >= 0", n.gaussian_stddev_dn()));
  }
  if (!(n.salt_pepper_fraction() >= 0.0 && n.salt_pepper_fraction() < 1.0)) {
    return Invalid(Describe(Join(nf, "salt_pepper_fraction"), "must be in [0, 1)", n.salt_pepper_fraction()));
  }
  if (!v1::ImageEncoding_IsValid(spec.encoding())) {
    return Invalid(Describe(Join(f, "encoding"), "must be RAW, PNG or JPEG", spec.encoding()));
  }
  if (spec.jpeg_quality() > 100) {
    return Invalid(Describe(Join(f, "jpeg_quality"), "must be in [1, 100] (0 means 90)", spec.jpeg_quality()));
  }
  if (spec.has_texture_contrast() &&
      !(spec.texture_contrast() >= 0.0 && spec.texture_contrast() < 1.0)) {
    return Invalid(Describe(Join(f, "texture_contrast"), "must be in [0, 1)", spec.texture_contrast()));
  }
  if (spec.shadow_map_px() != 0 && (spec.shadow_map_px() < 64 || spec.shadow_map_px() > 4096)) {
    return Invalid(Describe(Join(f, "shadow_map_px"), "must be in [64, 4096] (0 means 1024)",
                            spec.shadow_map_px()));
  }
  if (spec.has_exposure()) return CheckExposure(spec.exposure(), Join(f, "exposure"));
  return grpc::Status::OK;
}

}  // namespace bathyray
