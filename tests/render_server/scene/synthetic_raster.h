// Synthetic rasters for the GDAL terrain tests, written with GDAL's own API to the bytes
// of a file (nothing committed, nothing on disk).
#pragma once

#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bathyray/v1/scene.pb.h"

namespace bathyray::scene_test {

inline constexpr float kNoData = -9999.0f;

// A synthetic raster, written with GDAL's own API to the bytes of a file.
struct RasterSpec {
  std::string driver = "GTiff";
  int rows = 0, cols = 0;
  std::array<double, 6> geotransform{};
  std::string crs;  // "" = none
  std::function<float(int row, int col)> value;
  std::vector<int> overview_factors;
  std::vector<std::string> options;
};

inline std::string WriteRaster(const RasterSpec& spec) {
  GDALAllRegister();
  static int next = 0;
  const std::string path = "/vsimem/gdal_raster_test_" + std::to_string(next++) + ".tif";
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(spec.driver.c_str());
  EXPECT_NE(driver, nullptr);
  std::vector<const char*> options;
  for (const std::string& option : spec.options) options.push_back(option.c_str());
  options.push_back(nullptr);
  GDALDataset* dataset =
      driver->Create(path.c_str(), spec.cols, spec.rows, 1, GDT_Float32, const_cast<char**>(options.data()));
  EXPECT_NE(dataset, nullptr);
  std::array<double, 6> gt = spec.geotransform;
  dataset->SetGeoTransform(gt.data());
  if (!spec.crs.empty()) {
    OGRSpatialReference srs;
    EXPECT_EQ(srs.SetFromUserInput(spec.crs.c_str()), OGRERR_NONE);
    dataset->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = dataset->GetRasterBand(1);
  band->SetNoDataValue(kNoData);
  if (spec.value) {
    std::vector<float> values(static_cast<size_t>(spec.rows) * spec.cols);
    for (int r = 0; r < spec.rows; ++r) {
      for (int c = 0; c < spec.cols; ++c) values[static_cast<size_t>(r) * spec.cols + c] = spec.value(r, c);
    }
    EXPECT_EQ(band->RasterIO(GF_Write, 0, 0, spec.cols, spec.rows, values.data(), spec.cols, spec.rows, GDT_Float32,
                             0, 0, nullptr),
              CE_None);
  }
  if (!spec.overview_factors.empty()) {
    std::vector<int> factors = spec.overview_factors;
    EXPECT_EQ(dataset->BuildOverviews("NEAREST", static_cast<int>(factors.size()), factors.data(), 0, nullptr,
                                      nullptr, nullptr),
              CE_None);
  }
  GDALClose(dataset);
  vsi_l_offset length = 0;
  GByte* bytes = VSIGetMemFileBuffer(path.c_str(), &length, /*bUnlinkAndSeize=*/TRUE);
  std::string content(reinterpret_cast<const char*>(bytes), static_cast<size_t>(length));
  CPLFree(bytes);
  return content;
}

// A sloping plane in UTM zone 31N (EPSG:32631): cells x cells of 5 m from the corner
// (690000 E, 4797000 N), elevation_m at the centre, rising rise_east per metre east and
// rise_south per metre south.
inline RasterSpec UtmPlane(int cells, double elevation_m, double rise_east, double rise_south) {
  RasterSpec spec;
  spec.rows = cells;
  spec.cols = cells;
  spec.crs = "EPSG:32631";
  spec.geotransform = {690000.0, 5.0, 0.0, 4797000.0, 0.0, -5.0};
  const double centre = 0.5 * (cells - 1);
  spec.value = [=](int r, int c) {
    return static_cast<float>(elevation_m + 5.0 * (rise_east * (c - centre) + rise_south * (r - centre)));
  };
  return spec;
}

// A scene whose terrain is the raster, as file_name.
inline v1::SceneDescription SceneOfRaster(const std::string& file_name, const RasterSpec& spec) {
  v1::SceneDescription scene;
  scene.set_name(file_name);
  scene.mutable_terrain()->mutable_file()->set_name(file_name);
  scene.mutable_terrain()->mutable_file()->set_content(WriteRaster(spec));
  return scene;
}

// Band 1 of a raster's bytes at the CRS coordinates (x, y), as GDAL reads its cells,
// interpolated bilinearly between the four nearest cell centres (exact for a plane).
inline double GdalValueAt(const std::string& content, double x, double y) {
  const std::string path = "/vsimem/gdal_value_at.tif";
  VSIFCloseL(VSIFileFromMemBuffer(path.c_str(), reinterpret_cast<GByte*>(const_cast<char*>(content.data())),
                                  content.size(), FALSE));
  GDALDataset* dataset = GDALDataset::Open(path.c_str(), GDAL_OF_RASTER);
  std::array<double, 6> gt{};
  dataset->GetGeoTransform(gt.data());
  const double u = (x - gt[0]) / gt[1] - 0.5, v = (y - gt[3]) / gt[5] - 0.5;
  const int c = static_cast<int>(std::floor(u)), r = static_cast<int>(std::floor(v));
  std::array<float, 4> cells{};
  EXPECT_EQ(dataset->GetRasterBand(1)->RasterIO(GF_Read, c, r, 2, 2, cells.data(), 2, 2, GDT_Float32, 0, 0, nullptr),
            CE_None);
  GDALClose(dataset);
  VSIUnlink(path.c_str());
  const double fu = u - c, fv = v - r;
  return (1 - fv) * ((1 - fu) * cells[0] + fu * cells[1]) + fv * ((1 - fu) * cells[2] + fu * cells[3]);
}

}  // namespace bathyray::scene_test
