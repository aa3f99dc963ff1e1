#include "render_server/scene/scene_memory_estimate.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>

#include "render_server/camera/tiled_geometry.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_error.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::bathyray::testing::BoxOff;
using ::bathyray::testing::FlatSeabedAsc;
using ::bathyray::testing::HeaderOnlyPng;

v1::SceneDescription TerrainScene(const std::string& name, const std::string& content,
                                  const std::string& sidecar = "") {
  v1::SceneDescription scene;
  scene.mutable_terrain()->mutable_file()->set_name(name);
  scene.mutable_terrain()->mutable_file()->set_content(content);
  scene.mutable_terrain()->mutable_file()->set_sidecar_content(sidecar);
  return scene;
}

void AddObject(v1::SceneDescription* scene, uint32_t id, const std::string& name, const std::string& content) {
  v1::SceneObject* object = scene->add_objects();
  object->set_id(id);
  object->mutable_mesh()->set_name(name);
  object->mutable_mesh()->set_content(content);
  object->mutable_pose_ned()->mutable_orientation()->set_w(1.0);
  object->mutable_pose_ned()->mutable_position_m()->set_z(10.0);
}

// Full grids: the estimate's counts are the built scene's, its bytes an upper bound of
// what the scene reports holding, within 25 % of it (Embree's measured 72-85 B per
// triangle are counted as 88).
TEST(SceneMemoryEstimateTest, FullGridBoundsTheBuiltSceneWithinAQuarter) {
  for (int cells : {33, 129}) {
    const v1::SceneDescription description = TerrainScene("flat.asc", FlatSeabedAsc(20.0, cells, 2.0));
    const SceneMemoryEstimate estimate = EstimateSceneMemory(description, 0);
    const auto scene = BuildScene(description);
    EXPECT_EQ(estimate.vertices, scene->info().vertex_count());
    EXPECT_EQ(estimate.triangles, scene->info().triangle_count());
    EXPECT_EQ(estimate.camera_bytes, 0u) << "no contexts, no camera geometry";
    EXPECT_GE(estimate.held_bytes, scene->memory_bytes());
    EXPECT_LE(static_cast<double>(estimate.held_bytes), 1.25 * static_cast<double>(scene->memory_bytes()));
    EXPECT_GT(estimate.build_bytes, estimate.held_bytes) << "a build needs its parse buffers too";
    EXPECT_EQ(estimate.largest_file, "flat.asc");
    EXPECT_EQ(estimate.largest_shape, std::to_string(cells) + " x " + std::to_string(cells) + " cells");
  }
}

// The camera's share: the tiled geometry once, plus a copy per context, each an upper
// bound of what BuildTiledGeometry makes of the scene.
TEST(SceneMemoryEstimateTest, CameraShareBoundsTheTiledGeometryPerContext) {
  v1::SceneDescription description = TerrainScene("flat.asc", FlatSeabedAsc(20.0, 65, 2.0));
  AddObject(&description, 1, "box.off", BoxOff(2.0, 1.0, 1.0));
  const auto scene = BuildScene(description);
  const auto tiles = BuildTiledGeometry(*scene);
  const uint64_t tiled_bytes = tiles->vertices.size() * sizeof(float) + tiles->indices.size() * sizeof(uint32_t);
  const SceneMemoryEstimate one = EstimateSceneMemory(description, 1);
  const SceneMemoryEstimate two = EstimateSceneMemory(description, 2);
  EXPECT_GE(one.camera_bytes, 2 * tiled_bytes);
  EXPECT_LE(one.camera_bytes, 2 * 3 * tiled_bytes) << "three levels of detail at most";
  EXPECT_NEAR(static_cast<double>(two.camera_bytes), 1.5 * static_cast<double>(one.camera_bytes), 2.0);
  EXPECT_EQ(two.held_bytes - two.camera_bytes, one.held_bytes - one.camera_bytes);
}

TEST(SceneMemoryEstimateTest, PngHeaderAloneGivesTheEstimate) {
  const v1::SceneDescription description =
      TerrainScene("big.png", HeaderOnlyPng(10000, 10000, 16), "cell_size_m: 1\nelevation_scale_m: 0.01\n");
  const SceneMemoryEstimate estimate = EstimateSceneMemory(description, 2);
  EXPECT_EQ(estimate.largest_file, "big.png");
  EXPECT_EQ(estimate.largest_shape, "10000 x 10000 cells");
  EXPECT_EQ(estimate.vertices, 100'000'000u);
  EXPECT_EQ(estimate.triangles, 2u * 9999u * 9999u);
  // 1e8 cells: about 200 B each held by the scene, more while building.
  EXPECT_GT(estimate.build_bytes, 20ull << 30);
  EXPECT_LT(estimate.build_bytes, 60ull << 30);
}

// A header claiming 10^6 x 10^6 cells with three values after it: the file can hold at
// most one value per two bytes, so the estimate stays small and the reader refuses it.
TEST(SceneMemoryEstimateTest, AscHeaderIsBoundedByWhatTheFileCanHold) {
  const std::string content = "ncols 1000000\nnrows 1000000\nxllcenter 0\nyllcenter 0\ncellsize 1\n1 2 3\n";
  const v1::SceneDescription description = TerrainScene("huge.asc", content);
  const SceneMemoryEstimate estimate = EstimateSceneMemory(description, 2);
  EXPECT_LT(estimate.build_bytes, 1u << 20);
  EXPECT_THROW(BuildScene(description), SceneError);
}

TEST(SceneMemoryEstimateTest, SoundingsBoundTheirDelaunayMesh) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> position(0.0, 100.0);
  std::ostringstream xyz;
  for (int i = 0; i < 500; ++i) xyz << position(random) << " " << position(random) << " -20\n";
  const v1::SceneDescription description = TerrainScene("survey.xyz", xyz.str());
  const SceneMemoryEstimate estimate = EstimateSceneMemory(description, 0);
  const auto scene = BuildScene(description);
  EXPECT_GE(estimate.vertices, scene->info().vertex_count());
  EXPECT_GE(estimate.triangles, scene->info().triangle_count());
  EXPECT_GE(estimate.held_bytes, scene->memory_bytes());
  EXPECT_LE(estimate.vertices, 501u) << "one sounding per line, plus one";
}

// A quad becomes 2 triangles and a pentagon 3: corners - 2 * polygons, exactly.
TEST(SceneMemoryEstimateTest, ObjectMeshesAreCountedAsTheirReadersCountThem) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n"
      "f 1 2 3 4\nf 1 2 3 5 4\n";
  const ObjectMeshSize size = MeasureObjectMesh(obj, "plate.obj");
  EXPECT_EQ(size.points, 5u);
  EXPECT_EQ(size.polygons, 2u);
  EXPECT_EQ(size.corners, 9u);
  const ObjectMeshSize off = MeasureObjectMesh(BoxOff(1.0, 1.0, 1.0), "box.off");
  EXPECT_EQ(off.points, 8u);
  EXPECT_EQ(off.corners - 2 * off.polygons, ParseObjectMesh(BoxOff(1.0, 1.0, 1.0), "box.off").triangles.size());
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  const ObjectMeshSize ply_size = MeasureObjectMesh(ply, "quad.ply");
  EXPECT_EQ(ply_size.points, 4u);
  EXPECT_EQ(ply_size.polygons, 1u);
  EXPECT_EQ(ply_size.corners, 4u);

  v1::SceneDescription description = TerrainScene("flat.asc", FlatSeabedAsc(20.0, 9, 2.0));
  AddObject(&description, 1, "plate.obj", obj);
  const SceneMemoryEstimate estimate = EstimateSceneMemory(description, 0);
  const auto scene = BuildScene(description);
  EXPECT_EQ(estimate.triangles, scene->info().triangle_count());
  EXPECT_EQ(estimate.vertices, scene->info().vertex_count());
  EXPECT_GE(estimate.held_bytes, scene->memory_bytes());
}

TEST(SceneMemoryEstimateTest, MalformedObjectIsRefusedByItsScanWithTheReadersMessage) {
  v1::SceneDescription description = TerrainScene("flat.asc", FlatSeabedAsc(20.0, 9, 2.0));
  AddObject(&description, 1, "bad.obj", "v 0 0 0\nf 1 2 3\n");
  try {
    EstimateSceneMemory(description, 0);
    ADD_FAILURE() << "a face index past the vertices was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.obj: line 2: face index 3 is out of range", 0), 0u) << e.what();
  }
}

TEST(SceneMemoryEstimateTest, MaterialMapSplitIsCounted) {
  v1::SceneDescription description = TerrainScene("flat.asc", FlatSeabedAsc(20.0, 17, 2.0));
  v1::MaterialMap* map = description.mutable_terrain()->mutable_material_map();
  std::ostringstream asc;
  asc << "ncols 2\nnrows 2\nxllcorner -1\nyllcorner -1\ncellsize 17\n0 1\n1 0\n";
  map->mutable_file()->set_name("materials.asc");
  map->mutable_file()->set_content(asc.str());
  map->add_materials("sand");
  map->add_materials("rock");
  const SceneMemoryEstimate with_map = EstimateSceneMemory(description, 0);
  const auto scene = BuildScene(description);
  EXPECT_GE(with_map.held_bytes, scene->memory_bytes());
  description.mutable_terrain()->clear_material_map();
  EXPECT_GT(with_map.build_bytes, EstimateSceneMemory(description, 0).build_bytes);
}

TEST(SceneMemoryEstimateTest, FormatBytesUsesBinaryUnits) {
  EXPECT_EQ(FormatBytes(0), "0 B");
  EXPECT_EQ(FormatBytes(512), "512 B");
  EXPECT_EQ(FormatBytes(1536), "1.5 KiB");
  EXPECT_EQ(FormatBytes(812ull << 20), "812 MiB");
  EXPECT_EQ(FormatBytes(4ull << 30), "4.0 GiB");
  EXPECT_EQ(FormatBytes(static_cast<uint64_t>(14.2 * (1ull << 30))), "14.2 GiB");
}

}  // namespace
}  // namespace bathyray
