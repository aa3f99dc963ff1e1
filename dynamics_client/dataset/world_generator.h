// The world of one dataset sample: seabed (terrain_synthesis.h), material map, objects
// (object_placement.h), survey line and water, all drawn from the config and the sample
// seed, as a SceneDescription the render server builds and a world.json that records
// every draw.
//
// Frames: NED world W, metres, origin at the CENTRE of the terrain grid (synthetic worlds
// span x, y in [-size/2, size/2]); the scene's Terrain.origin_* are 0 because the written
// grid's own coordinates (northing = x, easting = y) already are NED.
// Survey line (SurveyDraw): heading psi, starboard offset o and altitude a drawn; the line
// runs through the world centre + o * (-sin psi, cos psi), length L centred there; the
// run-in (run_in_s * speed) precedes it along the heading. Its depth is
// min(seabed(start) - a, min_{run-in and line} seabed - a / 2), so the vehicle is at
// altitude a over the start unless the seabed rises ahead, and never below a / 2.
// Water (WaterDraw): a Jerlov type uniform from water_types; each set range uniform.
// Seeds: every stage draws from SplitMix64(MixSeed(sample_seed, WorldStage)), so e.g.
// changing the object parameters leaves the terrain as it was.
// Thread safety: pure functions; GeneratedWorld is plain data.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bathyray/v1/dataset.pb.h"
#include "bathyray/v1/scene.pb.h"
#include "dynamics_client/dataset/bathymetry_window.h"
#include "dynamics_client/dataset/object_catalogue.h"
#include "dynamics_client/dataset/object_placement.h"
#include "dynamics_client/dataset/seabed_grid.h"
#include "dynamics_client/dataset/terrain_synthesis.h"

namespace bathyray {

struct WaterDrawResult {
  std::string water_type;
  double surface_irradiance = 0.0;
  double lamp_intensity_scale = 1.0;
  double temperature_c = 0.0;
  double salinity_psu = 0.0;
  bool has_water_type = false, has_surface_irradiance = false, has_temperature = false, has_salinity = false;
};

struct GeneratedWorld {
  // Terrain "terrain.asc" and material map "material_map.asc" with their content inline,
  // objects 1..N with their mesh content inline.
  v1::SceneDescription scene;
  std::vector<WorldObject> objects;
  SurveyLine line;
  WaterDrawResult water;
  SeabedGrid seabed;
  TerrainDraw terrain;
  // A window of a raster GDAL reads (bathymetry_window.h): where it was drawn, and the
  // geographic origin of the world's NED frame when the raster has a CRS.
  std::optional<BathymetryWindowDraw> window;
  uint64_t sample_seed = 0;
  uint32_t objects_requested = 0;
  uint32_t objects_dropped = 0;  // no room within kPlacementAttempts
  double corridor_half_width_m = 0.0;

  // NED z of the seabed at (north, east): linear on the server's terrain triangles
  // (SeabedGrid::DepthAt; exact to float rounding); outside the grid: nearest edge.
  double SeabedDepthAt(double north_m, double east_m) const { return seabed.DepthAt(north_m, east_m); }
};

// The catalogue a config names: objects.catalogue_file relative to config_dir, or the
// shipped terrains/objects/catalogue.yaml.
std::string CataloguePath(const v1::DatasetConfig& config, const std::string& config_dir);

// config must pass ValidateDatasetWorldConfig. swath_half_width_m: widest side-scan swath
// (horizontal), the default corridor; 0 when there is none. Throws std::invalid_argument
// naming the field and values: survey.line_length_m when line + run-in leave the world,
// survey.altitude_m when the vehicle would not be below the surface, objects.classes[i]
// for a class missing from the catalogue; std::runtime_error for an unreadable
// bathymetry file (terrain.bathymetry_files[i]).
GeneratedWorld GenerateWorld(const v1::DatasetConfig& config, const LoadedCatalogue& catalogue,
                             const std::string& config_dir, uint64_t sample_seed, double swath_half_width_m);

// world.json: the drawn terrain parameters, grid, materials, survey line, objects (all
// fields) and water; keys in a fixed order, so the same world gives the same bytes.
std::string DescribeWorldJson(const GeneratedWorld& world);

// Checks the terrain, objects, water and survey parts of a config (not sensors or
// output). Throws std::invalid_argument "SOURCE: FIELD: what, got VALUE".
void ValidateDatasetWorldConfig(const v1::DatasetConfig& config, const std::string& source);

}  // namespace bathyray
