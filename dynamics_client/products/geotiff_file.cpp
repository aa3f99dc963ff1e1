#include "dynamics_client/products/geotiff_file.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <memory>
#include <stdexcept>

namespace bathyray {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* dataset) const { GDALClose(dataset); }
};

}  // namespace

void WriteGeoTiff(const std::string& path, const MeanGrid& grid, const std::string& crs_wkt,
                  const GeoTiffBand& band) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (driver == nullptr) throw std::runtime_error(path + ": GDAL has no GTiff driver");
  if (grid.cols <= 0 || grid.rows <= 0) throw std::runtime_error(path + ": the grid is empty");
  const char* options[] = {"COMPRESS=DEFLATE", "TILED=YES", nullptr};
  std::unique_ptr<GDALDataset, DatasetCloser> dataset(
      driver->Create(path.c_str(), grid.cols, grid.rows, 1, GDT_Float32, const_cast<char**>(options)));
  if (!dataset) throw std::runtime_error(path + ": GDAL cannot create the GeoTIFF: " + CPLGetLastErrorMsg());
  std::array<double, 6> geotransform = {grid.x_min, grid.cell_m, 0.0, grid.y_max, 0.0, -grid.cell_m};
  dataset->SetGeoTransform(geotransform.data());
  if (!crs_wkt.empty()) {
    OGRSpatialReference srs;
    if (srs.importFromWkt(crs_wkt.c_str()) != OGRERR_NONE || dataset->SetSpatialRef(&srs) != CE_None) {
      throw std::runtime_error(path + ": GDAL cannot set the CRS");
    }
  }
  GDALRasterBand* out = dataset->GetRasterBand(1);
  out->SetNoDataValue(MeanGrid::kNoData);
  out->SetDescription(band.description.c_str());
  out->SetUnitType(band.unit.c_str());
  if (out->RasterIO(GF_Write, 0, 0, grid.cols, grid.rows, const_cast<float*>(grid.values.data()), grid.cols,
                    grid.rows, GDT_Float32, 0, 0, nullptr) != CE_None) {
    throw std::runtime_error(path + ": GDAL write failed: " + CPLGetLastErrorMsg());
  }
  GDALDataset* raw = dataset.release();
  GDALClose(raw);
}

}  // namespace bathyray
