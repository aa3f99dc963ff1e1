#include "dynamics_client/products/run_products.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "bathyray/v1/render_service.pb.h"
#include "dynamics_client/products/geotiff_file.h"
#include "dynamics_client/products/grid_frame.h"
#include "dynamics_client/products/mean_grid.h"
#include "dynamics_client/products/side_scan_mosaic.h"
#include "proto/checks.h"

namespace bathyray {
namespace {

namespace fs = std::filesystem;

GridFrame ReadGridFrame(const fs::path& run_json) {
  std::ifstream in(run_json);
  if (!in) throw std::invalid_argument(run_json.string() + ": cannot open (is this a run's --out folder?)");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(run_json.string() + ": not JSON: " + e.what());
  }
  if (!json.contains("geo")) return GridFrame();
  const nlohmann::json& geo = json["geo"];
  if (!geo.contains("crs_wkt") || !geo["crs_wkt"].is_string() || !geo.contains("geo_origin") ||
      !geo["geo_origin"].contains("lat_deg") || !geo["geo_origin"].contains("lon_deg")) {
    throw std::invalid_argument(run_json.string() + ": geo needs crs_wkt and geo_origin {lat_deg, lon_deg}");
  }
  return GridFrame(geo["crs_wkt"].get<std::string>(), geo["geo_origin"]["lat_deg"].get<double>(),
                   geo["geo_origin"]["lon_deg"].get<double>());
}

// Grid samples of points p_W and their values, mapped through the frame in batches.
void AppendGridSamples(const GridFrame& frame, std::vector<Eigen::Vector3d>* points_W,
                       const std::vector<float>& values, bool value_is_height,
                       std::vector<GridSample>* out) {
  frame.GridFromNed(*points_W);
  for (size_t i = 0; i < points_W->size(); ++i) {
    const Eigen::Vector3d& p = (*points_W)[i];
    out->push_back({p.x(), p.y(), value_is_height ? static_cast<float>(p.z()) : values[i]});
  }
  points_W->clear();
}

struct SensorLogProducts {
  uint64_t side_scan_frames = 0, multibeam_frames = 0;
  std::vector<GridSample> mosaic, bathymetry;
};

SensorLogProducts ReadSensorLog(const fs::path& jsonl, const GridFrame& frame) {
  std::ifstream in(jsonl);
  if (!in) throw std::runtime_error(jsonl.string() + ": cannot open");
  SensorLogProducts out;
  google::protobuf::util::JsonParseOptions parse;
  std::string line;
  std::vector<Eigen::Vector3d> points_W;
  std::vector<float> levels_db;
  v1::RenderResult result;
  for (uint64_t line_number = 1; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    result.Clear();
    const auto status = google::protobuf::util::JsonStringToMessage(line, &result, parse);
    if (!status.ok()) {
      throw std::runtime_error(jsonl.string() + ":" + std::to_string(line_number) +
                               ": not a RenderResult: " + std::string(status.message()));
    }
    if (result.status_code() != 0) continue;
    if (result.has_side_scan()) {
      levels_db.clear();
      AppendMosaicSamples(result.side_scan(), &points_W, &levels_db);
      AppendGridSamples(frame, &points_W, levels_db, false, &out.mosaic);
      ++out.side_scan_frames;
    } else if (result.has_multibeam()) {
      for (const v1::MultibeamBeam& beam : result.multibeam().beams()) {
        if (!beam.valid() || beam.point_ned_m_size() != 3) continue;
        points_W.emplace_back(beam.point_ned_m(0), beam.point_ned_m(1), beam.point_ned_m(2));
      }
      AppendGridSamples(frame, &points_W, {}, true, &out.bathymetry);
      ++out.multibeam_frames;
    } else {
      return out;  // another kind of sensor: no products
    }
  }
  return out;
}

// The sensor logs of a run: sensors/*.jsonl, or vehicles/V/sensors/*.jsonl; sorted, so
// the products come in the same order on every machine.
std::vector<std::pair<std::string, fs::path>> SensorLogs(const fs::path& run) {
  std::vector<std::pair<std::string, fs::path>> logs;
  auto add_folder = [&](const fs::path& folder, const std::string& prefix) {
    if (!fs::is_directory(folder)) return;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() != ".jsonl") continue;
      logs.emplace_back(prefix + entry.path().stem().string(), entry.path());
    }
  };
  add_folder(run / "sensors", "");
  if (fs::is_directory(run / "vehicles")) {
    for (const fs::directory_entry& vehicle : fs::directory_iterator(run / "vehicles")) {
      add_folder(vehicle.path() / "sensors", vehicle.path().filename().string() + "/");
    }
  }
  std::sort(logs.begin(), logs.end());
  return logs;
}

std::string FileNameOf(std::string sensor, const char* suffix) {
  std::replace(sensor.begin(), sensor.end(), '/', '_');
  return sensor + suffix;
}

void WriteProductsJson(const ProductsReport& report, const ProductsOptions& options, const fs::path& path) {
  nlohmann::ordered_json json;
  json["run"] = options.run_dir;
  json["crs"] = report.crs_name;
  json["products"] = nlohmann::ordered_json::array();
  for (const ProductRecord& p : report.products) {
    nlohmann::ordered_json item;
    item["file"] = p.file;
    item["sensor"] = p.sensor;
    item["kind"] = p.kind;
    item["frames"] = p.frames;
    item["samples"] = p.samples;
    item["cell_m"] = p.cell_m;
    item["cols"] = p.cols;
    item["rows"] = p.rows;
    item["filled_cells"] = p.filled_cells;
    json["products"].push_back(item);
  }
  std::ofstream out(path);
  out << json.dump(2) << '\n';
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace

ProductsReport MakeRunProducts(const ProductsOptions& options) {
  RequirePositive(options.bathymetry_cell_m, "--bathymetry-cell-m");
  RequirePositive(options.mosaic_cell_m, "--mosaic-cell-m");
  const fs::path run(options.run_dir);
  const GridFrame frame = ReadGridFrame(run / "run.json");
  ProductsReport report;
  report.out_dir = options.out_dir.empty() ? (run / "products").string() : options.out_dir;
  report.crs_name = frame.crs_name();
  fs::create_directories(report.out_dir);
  for (const auto& [sensor, jsonl] : SensorLogs(run)) {
    const SensorLogProducts logs = ReadSensorLog(jsonl, frame);
    auto write = [&](const std::vector<GridSample>& samples, uint64_t frames, double cell_m, const char* field,
                     const char* suffix, const char* kind, const GeoTiffBand& band) {
      if (samples.empty()) return;
      const MeanGrid grid = GridMeans(samples, cell_m, field, options.max_cells);
      ProductRecord record{FileNameOf(sensor, suffix), sensor, kind, frames, samples.size(),
                           grid.cols, grid.rows, grid.filled_cells(), cell_m};
      WriteGeoTiff((fs::path(report.out_dir) / record.file).string(), grid, frame.crs_wkt(), band);
      report.products.push_back(record);
    };
    write(logs.mosaic, logs.side_scan_frames, options.mosaic_cell_m, "--mosaic-cell-m", "_mosaic.tif",
          "side_scan_mosaic", {"side-scan level after TVG, dB re 1 uPa", "dB"});
    write(logs.bathymetry, logs.multibeam_frames, options.bathymetry_cell_m, "--bathymetry-cell-m",
          "_bathymetry.tif", "multibeam_bathymetry",
          {frame.georeferenced() ? "elevation, m above the WGS 84 ellipsoid (positive up)"
                                 : "elevation, m (-z of the scene's NED frame)",
           "metre"});
  }
  WriteProductsJson(report, options, fs::path(report.out_dir) / "products.json");
  return report;
}

}  // namespace bathyray
