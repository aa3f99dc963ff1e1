// Synthetic seabeds for the dataset tool: a SeabedGrid (seabed_grid.h) drawn from a
// TerrainGenerator (dataset.proto) and a seed, or read from a real bathymetry file.
//
// depth(x, y) = D + tan(s) (x cos a + y sin a) + fBm(x, y) - mounds(x, y) - ripples(x, y)
// over a square grid of size_m with cell_size_m cells, the NED origin at its CENTRE
// (x, y in [-size/2, size/2]), every term in metres:
// - D, the mean depth, uniform in depth_m (default 30).
// - Regional slope: a plane deepening by tan(s) per metre towards azimuth a (degrees from
//   north, the downslope direction); zero at the world centre.
// - Fractal relief: fractional Brownian motion as a sum of value-noise octaves
//   (Mandelbrot & Van Ness, SIAM Review 10(4), 1968; the spectral-synthesis recipe of
//   Musgrave in Ebert et al., "Texturing and Modeling: A Procedural Approach", 3rd ed.
//   2003, ch. 16): fBm = sum_{o<O} A 2^(-H o) N(2^o p / lambda0 + offset_o), N a value
//   noise of random lattice values in [-1, 1] with Perlin's quintic fade 6t^5-15t^4+10t^3
//   (Perlin, "Improving noise", SIGGRAPH 2002), lacunarity 2. A is the first octave's
//   peak amplitude (fractal.amplitude_m; unset: no relief), lambda0 base_wavelength_m
//   (default size/2), H hurst (0.8), O octaves (6).
// - Rock outcrops: count mounds h (1 - (d/r)^2)^2 for d < r (a smooth biweight bump), centres
//   uniform over the world; the seabed under them (d < r) becomes rock.
// - Sand ripples (with probability ripples.probability): a sinusoid
//   a sin(2 pi (s + delta(t)) / lambda + phi), s along the crest-facing direction theta
//   (degrees from north), t along the crests, delta(t) = 0.2 lambda sin(2 pi t / (7 lambda)
//   + phi1) a slight crest sinuosity that never changes the wavelength along s. Wave
//   ripples of this shape and steepness (a / lambda <= 0.1) are the common sandy-seabed
//   bedform (Soulsby, "Dynamics of Marine Sands", 1997, ch. 9; Wiberg & Harris, JGR 99,
//   1994). Only on sand cells, faded to zero at sand patch edges: the weight is
//   clamp(2 (f - 0.5), 0, 1) with f the sand fraction in a square window of side
//   2 max(lambda, 2 m) around the node.
// Material map: a smooth field (3 value-noise octaves, base wavelength 2 patch_size_m)
// thresholded at its own quantiles, so material k (in the order given) takes the cells
// whose field value ranks within its share of the weights: the fractions match the
// weights to one cell, and patches of consecutive materials border each other (like
// sorted sediments). Outcrops then turn their cells into rock ("rock" is appended to the
// material list when absent).
// Every stage draws from its own SplitMix64 seeded by MixSeed(sample_seed, stage), so e.g.
// changing the ripples leaves the relief and materials as they were.
// Real bathymetry (bathymetry_files): the grid is read (ESRI .asc or .png + .png.yaml
// sidecar) and re-centred (NED origin at its centre); relief, slope, outcrops, ripples
// and the depth draw are skipped; materials are drawn as above.
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bathyray/v1/dataset.pb.h"
#include "dynamics_client/dataset/seabed_grid.h"
#include "proto/random.h"

namespace bathyray {

// Seed stages (MixSeed(sample_seed, stage)); values are part of the reproducibility contract.
enum class WorldStage : uint64_t {
  kDepth = 1,
  kRelief = 2,
  kSlope = 3,
  kOutcrops = 4,
  kRipples = 5,
  kMaterials = 6,
  kBathymetryChoice = 7,
  kSurvey = 8,
  kObjects = 9,
  kWater = 10,
  kBathymetryWindow = 11,
};
uint64_t StageSeed(uint64_t sample_seed, WorldStage stage);

// Uniform draw in [range.min, range.max] (one number of *random); both zero gives
// default_value and consumes nothing.
double DrawRange(const v1::UniformRange& range, double default_value, SplitMix64* random);
bool RangeIsSet(const v1::UniformRange& range);
// An integer uniform in {ceil(min), ..., floor(max)} (one number); both zero gives 0.
int DrawCount(const v1::UniformRange& range, SplitMix64* random);

struct Outcrop {
  double north_m = 0, east_m = 0, radius_m = 0, height_m = 0;
};

// What was drawn for a terrain (world.json).
struct TerrainDraw {
  std::string bathymetry_file;  // empty: synthetic
  double mean_depth_m = 0;
  double fractal_amplitude_m = 0, fractal_base_wavelength_m = 0, fractal_hurst = 0;
  uint32_t fractal_octaves = 0;
  double slope_deg = 0, slope_direction_deg = 0;
  std::vector<Outcrop> outcrops;
  bool ripples = false;
  double ripple_amplitude_m = 0, ripple_wavelength_m = 0, ripple_direction_deg = 0;
  double patch_size_m = 0;
  std::vector<double> material_weights;    // normalised, per grid.materials (0 for appended rock)
  std::vector<double> material_fractions;  // of the grid's nodes, per grid.materials
};

// Resolved defaults of a TerrainGenerator (the proto's documented zeros).
double TerrainSizeM(const v1::TerrainGenerator& terrain);
double TerrainCellSizeM(const v1::TerrainGenerator& terrain);

// The synthetic seabed. Expects a validated config (ValidateDatasetWorldConfig).
SeabedGrid SynthesiseTerrain(const v1::TerrainGenerator& terrain, uint64_t sample_seed, TerrainDraw* draw);

// A real bathymetry file (.asc; .png with "<file>.yaml" beside it) as a SeabedGrid centred
// on the NED origin, plus the drawn material map. Throws std::runtime_error naming
// `field` and the file when it cannot be read or parsed, or has NODATA cells.
SeabedGrid LoadBathymetryGrid(const std::string& path, const std::string& field,
                              const v1::TerrainGenerator& terrain, uint64_t sample_seed, TerrainDraw* draw);

// Draws the material codes of grid (already sized) from patches; sets grid->materials.
void DrawMaterialMap(const v1::MaterialPatches& patches, uint64_t sample_seed, SeabedGrid* grid,
                     TerrainDraw* draw);

}  // namespace bathyray
