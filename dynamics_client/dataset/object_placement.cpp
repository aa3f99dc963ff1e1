#include "dynamics_client/dataset/object_placement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

#include "dynamics_client/dataset/terrain_synthesis.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"

namespace bathyray {
namespace {

using std::numbers::pi;

// The horizontal footprint rectangle used against overlaps: centre, unit axis along the
// object's x (yaw), half-length along it and half-width across.
struct Footprint {
  Eigen::Vector2d centre_ne_m;
  Eigen::Vector2d axis;
  double half_length_m, half_width_m;
};

// Separating-axis test of two rectangles.
bool Overlap(const Footprint& a, const Footprint& b) {
  const Eigen::Vector2d d = b.centre_ne_m - a.centre_ne_m;
  const std::array<Eigen::Vector2d, 4> axes = {a.axis, Eigen::Vector2d(-a.axis.y(), a.axis.x()), b.axis,
                                               Eigen::Vector2d(-b.axis.y(), b.axis.x())};
  const auto radius = [](const Footprint& f, const Eigen::Vector2d& n) {
    const Eigen::Vector2d across(-f.axis.y(), f.axis.x());
    return f.half_length_m * std::abs(f.axis.dot(n)) + f.half_width_m * std::abs(across.dot(n));
  };
  for (const Eigen::Vector2d& n : axes) {
    if (std::abs(d.dot(n)) > radius(a, n) + radius(b, n)) return false;
  }
  return true;
}

}  // namespace

Eigen::Vector2d SurveyLine::direction_ne() const { return {std::cos(heading_rad), std::sin(heading_rad)}; }
Eigen::Vector2d SurveyLine::starboard_ne() const { return {-std::sin(heading_rad), std::cos(heading_rad)}; }

double CorridorHalfWidthM(const v1::ObjectPlacement& placement, double swath_half_width_m) {
  if (placement.corridor_half_width_m() > 0.0) return placement.corridor_half_width_m();
  return swath_half_width_m > 0.0 ? swath_half_width_m : 20.0;
}

PlacementResult PlaceObjects(const v1::ObjectPlacement& placement, const LoadedCatalogue& catalogue,
                             const SeabedGrid& seabed, const SurveyLine& line, double corridor_half_width_m,
                             uint64_t objects_seed) {
  // Class weights: the config's, else every catalogue class equally.
  std::vector<int> class_index;
  std::vector<double> cumulative;
  double total = 0.0;
  if (placement.classes_size() == 0) {
    for (int i = 0; i < catalogue.spec.objects_size(); ++i) {
      class_index.push_back(i);
      cumulative.push_back(total += 1.0);
    }
  } else {
    for (int k = 0; k < placement.classes_size(); ++k) {
      const int index = catalogue.IndexOf(placement.classes(k).class_name());
      if (index < 0) {
        std::string known;
        for (const v1::CatalogueObject& object : catalogue.spec.objects()) {
          known += (known.empty() ? "" : ", ") + object.class_name();
        }
        throw std::invalid_argument("objects.classes[" + std::to_string(k) + "].class_name '" +
                                    placement.classes(k).class_name() + "' is not in the catalogue " +
                                    catalogue.path + " (known: " + known + ")");
      }
      class_index.push_back(index);
      cumulative.push_back(total += placement.classes(k).weight());
    }
  }

  SplitMix64 random(objects_seed);
  PlacementResult result;
  const int count = DrawCount(placement.count(), &random);
  result.requested = static_cast<uint32_t>(std::max(count, 0));
  const int on_track = static_cast<int>(std::llround(placement.on_track_fraction() * count));
  const double min_spacing_m = placement.min_spacing_m() == 0.0 ? 3.0 : placement.min_spacing_m();
  const Eigen::Vector2d centre_ne = 0.5 * (line.start_ne_m + line.end_ne_m);
  const Eigen::Vector2d along = line.direction_ne();
  const Eigen::Vector2d across = line.starboard_ne();
  std::vector<Footprint> footprints;

  for (int k = 0; k < count; ++k) {
    const double pick = total * random.NextUniform();
    const std::size_t slot = static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
                                 static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
    const int c = class_index[slot];
    const v1::CatalogueObject& spec = catalogue.spec.objects(c);
    const CatalogueClass& mesh = catalogue.classes[static_cast<std::size_t>(c)];

    WorldObject object;
    object.class_name = spec.class_name();
    object.category_id = static_cast<uint32_t>(c + 1);
    object.scale = DrawRange(spec.scale(), 1.0, &random);
    if (spec.materials_size() == 0) {
      object.material = "object";
    } else {
      const int m = std::min(static_cast<int>(spec.materials_size() * random.NextUniform()), spec.materials_size() - 1);
      object.material = spec.materials(m);
    }
    object.yaw_rad = 2.0 * pi * random.NextUniform();
    object.tilt_rad = spec.max_tilt_deg() * pi / 180.0 * random.NextUniform();
    const double tilt_azimuth_rad = 2.0 * pi * random.NextUniform();
    const double burial_draw = DrawRange(placement.burial_fraction(), 0.0, &random);
    object.burial_fraction = spec.buriable() ? burial_draw : 0.0;

    const Eigen::Matrix3d R_WO =
        (Eigen::AngleAxisd(object.tilt_rad, Eigen::Vector3d(std::cos(tilt_azimuth_rad), std::sin(tilt_azimuth_rad), 0.0)) *
         Eigen::AngleAxisd(object.yaw_rad, Eigen::Vector3d::UnitZ()))
            .toRotationMatrix();
    Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = Eigen::Vector3d::Constant(-INFINITY);
    for (const Eigen::Vector3d& p_O : mesh.vertices_O_m) {
      const Eigen::Vector3d p = R_WO * (object.scale * p_O);
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    const Eigen::Vector3d size_O = mesh.bounds_max_O_m - mesh.bounds_min_O_m;
    object.extent_m = object.scale * size_O;
    const Eigen::Vector3d centre_rel_W = R_WO * (object.scale * 0.5 * (mesh.bounds_min_O_m + mesh.bounds_max_O_m));
    object.burial_depth_m = object.burial_fraction * (high.z() - low.z());

    const double half_cross_m = k < on_track ? kOnTrackHalfWidthM : corridor_half_width_m;
    bool placed = false;
    Footprint footprint{};
    Eigen::Vector2d p_ne = Eigen::Vector2d::Zero();
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      object.along_track_m = line.length_m * (random.NextUniform() - 0.5);
      object.cross_track_m = half_cross_m * (2.0 * random.NextUniform() - 1.0);
      p_ne = centre_ne + object.along_track_m * along + object.cross_track_m * across;
      footprint = {p_ne + centre_rel_W.head<2>(), Eigen::Vector2d(std::cos(object.yaw_rad), std::sin(object.yaw_rad)),
                   0.5 * object.extent_m.x(), 0.5 * object.extent_m.y()};
      // Only where there is seabed: the footprint inside the grid.
      placed = p_ne.x() + low.x() >= seabed.x0_m && p_ne.x() + high.x() <= seabed.x_max_m() &&
               p_ne.y() + low.y() >= seabed.y0_m && p_ne.y() + high.y() <= seabed.y_max_m();
      for (std::size_t other = 0; other < result.objects.size() && placed; ++other) {
        const Eigen::Vector3d& q = ToEigen(result.objects[other].pose_ned.position_m());
        if ((q.head<2>() - p_ne).norm() < min_spacing_m || Overlap(footprint, footprints[other])) placed = false;
      }
    }
    if (!placed) {
      ++result.dropped;
      continue;
    }
    object.seabed_depth_m =
        seabed.MaxDepthInRect(p_ne.x() + low.x(), p_ne.x() + high.x(), p_ne.y() + low.y(), p_ne.y() + high.y());
    object.lowest_point_depth_m = object.seabed_depth_m + object.burial_depth_m;
    const Eigen::Vector3d p_WO(p_ne.x(), p_ne.y(), object.lowest_point_depth_m - high.z());
    ToProto(MakeTransform(p_WO, Eigen::Quaterniond(R_WO).normalized()), &object.pose_ned);
    object.centre_ned_m = p_WO + centre_rel_W;
    object.object_id = static_cast<uint32_t>(result.objects.size() + 1);
    footprints.push_back(footprint);
    result.objects.push_back(std::move(object));
  }
  return result;
}

}  // namespace bathyray
