// dynamics_client-products: a run's side-scan mosaic and multibeam bathymetry as
// GeoTIFF (`dynamics_client products ...` runs it, git-style; run_products.h). A tool
// of its own so that the thin client links no GDAL.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "dynamics_client/products/run_products.h"
#include "proto/tool_main.h"

int main(int argc, char** argv) {
  return bathyray::SubcommandToolMain(
      argc, argv, "products", "Bathyray survey products (dynamics_client products).",
      [](CLI::App& app) {
        auto options = std::make_shared<bathyray::ProductsOptions>();
        CLI::App* command = app.add_subcommand(
            "products", "a run's side-scan mosaic and gridded multibeam bathymetry as GeoTIFF");
        command->add_option("--run", options->run_dir, "a run's --out folder (with run.json)")
            ->required()->check(CLI::ExistingDirectory);
        command->add_option("--out", options->out_dir, "output folder (default RUN/products)");
        command->add_option("--bathymetry-cell-m", options->bathymetry_cell_m,
                            "multibeam grid cell, metres (default 1)");
        command->add_option("--mosaic-cell-m", options->mosaic_cell_m,
                            "side-scan mosaic cell, metres (default 0.25)");
        return std::function<int()>([options] {
          const bathyray::ProductsReport report = bathyray::MakeRunProducts(*options);
          std::printf("Bathyray products: %s\n", report.out_dir.c_str());
          std::printf("  crs       %s\n", report.crs_name.empty() ? "none (local metres)" : report.crs_name.c_str());
          for (const bathyray::ProductRecord& p : report.products) {
            std::printf("  %-9s %s: %d x %d cells of %g m, %llu filled, from %llu frames\n",
                        p.kind == "side_scan_mosaic" ? "mosaic" : "bathy", p.file.c_str(), p.cols, p.rows,
                        p.cell_m, static_cast<unsigned long long>(p.filled_cells),
                        static_cast<unsigned long long>(p.frames));
          }
          if (report.products.empty()) std::printf("  (no side-scan or multibeam frames in the run)\n");
          return 0;
        });
      });
}
