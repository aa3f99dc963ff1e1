// `dynamics_client products`: the GeoTIFFs a surveyor opens directly, made from a run's
// folder after the run (docs/geodesy.md, "Products").
//
// For every side-scan and multibeam log of the run (sensors/NAME.jsonl, and
// vehicles/V/sensors/NAME.jsonl with several vehicles):
//   - NAME_mosaic.tif: the side-scan mosaic (side_scan_mosaic.h), mean level in dB
//     after TVG per ground cell;
//   - NAME_bathymetry.tif: the multibeam's valid detections gridded, mean elevation per
//     cell in metres, positive up (ellipsoidal heights; -depth in local metres);
// in the grid CRS of grid_frame.h, plus products.json listing them. Failed frames are
// skipped; other sensors have no products.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bathyray {

struct ProductsOptions {
  std::string run_dir;
  std::string out_dir;         // "" -> RUN/products
  double bathymetry_cell_m = 1.0;
  double mosaic_cell_m = 0.25;
  // The largest grid made (cells), so a fine cell over a long run is refused, not a
  // memory exhaustion: 16 bytes per cell while gridding.
  uint64_t max_cells = 25'000'000;
};

struct ProductRecord {
  std::string file;      // relative to out_dir
  std::string sensor;    // sensor name (with "VEHICLE/" for several vehicles)
  std::string kind;      // "side_scan_mosaic" or "multibeam_bathymetry"
  uint64_t frames = 0;   // frames that contributed
  uint64_t samples = 0;  // samples or soundings gridded
  int cols = 0, rows = 0;
  uint64_t filled_cells = 0;
  double cell_m = 0.0;
};

struct ProductsReport {
  std::string out_dir;
  std::string crs_name;  // "" in local metres
  std::vector<ProductRecord> products;
};

// Throws std::invalid_argument (bad option, or a run folder without run.json) or
// std::runtime_error (a log line that is not a RenderResult: names file and line).
ProductsReport MakeRunProducts(const ProductsOptions& options);

}  // namespace bathyray
