#include "dynamics_client/dataset/world_generator.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "proto/checks.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"
#include "proto/seabed_material.h"
#include "render_server/camera/jerlov_water.h"
#include "render_server/scene/elevation_grid.h"
#include "proto/text_scan.h"
#include "proto/units.h"

namespace bathyray {
namespace {

// The config checks: std::invalid_argument "SOURCE: FIELD: what is wrong".
class Checker {
 public:
  explicit Checker(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    ThrowInvalidArgument(source_, ": ", field, ": ", what);
  }
  void Finite(const std::string& field, double value) const { RequireFinite(value, Label(field)); }
  void AtLeast(const std::string& field, double value, double low) const {
    Finite(field, value);
    Require(value >= low, value, Label(field), "must be >= " + MessageNumber(low));
  }
  void Within(const std::string& field, double value, double low, double high) const {
    Finite(field, value);
    RequireInRange(value, low, high, Label(field));
  }
  // A UniformRange: finite, min <= max, inside [low, high]; positive: min > 0 when set.
  void Range(const std::string& field, const v1::UniformRange& range, double low, double high,
             bool positive = false) const {
    Finite(field + ".min", range.min());
    Finite(field + ".max", range.max());
    if (range.min() > range.max()) {
      Fail(field,
           "min " + MessageNumber(range.min()) + " is above max " + MessageNumber(range.max()));
    }
    if (!RangeIsSet(range)) return;
    if (range.min() < low || range.max() > high) {
      Fail(field, "must lie in [" + MessageNumber(low) + ", " + MessageNumber(high) + "], got [" +
                      MessageNumber(range.min()) + ", " + MessageNumber(range.max()) + "]");
    }
    if (positive && range.min() <= 0.0) {
      Fail(field + ".min", "must be > 0, got " + MessageNumber(range.min()));
    }
  }

 private:
  // The FIELD of the Require checks' "FIELD must be ..., got VALUE".
  std::string Label(const std::string& field) const { return source_ + ": " + field + ":"; }

  std::string source_;
};

double MaxAbs(const v1::UniformRange& range) { return std::max(std::abs(range.min()), std::abs(range.max())); }

double LineLengthM(const v1::SurveyDraw& survey) { return survey.line_length_m() == 0.0 ? 100.0 : survey.line_length_m(); }
double SpeedMps(const v1::SurveyDraw& survey) { return survey.speed_mps() == 0.0 ? 1.5 : survey.speed_mps(); }
double RunInS(const v1::SurveyDraw& survey) { return survey.run_in_s() == 0.0 ? 10.0 : survey.run_in_s(); }

SurveyLine DrawSurveyLine(const v1::SurveyDraw& survey, const SeabedGrid& seabed, uint64_t sample_seed) {
  SplitMix64 random(StageSeed(sample_seed, WorldStage::kSurvey));
  SurveyLine line;
  line.heading_rad = DrawRange(survey.heading_deg(), 0.0, &random) * kDegToRad;
  line.offset_m = DrawRange(survey.offset_m(), 0.0, &random);
  line.altitude_m = DrawRange(survey.altitude_m(), 8.0, &random);
  line.length_m = LineLengthM(survey);
  line.speed_mps = SpeedMps(survey);
  line.run_in_m = RunInS(survey) * line.speed_mps;
  const Eigen::Vector2d world_centre(0.5 * (seabed.x0_m + seabed.x_max_m()), 0.5 * (seabed.y0_m + seabed.y_max_m()));
  const Eigen::Vector2d centre = world_centre + line.offset_m * line.starboard_ne();
  line.start_ne_m = centre - 0.5 * line.length_m * line.direction_ne();
  line.end_ne_m = centre + 0.5 * line.length_m * line.direction_ne();
  line.run_in_start_ne_m = line.start_ne_m - line.run_in_m * line.direction_ne();
  const auto inside = [&](const Eigen::Vector2d& p) {
    constexpr double kSlackM = 1e-9;
    return p.x() >= seabed.x0_m - kSlackM && p.x() <= seabed.x_max_m() + kSlackM && p.y() >= seabed.y0_m - kSlackM &&
           p.y() <= seabed.y_max_m() + kSlackM;
  };
  if (!inside(line.run_in_start_ne_m) || !inside(line.end_ne_m)) {
    throw std::invalid_argument(
        "survey.line_length_m: the line of " + MessageNumber(line.length_m) +
        " m plus its run-in of " + MessageNumber(line.run_in_m) + " m (heading " +
        MessageNumber(line.heading_rad / kDegToRad) + " deg, offset " +
        MessageNumber(line.offset_m) + " m) runs from (" +
        MessageNumber(line.run_in_start_ne_m.x()) + ", " +
        MessageNumber(line.run_in_start_ne_m.y()) + ") to (" + MessageNumber(line.end_ne_m.x()) +
        ", " + MessageNumber(line.end_ne_m.y()) + ") m, outside the world [" +
        MessageNumber(seabed.x0_m) + ", " + MessageNumber(seabed.x_max_m()) + "] x [" +
        MessageNumber(seabed.y0_m) + ", " + MessageNumber(seabed.y_max_m()) + "] m");
  }
  const double shallowest_m = seabed.MinDepthAlongSegment(line.run_in_start_ne_m.x(), line.run_in_start_ne_m.y(),
                                                          line.end_ne_m.x(), line.end_ne_m.y());
  const double start_seabed_m = seabed.DepthAt(line.start_ne_m.x(), line.start_ne_m.y());
  line.depth_m = std::min(start_seabed_m - line.altitude_m, shallowest_m - 0.5 * line.altitude_m);
  line.start_altitude_m = start_seabed_m - line.depth_m;
  line.min_altitude_m = shallowest_m - line.depth_m;
  if (!(line.depth_m > 0.0)) {
    throw std::invalid_argument("survey.altitude_m: altitude " + MessageNumber(line.altitude_m) +
                                " m over a seabed whose shallowest point under the line is " +
                                MessageNumber(shallowest_m) + " m deep puts the vehicle at depth " +
                                MessageNumber(line.depth_m) + " m (not below the surface)");
  }
  return line;
}

WaterDrawResult DrawWater(const v1::WaterDraw& water, uint64_t sample_seed) {
  SplitMix64 random(StageSeed(sample_seed, WorldStage::kWater));
  WaterDrawResult result;
  if (water.water_types_size() > 0) {
    const int k = std::min(static_cast<int>(water.water_types_size() * random.NextUniform()), water.water_types_size() - 1);
    result.water_type = water.water_types(k);
    result.has_water_type = true;
  }
  result.has_surface_irradiance = RangeIsSet(water.surface_irradiance());
  result.surface_irradiance = DrawRange(water.surface_irradiance(), 0.0, &random);
  result.lamp_intensity_scale = DrawRange(water.lamp_intensity_scale(), 1.0, &random);
  result.has_temperature = RangeIsSet(water.temperature_c());
  result.temperature_c = DrawRange(water.temperature_c(), 0.0, &random);
  result.has_salinity = RangeIsSet(water.salinity_psu());
  result.salinity_psu = DrawRange(water.salinity_psu(), 0.0, &random);
  return result;
}

std::string SeedHex(uint64_t seed) {
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016" PRIx64, seed);
  return buffer;
}

nlohmann::ordered_json Array(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
nlohmann::ordered_json Array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string CataloguePath(const v1::DatasetConfig& config, const std::string& config_dir) {
  const std::string& file = config.objects().catalogue_file();
  if (file.empty()) return DefaultCataloguePath();
  const std::filesystem::path path(file);
  return path.is_absolute() ? file : (std::filesystem::path(config_dir) / path).string();
}

GeneratedWorld GenerateWorld(const v1::DatasetConfig& config, const LoadedCatalogue& catalogue,
                             const std::string& config_dir, uint64_t sample_seed, double swath_half_width_m) {
  GeneratedWorld world;
  world.sample_seed = sample_seed;
  const v1::TerrainGenerator& terrain = config.terrain();
  if (terrain.bathymetry_files_size() > 0) {
    SplitMix64 choice(StageSeed(sample_seed, WorldStage::kBathymetryChoice));
    const int k = std::min(static_cast<int>(terrain.bathymetry_files_size() * choice.NextUniform()),
                           terrain.bathymetry_files_size() - 1);
    const std::filesystem::path file(terrain.bathymetry_files(k));
    const std::string path = file.is_absolute() ? file.string() : (std::filesystem::path(config_dir) / file).string();
    const std::string field = "terrain.bathymetry_files[" + std::to_string(k) + "]";
    if (IsGdalBathymetry(path)) {
      BathymetryWindowDraw window;
      world.seabed = LoadBathymetryWindow(path, field, terrain, sample_seed, &window);
      world.window = window;
      world.terrain = TerrainDraw();
      double sum_m = 0.0;
      for (double depth_m : world.seabed.depth_m) sum_m += depth_m;
      world.terrain.mean_depth_m = sum_m / static_cast<double>(world.seabed.depth_m.size());
      DrawMaterialMap(terrain.materials(), sample_seed, &world.seabed, &world.terrain);
    } else {
      world.seabed = LoadBathymetryGrid(path, field, terrain, sample_seed, &world.terrain);
    }
    // As the config names it, so world.json does not depend on where the config lies.
    world.terrain.bathymetry_file = terrain.bathymetry_files(k);
  } else {
    world.seabed = SynthesiseTerrain(terrain, sample_seed, &world.terrain);
  }
  world.line = DrawSurveyLine(config.survey(), world.seabed, sample_seed);
  world.corridor_half_width_m = CorridorHalfWidthM(config.objects(), swath_half_width_m);
  PlacementResult placement = PlaceObjects(config.objects(), catalogue, world.seabed, world.line,
                                           world.corridor_half_width_m, StageSeed(sample_seed, WorldStage::kObjects));
  world.objects = std::move(placement.objects);
  world.objects_requested = placement.requested;
  world.objects_dropped = placement.dropped;
  world.water = DrawWater(config.water(), sample_seed);

  v1::SceneDescription& scene = world.scene;
  scene.set_name((config.name().empty() ? std::string("dataset") : config.name()) + "-" + SeedHex(sample_seed));
  v1::Terrain* scene_terrain = scene.mutable_terrain();
  scene_terrain->mutable_file()->set_name("terrain.asc");
  scene_terrain->mutable_file()->set_content(EsriAsciiElevation(world.seabed));
  scene_terrain->set_material(world.seabed.materials.front());
  v1::MaterialMap* map = scene_terrain->mutable_material_map();
  map->mutable_file()->set_name("material_map.asc");
  map->mutable_file()->set_content(EsriAsciiMaterialCodes(world.seabed));
  for (const std::string& material : world.seabed.materials) map->add_materials(material);
  for (const WorldObject& object : world.objects) {
    v1::SceneObject* scene_object = scene.add_objects();
    scene_object->set_id(object.object_id);
    const CatalogueClass& mesh = catalogue.classes[object.category_id - 1];
    scene_object->mutable_mesh()->set_name(mesh.mesh_file_name);
    scene_object->mutable_mesh()->set_content(mesh.mesh_bytes);
    *scene_object->mutable_pose_ned() = object.pose_ned;
    scene_object->set_scale(object.scale);
    scene_object->set_material(object.material);
    scene_object->set_name(object.class_name);
  }
  return world;
}

std::string DescribeWorldJson(const GeneratedWorld& world) {
  using Json = nlohmann::ordered_json;
  const SeabedGrid& seabed = world.seabed;
  const TerrainDraw& draw = world.terrain;
  Json terrain;
  terrain["source"] = draw.bathymetry_file.empty() ? "synthetic" : draw.bathymetry_file;
  terrain["frame"] = "NED, origin at the grid centre; grid northing = x, easting = y";
  if (world.window) {
    Json window;
    window["crs"] = world.window->crs_name;
    window["centre_crs"] = {world.window->centre_x, world.window->centre_y};
    if (world.window->geo_origin) {
      window["geo_origin"] = {{"lat_deg", world.window->geo_origin->lat_deg()},
                              {"lon_deg", world.window->geo_origin->lon_deg()}};
    }
    window["attempts"] = world.window->attempts;
    terrain["window"] = window;
  }
  terrain["rows"] = seabed.rows;
  terrain["cols"] = seabed.cols;
  terrain["cell_size_m"] = seabed.cell_size_m;
  terrain["x_range_m"] = {seabed.x0_m, seabed.x_max_m()};
  terrain["y_range_m"] = {seabed.y0_m, seabed.y_max_m()};
  const auto [shallowest, deepest] = std::minmax_element(seabed.depth_m.begin(), seabed.depth_m.end());
  terrain["mean_depth_m"] = draw.mean_depth_m;
  terrain["depth_range_m"] = {*shallowest, *deepest};
  terrain["fractal"] = {{"amplitude_m", draw.fractal_amplitude_m},
                        {"base_wavelength_m", draw.fractal_base_wavelength_m},
                        {"hurst", draw.fractal_hurst},
                        {"octaves", draw.fractal_octaves}};
  terrain["slope"] = {{"slope_deg", draw.slope_deg}, {"direction_deg", draw.slope_direction_deg}};
  Json outcrops = Json::array();
  for (const Outcrop& mound : draw.outcrops) {
    outcrops.push_back({{"north_m", mound.north_m},
                        {"east_m", mound.east_m},
                        {"radius_m", mound.radius_m},
                        {"height_m", mound.height_m}});
  }
  terrain["outcrops"] = outcrops;
  terrain["ripples"] = {{"present", draw.ripples},
                        {"amplitude_m", draw.ripple_amplitude_m},
                        {"wavelength_m", draw.ripple_wavelength_m},
                        {"direction_deg", draw.ripple_direction_deg}};
  Json materials = Json::array();
  for (std::size_t k = 0; k < seabed.materials.size(); ++k) {
    materials.push_back({{"code", k},
                         {"name", seabed.materials[k]},
                         {"weight", draw.material_weights[k]},
                         {"fraction", draw.material_fractions[k]}});
  }
  terrain["patch_size_m"] = draw.patch_size_m;
  terrain["materials"] = materials;

  const SurveyLine& line = world.line;
  Json survey = {{"start_ne_m", Array(line.start_ne_m)},
                 {"end_ne_m", Array(line.end_ne_m)},
                 {"run_in_start_ne_m", Array(line.run_in_start_ne_m)},
                 {"heading_deg", line.heading_rad / kDegToRad},
                 {"offset_m", line.offset_m},
                 {"length_m", line.length_m},
                 {"run_in_m", line.run_in_m},
                 {"speed_mps", line.speed_mps},
                 {"altitude_m", line.altitude_m},
                 {"depth_m", line.depth_m},
                 {"start_altitude_m", line.start_altitude_m},
                 {"min_altitude_m", line.min_altitude_m}};

  Json objects = Json::array();
  for (const WorldObject& object : world.objects) {
    const v1::Pose& pose = object.pose_ned;
    objects.push_back({{"object_id", object.object_id},
                       {"class_name", object.class_name},
                       {"category_id", object.category_id},
                       {"material", object.material},
                       {"position_ned_m", {pose.position_m().x(), pose.position_m().y(), pose.position_m().z()}},
                       {"orientation_wxyz", {pose.orientation().w(), pose.orientation().x(), pose.orientation().y(),
                                             pose.orientation().z()}},
                       {"yaw_deg", object.yaw_rad / kDegToRad},
                       {"tilt_deg", object.tilt_rad / kDegToRad},
                       {"scale", object.scale},
                       {"burial_fraction", object.burial_fraction},
                       {"burial_depth_m", object.burial_depth_m},
                       {"extent_m", Array(object.extent_m)},
                       {"centre_ned_m", Array(object.centre_ned_m)},
                       {"along_track_m", object.along_track_m},
                       {"cross_track_m", object.cross_track_m},
                       {"seabed_depth_m", object.seabed_depth_m},
                       {"lowest_point_depth_m", object.lowest_point_depth_m}});
  }
  const WaterDrawResult& water = world.water;
  Json water_json = Json::object();
  if (water.has_water_type) water_json["water_type"] = water.water_type;
  if (water.has_surface_irradiance) water_json["surface_irradiance"] = water.surface_irradiance;
  water_json["lamp_intensity_scale"] = water.lamp_intensity_scale;
  if (water.has_temperature) water_json["temperature_c"] = water.temperature_c;
  if (water.has_salinity) water_json["salinity_psu"] = water.salinity_psu;

  Json root;
  root["format"] = "bathyray.world.v1";
  root["scene_name"] = world.scene.name();
  root["sample_seed"] = SeedHex(world.sample_seed);
  root["terrain"] = terrain;
  root["survey_line"] = survey;
  root["object_placement"] = {{"requested", world.objects_requested},
                              {"placed", world.objects.size()},
                              {"dropped", world.objects_dropped},
                              {"corridor_half_width_m", world.corridor_half_width_m}};
  root["objects"] = objects;
  root["water"] = water_json;
  return root.dump(2) + "\n";
}

void ValidateDatasetWorldConfig(const v1::DatasetConfig& config, const std::string& source) {
  const Checker check(source);
  const v1::TerrainGenerator& terrain = config.terrain();
  check.AtLeast("terrain.size_m", terrain.size_m(), 0.0);
  check.AtLeast("terrain.cell_size_m", terrain.cell_size_m(), 0.0);
  const double size_m = TerrainSizeM(terrain);
  const double cell_m = TerrainCellSizeM(terrain);
  if (terrain.size_m() != 0.0 && terrain.size_m() < 1.0) {
    check.Fail("terrain.size_m", "must be >= 1 m, got " + MessageNumber(size_m));
  }
  if (terrain.cell_size_m() != 0.0 && terrain.cell_size_m() < 0.01) {
    check.Fail("terrain.cell_size_m", "must be >= 0.01 m, got " + MessageNumber(cell_m));
  }
  const double cells = size_m / cell_m;
  if (std::abs(cells - std::round(cells)) > 1e-6 * std::max(1.0, cells)) {
    check.Fail("terrain.cell_size_m", "must divide terrain.size_m " + MessageNumber(size_m) +
                                          " into whole cells, got " + MessageNumber(cell_m) + " (" +
                                          MessageNumber(cells) + " cells)");
  }
  const double nodes = std::round(cells) + 1.0;
  if (nodes < 2.0 || nodes * nodes > static_cast<double>(kMaxGridCells)) {
    check.Fail("terrain.cell_size_m", MessageNumber(cell_m) + " m over " + MessageNumber(size_m) +
                                          " m gives " + MessageNumber(nodes) + " x " +
                                          MessageNumber(nodes) + " nodes; the limit is " +
                                          std::to_string(kMaxGridCells));
  }
  check.Range("terrain.depth_m", terrain.depth_m(), 0.0, 12000.0, true);
  const v1::FractalRelief& fractal = terrain.fractal();
  check.Range("terrain.fractal.amplitude_m", fractal.amplitude_m(), 0.0, 1000.0);
  check.AtLeast("terrain.fractal.base_wavelength_m", fractal.base_wavelength_m(), 0.0);
  check.Within("terrain.fractal.hurst", fractal.hurst(), 0.0, 1.0);
  if (fractal.octaves() > 12) check.Fail("terrain.fractal.octaves", "must be in [1, 12], got " + std::to_string(fractal.octaves()));
  const v1::SandRipples& ripples = terrain.ripples();
  check.Within("terrain.ripples.probability", ripples.probability(), 0.0, 1.0);
  check.Range("terrain.ripples.amplitude_m", ripples.amplitude_m(), 0.0, 10.0);
  check.Range("terrain.ripples.wavelength_m", ripples.wavelength_m(), 0.0, 1000.0, true);
  const double shortest_ripple_m = RangeIsSet(ripples.wavelength_m()) ? ripples.wavelength_m().min() : 1.0;
  if (ripples.probability() > 0.0 && shortest_ripple_m < 3.0 * cell_m) {
    check.Fail("terrain.ripples.wavelength_m",
               "min " + MessageNumber(shortest_ripple_m) + " m is shorter than 3 cells of " +
                   MessageNumber(cell_m) +
                   " m (the grid cannot show it; lower terrain.cell_size_m)");
  }
  check.Range("terrain.ripples.direction_deg", ripples.direction_deg(), -3600.0, 3600.0);
  check.Range("terrain.outcrops.count", terrain.outcrops().count(), 0.0, 1000.0);
  check.Range("terrain.outcrops.radius_m", terrain.outcrops().radius_m(), 0.0, 1e5, true);
  check.Range("terrain.outcrops.height_m", terrain.outcrops().height_m(), 0.0, 1000.0);
  check.Range("terrain.slope.slope_deg", terrain.slope().slope_deg(), 0.0, 45.0);
  check.Range("terrain.slope.direction_deg", terrain.slope().direction_deg(), -3600.0, 3600.0);
  std::set<std::string> materials;
  const v1::MaterialPatches& patches = terrain.materials();
  if (patches.materials_size() > 200) check.Fail("terrain.materials.materials", "too many materials");
  for (int k = 0; k < patches.materials_size(); ++k) {
    const std::string field = "terrain.materials.materials[" + std::to_string(k) + "]";
    const std::string& name = patches.materials(k).material();
    const std::optional<SeabedMaterial> material = ParseSeabedMaterial(name);
    if (name.empty() || !material || *material == SeabedMaterial::kObject) {
      check.Fail(field + ".material", "'" + name + "' is not a seabed material (mud, sand, gravel, rock)");
    }
    if (!materials.insert(std::string(MaterialName(*material))).second) {
      check.Fail(field + ".material", "'" + name + "' is listed twice");
    }
    check.Finite(field + ".weight", patches.materials(k).weight());
    if (!(patches.materials(k).weight() > 0.0)) {
      check.Fail(field + ".weight",
                 "must be > 0, got " + MessageNumber(patches.materials(k).weight()));
    }
  }
  check.AtLeast("terrain.materials.patch_size_m", patches.patch_size_m(), 0.0);
  for (int k = 0; k < terrain.bathymetry_files_size(); ++k) {
    const std::string& file = terrain.bathymetry_files(k);
    const std::string extension = LowercaseExtension(file);
    if (file.empty() || extension.empty()) {
      check.Fail("terrain.bathymetry_files[" + std::to_string(k) + "]",
                 "'" + file + "' must be an ESRI ASCII grid (.asc), a PNG heightmap (.png with .png.yaml) "
                 "or a raster GDAL reads (.tif, .nc, .bag, ...; a window of terrain.size_m per sample)");
    }
  }

  const v1::ObjectPlacement& objects = config.objects();
  check.Range("objects.count", objects.count(), 0.0, 10000.0);
  std::set<std::string> classes;
  for (int k = 0; k < objects.classes_size(); ++k) {
    const std::string field = "objects.classes[" + std::to_string(k) + "]";
    if (objects.classes(k).class_name().empty()) check.Fail(field + ".class_name", "must be set");
    if (!classes.insert(objects.classes(k).class_name()).second) {
      check.Fail(field + ".class_name", "'" + objects.classes(k).class_name() + "' is listed twice");
    }
    check.Finite(field + ".weight", objects.classes(k).weight());
    if (!(objects.classes(k).weight() > 0.0)) {
      check.Fail(field + ".weight",
                 "must be > 0, got " + MessageNumber(objects.classes(k).weight()));
    }
  }
  check.Range("objects.burial_fraction", objects.burial_fraction(), 0.0, 1.0);
  check.AtLeast("objects.min_spacing_m", objects.min_spacing_m(), 0.0);
  check.AtLeast("objects.corridor_half_width_m", objects.corridor_half_width_m(), 0.0);
  check.Within("objects.on_track_fraction", objects.on_track_fraction(), 0.0, 1.0);

  const v1::WaterDraw& water = config.water();
  for (int k = 0; k < water.water_types_size(); ++k) {
    if (water.water_types(k).empty() || !ParseJerlovWater(water.water_types(k))) {
      check.Fail("water.water_types[" + std::to_string(k) + "]",
                 "unknown Jerlov type '" + water.water_types(k) + "' (I, IA, IB, II, III, 1C, 3C, 5C, 7C, 9C)");
    }
  }
  check.Range("water.surface_irradiance", water.surface_irradiance(), 0.0, 1e6);
  check.Range("water.lamp_intensity_scale", water.lamp_intensity_scale(), 0.0, 1e6);
  check.Range("water.temperature_c", water.temperature_c(), -2.0, 40.0);
  check.Range("water.salinity_psu", water.salinity_psu(), 0.0, 45.0);

  const v1::SurveyDraw& survey = config.survey();
  check.Range("survey.altitude_m", survey.altitude_m(), 0.0, 1000.0, true);
  check.Range("survey.heading_deg", survey.heading_deg(), -3600.0, 3600.0);
  check.Range("survey.offset_m", survey.offset_m(), -1e6, 1e6);
  check.AtLeast("survey.line_length_m", survey.line_length_m(), 0.0);
  check.Within("survey.speed_mps", survey.speed_mps(), 0.0, 10.0);
  check.AtLeast("survey.run_in_s", survey.run_in_s(), 0.0);
  if (terrain.bathymetry_files_size() == 0) {
    // Every heading: the line and run-in stay within the world's inscribed circle.
    const double reach_m = MaxAbs(survey.offset_m()) + 0.5 * LineLengthM(survey) + RunInS(survey) * SpeedMps(survey);
    if (reach_m > 0.5 * size_m) {
      check.Fail("survey.line_length_m",
                 "a line of " + MessageNumber(LineLengthM(survey)) +
                     " m does not fit for every heading: half of it (" +
                     MessageNumber(0.5 * LineLengthM(survey)) + " m) plus the run-in (" +
                     MessageNumber(RunInS(survey) * SpeedMps(survey)) +
                     " m) plus the largest offset (" + MessageNumber(MaxAbs(survey.offset_m())) +
                     " m) is " + MessageNumber(reach_m) + " m, more than half of terrain.size_m (" +
                     MessageNumber(0.5 * size_m) + " m)");
    }
  }
}

}  // namespace bathyray
