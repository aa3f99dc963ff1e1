// Object placement of a dataset world: which catalogue objects lie where, how they are
// turned, scaled, tilted and buried, around a sample's survey line.
//
// For each of `count` objects (ObjectPlacement, dataset.proto), from one SplitMix64 stream:
// class by the weights; scale, material, yaw uniform in [0, 2 pi), tilt uniform in
// [0, max_tilt_deg] about a horizontal axis of uniform azimuth (R_WO = R_tilt Rz(yaw));
// burial fraction for buriable classes; then up to kPlacementAttempts positions: the
// origin of O at along-track u uniform over the line's length and cross-track v uniform in
// [-2, 2] m for the first round(on_track_fraction * count) objects, else in
// [-corridor, corridor]. A position is kept when the footprint (below) lies inside the
// seabed grid, its origin is at least min_spacing_m
// (horizontally) from every placed object's and its footprint rectangle (the scaled O
// bounds turned by the yaw) overlaps no placed one's; an object without a kept position
// after kPlacementAttempts is dropped (PlacementResult.dropped), so a crowded corridor
// gives fewer objects rather than overlapping ones.
// Height: the object's lowest point is put at the deepest seabed point under its footprint
// (the horizontal bounding box of its turned, scaled vertices; SeabedGrid::MaxDepthInRect),
// lowered by burial_depth_m = burial_fraction * its vertical extent, so nothing floats.
// Untilted, the lowest point is O's origin (mesh frame convention), as dataset.proto says.
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/dataset.pb.h"
#include "bathyray/v1/geometry.pb.h"
#include "dynamics_client/dataset/object_catalogue.h"
#include "dynamics_client/dataset/seabed_grid.h"

namespace bathyray {

inline constexpr int kPlacementAttempts = 200;
// Cross-track half-width of "on track" (under the camera), metres (dataset.proto).
inline constexpr double kOnTrackHalfWidthM = 2.0;

// The survey line of a sample, NED metres; the vehicle flies it at one depth.
struct SurveyLine {
  Eigen::Vector2d start_ne_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_ne_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;   // from north towards east
  double altitude_m = 0.0;    // drawn altitude above the seabed under the start
  double depth_m = 0.0;       // vehicle NED z for the whole line and run-in
  Eigen::Vector2d run_in_start_ne_m = Eigen::Vector2d::Zero();
  double offset_m = 0.0;      // to starboard of the heading, from the world centre
  double length_m = 0.0;
  double speed_mps = 0.0;
  double run_in_m = 0.0;      // run_in_s * speed_mps
  double start_altitude_m = 0.0;  // seabed(start) - depth_m (= altitude_m unless raised)
  double min_altitude_m = 0.0;    // over run-in and line, >= 0.5 altitude_m

  Eigen::Vector2d direction_ne() const;  // unit, along the heading
  Eigen::Vector2d starboard_ne() const;  // unit, 90 degrees to the right
};

struct WorldObject {
  uint32_t object_id = 0;   // 1..N, SceneObject.id
  std::string class_name;
  uint32_t category_id = 0;  // 1-based catalogue order
  std::string material;
  v1::Pose pose_ned;         // X_WO
  double scale = 1.0;
  double burial_fraction = 0.0;
  double burial_depth_m = 0.0;
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();      // length, width, height after scale (O axes)
  Eigen::Vector3d centre_ned_m = Eigen::Vector3d::Zero();  // centre of the placed bounding box
  // Extras for checks and labels.
  double yaw_rad = 0.0;
  double tilt_rad = 0.0;
  double cross_track_m = 0.0;  // signed, to starboard of the line
  double along_track_m = 0.0;  // from the line's centre along the heading
  double seabed_depth_m = 0.0;  // deepest seabed under the footprint
  double lowest_point_depth_m = 0.0;  // NED z of the lowest vertex
};

struct PlacementResult {
  std::vector<WorldObject> objects;
  uint32_t requested = 0;
  uint32_t dropped = 0;
};

// Corridor half-width from the config: corridor_half_width_m, else swath_half_width_m
// when > 0, else 20 m.
double CorridorHalfWidthM(const v1::ObjectPlacement& placement, double swath_half_width_m);

// Throws std::invalid_argument naming objects.classes[i].class_name when a class is not
// in the catalogue.
PlacementResult PlaceObjects(const v1::ObjectPlacement& placement, const LoadedCatalogue& catalogue,
                             const SeabedGrid& seabed, const SurveyLine& line, double corridor_half_width_m,
                             uint64_t objects_seed);

}  // namespace bathyray
