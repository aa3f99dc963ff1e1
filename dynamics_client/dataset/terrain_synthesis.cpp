#include "dynamics_client/dataset/terrain_synthesis.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "proto/message_file.h"
#include "proto/seabed_material.h"
#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/png_heightmap.h"
#include "proto/text_scan.h"
#include "proto/units.h"

namespace bathyray {
namespace {

using std::numbers::pi;

// Value noise: random lattice values in [-1, 1] (hashed from the lattice point and a
// seed, so no table is stored) blended with Perlin's quintic fade.
class ValueNoise {
 public:
  explicit ValueNoise(uint64_t seed) : seed_(seed) {}

  double operator()(double x, double y) const {
    const double fx = std::floor(x);
    const double fy = std::floor(y);
    const int64_t ix = static_cast<int64_t>(fx);
    const int64_t iy = static_cast<int64_t>(fy);
    const double tx = Fade(x - fx);
    const double ty = Fade(y - fy);
    const double v00 = Lattice(ix, iy), v10 = Lattice(ix + 1, iy);
    const double v01 = Lattice(ix, iy + 1), v11 = Lattice(ix + 1, iy + 1);
    const double a = v00 + tx * (v10 - v00);
    const double b = v01 + tx * (v11 - v01);
    return a + ty * (b - a);
  }

 private:
  static double Fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
  double Lattice(int64_t ix, int64_t iy) const {
    const uint64_t key = (static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffull);
    const uint64_t bits = MixSeed(seed_, key);
    return static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
  }
  uint64_t seed_;
};

// Sum of octaves of value noise, octave o with wavelength lambda0 / 2^o and amplitude
// amplitude * 2^(-hurst o), each with its own lattice and a random offset.
class Fbm {
 public:
  Fbm(uint64_t seed, double amplitude_m, double base_wavelength_m, double hurst, uint32_t octaves) {
    SplitMix64 random(seed);
    double amplitude = amplitude_m;
    double frequency = 1.0 / base_wavelength_m;
    for (uint32_t o = 0; o < octaves; ++o) {
      octaves_.push_back({ValueNoise(random.NextU64()), amplitude, frequency, 1000.0 * random.NextUniform(),
                          1000.0 * random.NextUniform()});
      amplitude *= std::pow(2.0, -hurst);
      frequency *= 2.0;
    }
  }
  double operator()(double x, double y) const {
    double sum = 0.0;
    for (const Octave& octave : octaves_) {
      sum += octave.amplitude_m * octave.noise(x * octave.frequency_per_m + octave.offset_x,
                                               y * octave.frequency_per_m + octave.offset_y);
    }
    return sum;
  }

 private:
  struct Octave {
    ValueNoise noise;
    double amplitude_m, frequency_per_m, offset_x, offset_y;
  };
  std::vector<Octave> octaves_;
};

std::string CanonicalMaterial(const std::string& name) {
  return std::string(MaterialName(*ParseSeabedMaterial(name)));
}

int MaterialIndex(SeabedGrid* grid, const std::string& name) {
  for (std::size_t k = 0; k < grid->materials.size(); ++k) {
    if (grid->materials[k] == name) return static_cast<int>(k);
  }
  grid->materials.push_back(name);
  return static_cast<int>(grid->materials.size() - 1);
}

void ComputeFractions(const SeabedGrid& grid, TerrainDraw* draw) {
  draw->material_fractions.assign(grid.materials.size(), 0.0);
  for (uint8_t code : grid.material_code) draw->material_fractions[code] += 1.0;
  for (double& fraction : draw->material_fractions) fraction /= static_cast<double>(grid.material_code.size());
  draw->material_weights.resize(grid.materials.size(), 0.0);
}

// Fraction of sand nodes in the (2 r + 1)^2 window around each node (summed-area table,
// the window clipped at the grid's edges).
std::vector<double> SandFraction(const SeabedGrid& grid, int sand_code, int radius_cells) {
  const int rows = grid.rows, cols = grid.cols;
  std::vector<double> table(static_cast<std::size_t>(rows + 1) * (cols + 1), 0.0);
  const auto T = [&](int i, int j) -> double& { return table[static_cast<std::size_t>(i) * (cols + 1) + j]; };
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double sand = grid.material_code[static_cast<std::size_t>(i) * cols + j] == sand_code ? 1.0 : 0.0;
      T(i + 1, j + 1) = sand + T(i, j + 1) + T(i + 1, j) - T(i, j);
    }
  }
  std::vector<double> fraction(static_cast<std::size_t>(rows) * cols);
  for (int i = 0; i < rows; ++i) {
    const int i0 = std::max(i - radius_cells, 0), i1 = std::min(i + radius_cells + 1, rows);
    for (int j = 0; j < cols; ++j) {
      const int j0 = std::max(j - radius_cells, 0), j1 = std::min(j + radius_cells + 1, cols);
      const double sum = T(i1, j1) - T(i0, j1) - T(i1, j0) + T(i0, j0);
      fraction[static_cast<std::size_t>(i) * cols + j] = sum / static_cast<double>((i1 - i0) * (j1 - j0));
    }
  }
  return fraction;
}

}  // namespace

uint64_t StageSeed(uint64_t sample_seed, WorldStage stage) {
  return MixSeed(sample_seed, static_cast<uint64_t>(stage));
}

bool RangeIsSet(const v1::UniformRange& range) { return range.min() != 0.0 || range.max() != 0.0; }

double DrawRange(const v1::UniformRange& range, double default_value, SplitMix64* random) {
  if (!RangeIsSet(range)) return default_value;
  return range.min() + (range.max() - range.min()) * random->NextUniform();
}

int DrawCount(const v1::UniformRange& range, SplitMix64* random) {
  if (!RangeIsSet(range)) return 0;
  const double low = std::ceil(range.min());
  const double high = std::floor(range.max());
  const double value = std::floor(low + (high - low + 1.0) * random->NextUniform());
  return static_cast<int>(std::min(value, high));
}

double TerrainSizeM(const v1::TerrainGenerator& terrain) { return terrain.size_m() == 0.0 ? 200.0 : terrain.size_m(); }
double TerrainCellSizeM(const v1::TerrainGenerator& terrain) {
  return terrain.cell_size_m() == 0.0 ? 0.5 : terrain.cell_size_m();
}

void DrawMaterialMap(const v1::MaterialPatches& patches, uint64_t sample_seed, SeabedGrid* grid, TerrainDraw* draw) {
  grid->materials.clear();
  std::vector<double> weights;
  for (const v1::MaterialWeight& entry : patches.materials()) {
    grid->materials.push_back(CanonicalMaterial(entry.material()));
    weights.push_back(entry.weight());
  }
  if (grid->materials.empty()) {
    grid->materials.push_back("sand");
    weights.push_back(1.0);
  }
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  for (double& weight : weights) weight /= total;
  const std::size_t nodes = static_cast<std::size_t>(grid->rows) * grid->cols;
  grid->material_code.assign(nodes, 0);
  draw->patch_size_m = patches.patch_size_m() == 0.0 ? 40.0 : patches.patch_size_m();
  if (weights.size() > 1) {
    const Fbm field(StageSeed(sample_seed, WorldStage::kMaterials), 1.0, 2.0 * draw->patch_size_m, 0.7, 3);
    std::vector<double> value(nodes);
    for (int i = 0; i < grid->rows; ++i) {
      for (int j = 0; j < grid->cols; ++j) {
        value[static_cast<std::size_t>(i) * grid->cols + j] =
            field(grid->x0_m + i * grid->cell_size_m, grid->y0_m + j * grid->cell_size_m);
      }
    }
    std::vector<uint32_t> order(nodes);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      return value[a] < value[b] || (value[a] == value[b] && a < b);
    });
    double cumulative = 0.0;
    std::size_t start = 0;
    for (std::size_t k = 0; k < weights.size(); ++k) {
      cumulative += weights[k];
      const std::size_t end = k + 1 == weights.size()
                                  ? nodes
                                  : std::min(nodes, static_cast<std::size_t>(std::llround(cumulative * nodes)));
      for (std::size_t n = start; n < end; ++n) grid->material_code[order[n]] = static_cast<uint8_t>(k);
      start = std::max(start, end);
    }
  }
  ComputeFractions(*grid, draw);
  draw->material_weights = weights;
}

SeabedGrid SynthesiseTerrain(const v1::TerrainGenerator& terrain, uint64_t sample_seed, TerrainDraw* draw) {
  *draw = TerrainDraw();
  const double size_m = TerrainSizeM(terrain);
  const double cell_m = TerrainCellSizeM(terrain);
  SeabedGrid grid;
  grid.cell_size_m = cell_m;
  grid.rows = grid.cols = static_cast<int>(std::llround(size_m / cell_m)) + 1;
  grid.x0_m = grid.y0_m = -0.5 * (grid.rows - 1) * cell_m;
  const std::size_t nodes = static_cast<std::size_t>(grid.rows) * grid.cols;

  DrawMaterialMap(terrain.materials(), sample_seed, &grid, draw);

  SplitMix64 depth_random(StageSeed(sample_seed, WorldStage::kDepth));
  draw->mean_depth_m = DrawRange(terrain.depth_m(), 30.0, &depth_random);
  grid.depth_m.assign(nodes, draw->mean_depth_m);
  const auto node_x = [&](int i) { return grid.x0_m + i * cell_m; };
  const auto node_y = [&](int j) { return grid.y0_m + j * cell_m; };
  const auto depth_at = [&](int i, int j) -> double& { return grid.depth_m[static_cast<std::size_t>(i) * grid.cols + j]; };

  SplitMix64 slope_random(StageSeed(sample_seed, WorldStage::kSlope));
  draw->slope_deg = DrawRange(terrain.slope().slope_deg(), 0.0, &slope_random);
  draw->slope_direction_deg = DrawRange(terrain.slope().direction_deg(), 0.0, &slope_random);
  if (draw->slope_deg != 0.0) {
    const double gradient = std::tan(draw->slope_deg * kDegToRad);
    const double gx = gradient * std::cos(draw->slope_direction_deg * kDegToRad);
    const double gy = gradient * std::sin(draw->slope_direction_deg * kDegToRad);
    for (int i = 0; i < grid.rows; ++i) {
      for (int j = 0; j < grid.cols; ++j) depth_at(i, j) += gx * node_x(i) + gy * node_y(j);
    }
  }

  SplitMix64 relief_random(StageSeed(sample_seed, WorldStage::kRelief));
  const v1::FractalRelief& fractal = terrain.fractal();
  draw->fractal_amplitude_m = DrawRange(fractal.amplitude_m(), 0.0, &relief_random);
  draw->fractal_base_wavelength_m = fractal.base_wavelength_m() == 0.0 ? 0.5 * size_m : fractal.base_wavelength_m();
  draw->fractal_hurst = fractal.hurst() == 0.0 ? 0.8 : fractal.hurst();
  draw->fractal_octaves = fractal.octaves() == 0 ? 6 : fractal.octaves();
  if (draw->fractal_amplitude_m > 0.0) {
    const Fbm fbm(relief_random.NextU64(), draw->fractal_amplitude_m, draw->fractal_base_wavelength_m,
                  draw->fractal_hurst, draw->fractal_octaves);
    for (int i = 0; i < grid.rows; ++i) {
      for (int j = 0; j < grid.cols; ++j) depth_at(i, j) -= fbm(node_x(i), node_y(j));
    }
  }

  SplitMix64 outcrop_random(StageSeed(sample_seed, WorldStage::kOutcrops));
  const v1::RockOutcrops& outcrops = terrain.outcrops();
  const int outcrop_count = DrawCount(outcrops.count(), &outcrop_random);
  if (outcrop_count > 0) {
    const int rock = MaterialIndex(&grid, "rock");
    for (int k = 0; k < outcrop_count; ++k) {
      Outcrop mound;
      mound.north_m = grid.x0_m + (grid.rows - 1) * cell_m * outcrop_random.NextUniform();
      mound.east_m = grid.y0_m + (grid.cols - 1) * cell_m * outcrop_random.NextUniform();
      mound.radius_m = DrawRange(outcrops.radius_m(), 5.0, &outcrop_random);
      mound.height_m = DrawRange(outcrops.height_m(), 1.0, &outcrop_random);
      draw->outcrops.push_back(mound);
      const int i0 = std::max(0, static_cast<int>(std::floor((mound.north_m - mound.radius_m - grid.x0_m) / cell_m)));
      const int i1 = std::min(grid.rows - 1, static_cast<int>(std::ceil((mound.north_m + mound.radius_m - grid.x0_m) / cell_m)));
      const int j0 = std::max(0, static_cast<int>(std::floor((mound.east_m - mound.radius_m - grid.y0_m) / cell_m)));
      const int j1 = std::min(grid.cols - 1, static_cast<int>(std::ceil((mound.east_m + mound.radius_m - grid.y0_m) / cell_m)));
      for (int i = i0; i <= i1; ++i) {
        for (int j = j0; j <= j1; ++j) {
          const double d2 = (std::pow(node_x(i) - mound.north_m, 2) + std::pow(node_y(j) - mound.east_m, 2)) /
                            (mound.radius_m * mound.radius_m);
          if (d2 >= 1.0) continue;
          depth_at(i, j) -= mound.height_m * (1.0 - d2) * (1.0 - d2);
          grid.material_code[static_cast<std::size_t>(i) * grid.cols + j] = static_cast<uint8_t>(rock);
        }
      }
    }
  }

  SplitMix64 ripple_random(StageSeed(sample_seed, WorldStage::kRipples));
  const v1::SandRipples& ripples = terrain.ripples();
  draw->ripples = ripples.probability() > 0.0 && ripple_random.NextUniform() < ripples.probability();
  const auto sand = std::find(grid.materials.begin(), grid.materials.end(), "sand");
  if (draw->ripples && sand != grid.materials.end()) {
    draw->ripple_amplitude_m = DrawRange(ripples.amplitude_m(), 0.05, &ripple_random);
    draw->ripple_wavelength_m = DrawRange(ripples.wavelength_m(), 1.0, &ripple_random);
    draw->ripple_direction_deg = DrawRange(ripples.direction_deg(), 0.0, &ripple_random);
    const double phase = 2.0 * pi * ripple_random.NextUniform();
    const double sinuosity_phase = 2.0 * pi * ripple_random.NextUniform();
    const double lambda = draw->ripple_wavelength_m;
    const double c = std::cos(draw->ripple_direction_deg * kDegToRad);
    const double s = std::sin(draw->ripple_direction_deg * kDegToRad);
    const int sand_code = static_cast<int>(sand - grid.materials.begin());
    const int radius_cells = std::max(1, static_cast<int>(std::ceil(std::max(lambda, 2.0) / cell_m)));
    const std::vector<double> fraction = SandFraction(grid, sand_code, radius_cells);
    for (int i = 0; i < grid.rows; ++i) {
      for (int j = 0; j < grid.cols; ++j) {
        const std::size_t n = static_cast<std::size_t>(i) * grid.cols + j;
        if (grid.material_code[n] != sand_code) continue;
        const double weight = std::clamp(2.0 * (fraction[n] - 0.5), 0.0, 1.0);
        if (weight == 0.0) continue;
        const double along_m = c * node_x(i) + s * node_y(j);
        const double crest_m = -s * node_x(i) + c * node_y(j);
        const double delta_m = 0.2 * lambda * std::sin(2.0 * pi * crest_m / (7.0 * lambda) + sinuosity_phase);
        grid.depth_m[n] -= weight * draw->ripple_amplitude_m * std::sin(2.0 * pi * (along_m + delta_m) / lambda + phase);
      }
    }
  } else {
    draw->ripples = false;
  }
  grid.Quantise();
  ComputeFractions(grid, draw);
  return grid;
}

SeabedGrid LoadBathymetryGrid(const std::string& path, const std::string& field, const v1::TerrainGenerator& terrain,
                              uint64_t sample_seed, TerrainDraw* draw) {
  *draw = TerrainDraw();
  draw->bathymetry_file = path;
  ElevationGrid elevation;
  try {
    const std::string extension = LowercaseExtension(path);
    const std::string content = ReadFileBytes(path);
    if (extension == ".asc") {
      elevation = ParseEsriAsciiGrid(content, path);
    } else if (extension == ".png") {
      elevation = ParsePngHeightmap(content, ReadFileBytes(path + ".yaml"), path);
    } else {
      throw std::runtime_error("unsupported bathymetry extension '" + extension + "' (supported: .asc, .png)");
    }
  } catch (const std::exception& error) {
    throw std::runtime_error(field + ": " + error.what());
  }
  if (elevation.rows < 2 || elevation.cols < 2) {
    throw std::runtime_error(field + ": " + path + ": needs at least 2 x 2 cells");
  }
  SeabedGrid grid;
  grid.rows = elevation.rows;
  grid.cols = elevation.cols;
  grid.cell_size_m = elevation.cell_size_m;
  grid.x0_m = -0.5 * (grid.rows - 1) * grid.cell_size_m;
  grid.y0_m = -0.5 * (grid.cols - 1) * grid.cell_size_m;
  grid.depth_m.resize(static_cast<std::size_t>(grid.rows) * grid.cols);
  double sum_m = 0.0;
  for (int r = 0; r < elevation.rows; ++r) {
    for (int c = 0; c < elevation.cols; ++c) {
      const float value = elevation.elevation_m[static_cast<std::size_t>(r) * elevation.cols + c];
      if (std::isnan(value)) {
        throw std::runtime_error(field + ": " + path + ": row " + std::to_string(r + 1) + ", column " +
                                 std::to_string(c + 1) + " has no data; dataset worlds need a full grid");
      }
      const int i = grid.rows - 1 - r;
      grid.depth_m[static_cast<std::size_t>(i) * grid.cols + c] = -static_cast<double>(value);
      sum_m -= value;
    }
  }
  grid.Quantise();
  draw->mean_depth_m = sum_m / static_cast<double>(grid.depth_m.size());
  DrawMaterialMap(terrain.materials(), sample_seed, &grid, draw);
  return grid;
}

}  // namespace bathyray
