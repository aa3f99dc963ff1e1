#include "proto/geodesy.h"

#include <proj.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "proto/frames.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"

namespace bathyray {

struct ProjTransform {
  PJ_CONTEXT* context = nullptr;
  PJ* transform = nullptr;

  ProjTransform() : context(proj_context_create()) {
    if (context == nullptr) throw std::runtime_error("PROJ: cannot create a context");
    proj_log_level(context, PJ_LOG_NONE);
  }
  ~ProjTransform() {
    proj_destroy(transform);
    proj_context_destroy(context);
  }
  ProjTransform(const ProjTransform&) = delete;
  ProjTransform& operator=(const ProjTransform&) = delete;

  std::string LastError() const {
    const char* text = proj_context_errno_string(context, proj_context_errno(context));
    return text != nullptr ? text : "no reason given";
  }

  // x, y, z of every point at the given offsets into its Vector3d, in place.
  void Transform(PJ_DIRECTION direction, std::span<Eigen::Vector3d> points, int x, int y) const {
    if (points.empty()) return;
    proj_errno_reset(transform);
    constexpr size_t kStride = sizeof(Eigen::Vector3d);
    const size_t n = points.size();
    proj_trans_generic(transform, direction, points.data()->data() + x, kStride, n, points.data()->data() + y,
                       kStride, n, points.data()->data() + 2, kStride, n, nullptr, 0, 0);
    for (size_t i = 0; i < n; ++i) {
      if (!points[i].allFinite() || std::abs(points[i].x()) == HUGE_VAL) {
        throw std::runtime_error("PROJ cannot transform point " + std::to_string(i) + ": " + LastError());
      }
    }
  }
};

namespace {

void CheckOrigin(const v1::GeoPoint& origin) {
  if (!(std::abs(origin.lat_deg()) <= 90.0) || !(std::abs(origin.lon_deg()) <= 180.0)) {
    throw std::invalid_argument("geographic origin (lat_deg " + MessageNumber(origin.lat_deg()) + ", lon_deg " +
                                MessageNumber(origin.lon_deg()) + ") is outside [-90, 90] x [-180, 180]");
  }
}

}  // namespace

LocalTangentFrame::LocalTangentFrame(const v1::GeoPoint& origin)
    : origin_(origin), transform_(std::make_unique<ProjTransform>()) {
  CheckOrigin(origin);
  // Input x = longitude, y = latitude in degrees, z = ellipsoidal height; output ENU.
  const std::string pipeline =
      "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad +step +proj=cart +ellps=WGS84 "
      "+step +proj=topocentric +ellps=WGS84 +lat_0=" +
      ExactNumber(origin.lat_deg()) + " +lon_0=" + ExactNumber(origin.lon_deg()) + " +h_0=0";
  transform_->transform = proj_create(transform_->context, pipeline.c_str());
  if (transform_->transform == nullptr) {
    throw std::runtime_error("PROJ cannot make the local tangent frame pipeline " + pipeline + ": " +
                             transform_->LastError());
  }
}

LocalTangentFrame::~LocalTangentFrame() = default;
LocalTangentFrame::LocalTangentFrame(LocalTangentFrame&&) noexcept = default;
LocalTangentFrame& LocalTangentFrame::operator=(LocalTangentFrame&&) noexcept = default;

void LocalTangentFrame::NedFromGeodetic(std::span<Eigen::Vector3d> points) const {
  // (lat, lon, h) in: x = lon at [1], y = lat at [0]; out: x = e at [1], y = n at [0], z = u.
  transform_->Transform(PJ_FWD, points, 1, 0);
  for (Eigen::Vector3d& p : points) p.z() = -p.z();
}

void LocalTangentFrame::GeodeticFromNed(std::span<Eigen::Vector3d> points) const {
  for (Eigen::Vector3d& p : points) p.z() = -p.z();
  transform_->Transform(PJ_INV, points, 1, 0);
}

void SetGeoPosition(const LocalTangentFrame& frame, const Eigen::Vector3d& p_W, v1::GeoPosition* out) {
  Eigen::Vector3d p = p_W;
  frame.GeodeticFromNed(std::span(&p, 1));
  out->set_lat_deg(p.x());
  out->set_lon_deg(p.y());
  out->set_depth_m(-p.z());
}

v1::Pose PoseFromGeo(const LocalTangentFrame& frame, double lat_deg, double lon_deg, double depth_m,
                     const Eigen::Vector3d& roll_pitch_yaw_rad) {
  // The point, and points 1e-5 deg north and 1 m deeper: the local north and down axes.
  constexpr double kStepDeg = 1e-5;
  std::array<Eigen::Vector3d, 3> p{Eigen::Vector3d(lat_deg, lon_deg, -depth_m),
                                   Eigen::Vector3d(lat_deg + kStepDeg, lon_deg, -depth_m),
                                   Eigen::Vector3d(lat_deg, lon_deg, -depth_m - 1.0)};
  frame.NedFromGeodetic(p);
  const Eigen::Vector3d down_W = (p[2] - p[0]).normalized();
  const Eigen::Vector3d north_W = ((p[1] - p[0]) - (p[1] - p[0]).dot(down_W) * down_W).normalized();
  Eigen::Matrix3d R_WL;
  R_WL.col(0) = north_W;
  R_WL.col(1) = down_W.cross(north_W);
  R_WL.col(2) = down_W;
  const Eigen::Quaterniond q_LB = QuaternionFromRollPitchYaw(
      {roll_pitch_yaw_rad.x(), roll_pitch_yaw_rad.y(), roll_pitch_yaw_rad.z()});
  v1::Pose pose;
  ToProto(p[0], pose.mutable_position_m());
  ToProto((Eigen::Quaterniond(R_WL) * q_LB).normalized(), pose.mutable_orientation());
  return pose;
}

CrsToWgs84::CrsToWgs84(const std::string& crs) : transform_(std::make_unique<ProjTransform>()) {
  PJ_CONTEXT* context = transform_->context;
  PJ* source = proj_create(context, crs.c_str());
  if (source == nullptr || !proj_is_crs(source)) {
    const std::string error = source == nullptr ? transform_->LastError() : "not a CRS";
    proj_destroy(source);
    throw std::invalid_argument("CRS '" + crs.substr(0, 200) + (crs.size() > 200 ? "..." : "") +
                                "' is not a CRS PROJ knows (" + error + ")");
  }
  PJ* wgs84 = proj_create(context, "EPSG:4326");
  PJ* operation = wgs84 == nullptr ? nullptr : proj_create_crs_to_crs_from_pj(context, source, wgs84, nullptr, nullptr);
  PJ* normalised = operation == nullptr ? nullptr : proj_normalize_for_visualization(context, operation);
  proj_destroy(operation);
  proj_destroy(wgs84);
  proj_destroy(source);
  if (normalised == nullptr) {
    throw std::invalid_argument("PROJ finds no transformation from the terrain's CRS to WGS 84 (" +
                                transform_->LastError() + ")");
  }
  transform_->transform = normalised;
}

CrsToWgs84::~CrsToWgs84() = default;
CrsToWgs84::CrsToWgs84(CrsToWgs84&&) noexcept = default;
CrsToWgs84& CrsToWgs84::operator=(CrsToWgs84&&) noexcept = default;

void CrsToWgs84::Apply(std::span<Eigen::Vector3d> points) const {
  // Normalised for visualisation: x = easting or longitude, y = northing or latitude.
  transform_->Transform(PJ_FWD, points, 0, 1);
  for (Eigen::Vector3d& p : points) std::swap(p.x(), p.y());
}

void CrsToWgs84::Invert(std::span<Eigen::Vector3d> points) const {
  for (Eigen::Vector3d& p : points) std::swap(p.x(), p.y());
  transform_->Transform(PJ_INV, points, 0, 1);
}

}  // namespace bathyray
