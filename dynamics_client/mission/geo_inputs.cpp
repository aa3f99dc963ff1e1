#include "dynamics_client/mission/geo_inputs.h"

#include <cmath>
#include <span>
#include <sstream>
#include <stdexcept>

#include "proto/number_text.h"
#include "proto/units.h"

namespace bathyray {
namespace {

bool AreasHaveGeo(const google::protobuf::RepeatedPtrField<v1::OperatingArea>& areas) {
  for (const v1::OperatingArea& area : areas) {
    for (const v1::PolygonVertex& v : area.vertices()) {
      if (v.has_position_geo()) return true;
    }
  }
  return false;
}

// Resolves geographic fields of one run against scene, failing with source.
class GeoResolver {
 public:
  GeoResolver(const std::optional<SceneGeo>& scene, const std::string& source)
      : scene_(scene), source_(source) {}

  // p_W of (lat, lon) at depth_m below the ellipsoid, checked on the terrain.
  Eigen::Vector3d Ned(const v1::GeoPoint& point, double depth_m, const std::string& field) const {
    if (!scene_) {
      Fail(field + ": the scene is not georeferenced (its terrain has no CRS), so positions "
                   "must be given in NED metres");
    }
    if (!(std::abs(point.lat_deg()) <= 90.0) || !(std::abs(point.lon_deg()) <= 180.0)) {
      Fail(field + " (" + ExactNumber(point.lat_deg()) + ", " + ExactNumber(point.lon_deg()) +
           ") must lie in [-90, 90] x [-180, 180] degrees");
    }
    Eigen::Vector3d p(point.lat_deg(), point.lon_deg(), -depth_m);
    scene_->frame.NedFromGeodetic(std::span<Eigen::Vector3d>(&p, 1));
    if (!(p.x() >= scene_->min_NE_m.x() && p.x() <= scene_->max_NE_m.x() && p.y() >= scene_->min_NE_m.y() &&
          p.y() <= scene_->max_NE_m.y())) {
      std::ostringstream os;
      os.precision(6);
      os << field << " (" << ExactNumber(point.lat_deg()) << ", " << ExactNumber(point.lon_deg())
         << ") lies off the terrain: "
         << "N " << p.x() << " E " << p.y() << " m of its origin, the terrain spans N "
         << scene_->min_NE_m.x() << " .. " << scene_->max_NE_m.x() << ", E " << scene_->min_NE_m.y() << " .. "
         << scene_->max_NE_m.y() << " m";
      Fail(os.str());
    }
    return p;
  }

  // The pose of a message with initial_pose_geo into its initial_pose_ned.
  template <typename Message>
  void Pose(const std::string& field, Message* m) const {
    if (m->has_initial_pose_ned()) Fail(field + " and initial_pose_ned exclude each other: give one");
    const v1::GeoPose& geo = m->initial_pose_geo();
    v1::GeoPoint point;
    point.set_lat_deg(geo.lat_deg());
    point.set_lon_deg(geo.lon_deg());
    (void)Ned(point, geo.depth_m(), field);  // checks the position
    *m->mutable_initial_pose_ned() =
        PoseFromGeo(scene_->frame, geo.lat_deg(), geo.lon_deg(), geo.depth_m(),
                    Eigen::Vector3d(geo.roll_deg(), geo.pitch_deg(), geo.yaw_deg()) * kDegToRad);
    m->clear_initial_pose_geo();
  }

  // p_W of a point given in lat/lon whose north/east metres (ned_names in the message)
  // must then be 0.
  Eigen::Vector3d InsteadOfNorthEast(double north_m, double east_m, const char* ned_names,
                                     const v1::GeoPoint& geo, double depth_m, const std::string& field) const {
    if (north_m != 0.0 || east_m != 0.0) Fail(field + " and " + ned_names + " exclude each other: give one");
    return Ned(geo, depth_m, field);
  }

  void Mission(const std::string& prefix, v1::MissionSpec* mission) const {
    if (mission->has_waypoints()) {
      auto* waypoints = mission->mutable_waypoints()->mutable_waypoints();
      for (int i = 0; i < waypoints->size(); ++i) {
        v1::Waypoint& w = (*waypoints)[i];
        if (!w.has_position_geo()) continue;
        const std::string field = prefix + "waypoints.waypoints[" + std::to_string(i) + "].position_geo";
        const double depth_m = w.vertical_case() == v1::Waypoint::kDepthM ? w.depth_m() : 0.0;
        const Eigen::Vector3d p =
            InsteadOfNorthEast(w.north_m(), w.east_m(), "north_m/east_m", w.position_geo(), depth_m, field);
        w.set_north_m(p.x());
        w.set_east_m(p.y());
        if (w.vertical_case() == v1::Waypoint::kDepthM) w.set_depth_m(p.z());
        w.clear_position_geo();
      }
    }
    if (mission->has_survey()) {
      v1::SurveyMission* survey = mission->mutable_survey();
      if (survey->has_rectangle() && survey->rectangle().has_origin_geo()) {
        v1::RectangleArea* r = survey->mutable_rectangle();
        const Eigen::Vector3d p = InsteadOfNorthEast(r->origin_north_m(), r->origin_east_m(),
                                                     "the point's north/east metres", r->origin_geo(), 0.0,
                                                     prefix + "survey.rectangle.origin_geo");
        r->set_origin_north_m(p.x());
        r->set_origin_east_m(p.y());
        r->clear_origin_geo();
      }
      if (survey->has_polygon()) {
        Vertices(prefix + "survey.polygon.vertices", survey->mutable_polygon()->mutable_vertices());
      }
    }
  }

  void Vertices(const std::string& field, google::protobuf::RepeatedPtrField<v1::PolygonVertex>* vertices) const {
    for (int i = 0; i < vertices->size(); ++i) {
      v1::PolygonVertex& v = (*vertices)[i];
      if (!v.has_position_geo()) continue;
      const Eigen::Vector3d p = InsteadOfNorthEast(v.north_m(), v.east_m(), "the point's north/east metres",
                                                   v.position_geo(), 0.0,
                                                   field + "[" + std::to_string(i) + "].position_geo");
      v.set_north_m(p.x());
      v.set_east_m(p.y());
      v.clear_position_geo();
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& message) const { throw std::runtime_error(source_ + ": " + message); }

  const std::optional<SceneGeo>& scene_;
  const std::string& source_;
};

}  // namespace

bool HasGeoInputs(const v1::MissionSpec& mission) {
  if (mission.has_waypoints()) {
    for (const v1::Waypoint& w : mission.waypoints().waypoints()) {
      if (w.has_position_geo()) return true;
    }
  }
  if (mission.has_survey()) {
    const v1::SurveyMission& s = mission.survey();
    if (s.has_rectangle() && s.rectangle().has_origin_geo()) return true;
    if (s.has_polygon()) {
      for (const v1::PolygonVertex& v : s.polygon().vertices()) {
        if (v.has_position_geo()) return true;
      }
    }
  }
  return false;
}

bool HasGeoInputs(const RunSetup& setup) {
  const v1::Scenario& s = setup.scenario;
  if (s.has_initial_pose_geo() || AreasHaveGeo(s.areas())) return true;
  if (s.has_mission() && HasGeoInputs(s.mission())) return true;
  for (const v1::VehicleRun& run : s.vehicles()) {
    if (run.has_initial_pose_geo() || (run.has_mission() && HasGeoInputs(run.mission()))) return true;
  }
  for (const VehicleSetup& v : setup.vehicles) {
    if (v.mission && HasGeoInputs(*v.mission)) return true;
  }
  return false;
}

void ResolveGeoInputs(const std::optional<SceneGeo>& scene, const std::string& source, RunSetup* setup) {
  const GeoResolver resolve(scene, source);
  v1::Scenario& s = setup->scenario;
  if (s.vehicles_size() == 0) {
    if (s.has_initial_pose_geo()) {
      resolve.Pose("initial_pose_geo", &s);
      if (!setup->vehicles.empty()) setup->vehicles[0].initial_pose_ned = s.initial_pose_ned();
    }
    if (s.has_mission()) resolve.Mission("mission.", s.mutable_mission());
    if (!setup->vehicles.empty() && setup->vehicles[0].mission) setup->vehicles[0].mission = s.mission();
  } else {
    for (int i = 0; i < s.vehicles_size(); ++i) {
      v1::VehicleRun& run = *s.mutable_vehicles(i);
      const std::string prefix = "vehicles[" + std::to_string(i) + "].";
      if (run.has_initial_pose_geo()) {
        resolve.Pose(prefix + "initial_pose_geo", &run);
        if (static_cast<size_t>(i) < setup->vehicles.size()) {
          setup->vehicles[i].initial_pose_ned = run.initial_pose_ned();
        }
      }
      if (run.has_mission()) resolve.Mission(prefix + "mission.", run.mutable_mission());
      if (static_cast<size_t>(i) < setup->vehicles.size() && setup->vehicles[i].mission) {
        setup->vehicles[i].mission = run.mission();
      }
    }
  }
  for (int a = 0; a < s.areas_size(); ++a) {
    resolve.Vertices("areas[" + std::to_string(a) + "].vertices", s.mutable_areas(a)->mutable_vertices());
  }
  ValidateRunSetup(*setup, source);
}

}  // namespace bathyray
