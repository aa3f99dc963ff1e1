#include "proto/scene_upload.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bathyray {
namespace {

using ::testing::HasSubstr;

v1::SceneDescription SceneWith(const std::string& terrain_name) {
  v1::SceneDescription scene;
  scene.mutable_terrain()->mutable_file()->set_name(terrain_name);
  scene.mutable_terrain()->mutable_file()->set_content("bytes");
  return scene;
}

TEST(SceneUploadGeoTest, GdalReadsEveryRasterButThePlainAscPngAndSoundings) {
  EXPECT_TRUE(ReadsTerrainWithGdal(SceneWith("site.tif").terrain()));
  EXPECT_TRUE(ReadsTerrainWithGdal(SceneWith("gebco.NC").terrain()));
  EXPECT_FALSE(ReadsTerrainWithGdal(SceneWith("bay.asc").terrain()));
  EXPECT_FALSE(ReadsTerrainWithGdal(SceneWith("bay.png").terrain()));
  EXPECT_FALSE(ReadsTerrainWithGdal(SceneWith("bay.xyz").terrain()));
  EXPECT_FALSE(ReadsTerrainWithGdal(SceneWith("bay.csv").terrain()));
  v1::SceneDescription asc = SceneWith("bay.asc");
  asc.mutable_terrain()->set_crs("EPSG:32631");
  EXPECT_TRUE(ReadsTerrainWithGdal(asc.terrain()));
  asc.mutable_terrain()->clear_crs();
  asc.mutable_terrain()->set_overview_level(1);
  EXPECT_TRUE(ReadsTerrainWithGdal(asc.terrain()));
}

TEST(SceneUploadGeoTest, GeoFieldsAreCheckedAndOnlyForGdalRasters) {
  v1::SceneDescription scene = SceneWith("site.tif");
  EXPECT_EQ(ValidateSceneDescription(scene), "");
  v1::RasterBounds* bounds = scene.mutable_terrain()->mutable_bounds();
  bounds->set_x_min(10);
  bounds->set_y_min(0);
  bounds->set_x_max(5);
  bounds->set_y_max(1);
  EXPECT_EQ(ValidateSceneDescription(scene),
            "scene.terrain.bounds [10, 0, 5, 1] must be finite with x_min < x_max and y_min < y_max");
  bounds->set_x_max(20);
  EXPECT_EQ(ValidateSceneDescription(scene), "");
  scene.mutable_terrain()->mutable_geo_origin()->set_lat_deg(95);
  EXPECT_EQ(ValidateSceneDescription(scene),
            "scene.terrain.geo_origin (lat_deg 95, lon_deg 0) must lie within [-90, 90] x [-180, 180]");

  v1::SceneDescription png = SceneWith("bay.png");
  png.mutable_terrain()->set_overview_level(2);
  EXPECT_THAT(ValidateSceneDescription(png),
              HasSubstr("scene.terrain.overview_level is only for rasters GDAL reads, not 'bay.png'"));
  v1::SceneDescription xyz = SceneWith("bay.xyz");
  xyz.mutable_terrain()->set_crs("EPSG:4326");
  EXPECT_THAT(ValidateSceneDescription(xyz), HasSubstr("scene.terrain.crs is only for rasters GDAL reads"));
}

TEST(SceneUploadGeoTest, GeoFieldsChangeTheIdOnlyWhenSet) {
  v1::SceneDescription scene = SceneWith("site.tif");
  const std::string plain = ComputeSceneId(scene);
  scene.mutable_terrain()->mutable_bounds();
  const std::string with_bounds = ComputeSceneId(scene);
  EXPECT_NE(with_bounds, plain);
  scene.mutable_terrain()->clear_bounds();
  EXPECT_EQ(ComputeSceneId(scene), plain);
  scene.mutable_terrain()->set_overview_level(1);
  const std::string with_level = ComputeSceneId(scene);
  scene.mutable_terrain()->set_overview_level(0);
  scene.mutable_terrain()->set_crs("EPSG:32631");
  const std::string with_crs = ComputeSceneId(scene);
  scene.mutable_terrain()->clear_crs();
  scene.mutable_terrain()->mutable_geo_origin()->set_lat_deg(43.3);
  const std::string with_origin = ComputeSceneId(scene);
  scene.mutable_terrain()->mutable_geo_origin()->set_lat_deg(43.4);
  EXPECT_NE(ComputeSceneId(scene), with_origin);
  for (const std::string& id : {with_level, with_crs, with_origin}) {
    EXPECT_NE(id, plain);
    EXPECT_NE(id, with_bounds);
  }
  EXPECT_NE(with_level, with_crs);
  EXPECT_NE(with_crs, with_origin);
}

}  // namespace
}  // namespace bathyray
