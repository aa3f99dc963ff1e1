#include "render_server/scene/material_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unistd.h>

#include "render_server/camera/camera_params.h"
#include "render_server/camera/tiled_geometry.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_bundle.h"
#include "render_server/scene/scene_store.h"
#include "tests/render_server/camera/camera_test_util.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr const char* kMapField = "scene.terrain.material_map.file";

// FlatSeabedAsc's grid: 101 x 101 cells of 4 m, cell centres 0 .. 400 m north and east.
constexpr int kCells = 101;
constexpr double kCellM = 4.0;

// A map on the terrain's own cells: code 0 west of column 50 (easting < 198 m), 1 from it.
std::string HalfAndHalfMapAsc() {
  std::ostringstream os;
  os << "ncols " << kCells << "\nnrows " << kCells << "\nxllcenter 0\nyllcenter 0\ncellsize "
     << kCellM << "\nNODATA_value -9999\n";
  for (int r = 0; r < kCells; ++r) {
    for (int c = 0; c < kCells; ++c) os << (c ? " " : "") << (c < 50 ? 0 : 1);
    os << "\n";
  }
  return os.str();
}

v1::SceneDescription FlatSceneWithMap(const std::string& map_asc, std::vector<std::string> materials,
                                      const std::string& terrain_material = "") {
  v1::SceneDescription scene = testing::FlatScene(30.0);
  scene.mutable_terrain()->set_material(terrain_material);
  v1::MaterialMap* map = scene.mutable_terrain()->mutable_material_map();
  map->mutable_file()->set_name("classes.asc");
  map->mutable_file()->set_content(map_asc);
  for (const std::string& m : materials) map->add_materials(m);
  return scene;
}

v1::SceneDescription MudRockScene() { return FlatSceneWithMap(HalfAndHalfMapAsc(), {"mud", "rock"}); }

std::map<std::string, size_t> TrianglesByMaterial(const Scene& scene) {
  std::map<std::string, size_t> counts;
  for (const SceneMesh& mesh : scene.meshes()) counts[mesh.material] += mesh.mesh_W.triangles.size();
  return counts;
}

// A triangle as its sorted vertex coordinates, for comparing meshes with different indices.
using TriangleKey = std::array<std::array<float, 3>, 3>;
std::vector<TriangleKey> TriangleKeys(const TriangleMesh& mesh) {
  std::vector<TriangleKey> keys;
  for (const auto& tri : mesh.triangles) {
    TriangleKey key;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& p = mesh.vertices_m[tri[k]];
      key[k] = {p.x(), p.y(), p.z()};
    }
    keys.push_back(key);  // vertex order kept: the winding must survive the split
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

// --- ParseMaterialMap / MaterialClassAt -----------------------------------------------

// 3 columns x 2 rows of 10 m, lower-left corner at (easting 100, northing 50): cells span
// easting [100, 130), northing (50, 70]; row 1 (north) holds 0 1 NODATA, row 2 holds 1 1 0.
const char* kSmallMap =
    "ncols 3\nnrows 2\nxllcorner 100\nyllcorner 50\ncellsize 10\nNODATA_value -1\n"
    "0 1 -1\n1 1 0\n";

TEST(MaterialMapTest, ParsesCodesRowMajorNorthFirstWithNodata) {
  const MaterialMap map = ParseMaterialMap(kSmallMap, "small.asc", 2, kMapField);
  EXPECT_EQ(map.rows, 2);
  EXPECT_EQ(map.cols, 3);
  EXPECT_EQ(map.cell_size_m, 10.0);
  EXPECT_EQ(map.north_of_row0_m, 65.0);
  EXPECT_EQ(map.east_of_col0_m, 105.0);
  EXPECT_EQ(map.class_of_cell, (std::vector<int16_t>{0, 1, kNoMaterialClass, 1, 1, 0}));
}

TEST(MaterialMapTest, LookupAtCellCentresEdgesAndOutside) {
  const MaterialMap map = ParseMaterialMap(kSmallMap, "small.asc", 2, kMapField);
  // Cell centres (northing, easting).
  EXPECT_EQ(MaterialClassAt(map, 65.0, 105.0), 0);
  EXPECT_EQ(MaterialClassAt(map, 65.0, 115.0), 1);
  EXPECT_EQ(MaterialClassAt(map, 65.0, 125.0), kNoMaterialClass);  // NODATA
  EXPECT_EQ(MaterialClassAt(map, 55.0, 105.0), 1);
  EXPECT_EQ(MaterialClassAt(map, 55.0, 125.0), 0);
  // Shared edges go east and south: easting 110 is column 2, northing 60 is row 2.
  EXPECT_EQ(MaterialClassAt(map, 65.0, 110.0), 1);
  EXPECT_EQ(MaterialClassAt(map, 60.0, 105.0), 1);
  EXPECT_EQ(MaterialClassAt(map, 60.0, 125.0), 0);
  // The outer edges: west and north inside, east and south outside.
  EXPECT_EQ(MaterialClassAt(map, 70.0, 100.0), 0);
  EXPECT_EQ(MaterialClassAt(map, 55.0, 130.0), kNoMaterialClass);
  EXPECT_EQ(MaterialClassAt(map, 50.0, 105.0), kNoMaterialClass);
  EXPECT_EQ(MaterialClassAt(map, 70.001, 105.0), kNoMaterialClass);
  EXPECT_EQ(MaterialClassAt(map, 65.0, 99.999), kNoMaterialClass);
  EXPECT_EQ(MaterialClassAt(map, std::nan(""), 105.0), kNoMaterialClass);
  EXPECT_EQ(MaterialClassAt(map, 65.0, std::numeric_limits<double>::infinity()), kNoMaterialClass);
}

TEST(MaterialMapTest, NonIntegerCodeIsRefusedNamingFieldFileCellAndValue) {
  const std::string asc = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 1 0\n1 0.5 1\n";
  EXPECT_THAT([&] { ParseMaterialMap(asc, "classes.asc", 2, kMapField); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr(kMapField), HasSubstr("'classes.asc'"),
                                                   HasSubstr("row 2, column 2"), HasSubstr("0.5"),
                                                   HasSubstr("not an integer"))));
}

TEST(MaterialMapTest, CodesOutsideTheMaterialListAreRefused) {
  const std::string too_big = "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n";
  EXPECT_THAT([&] { ParseMaterialMap(too_big, "classes.asc", 2, kMapField); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr(kMapField), HasSubstr("'classes.asc'"),
                                                   HasSubstr("row 1, column 2"), HasSubstr("code 2 "),
                                                   HasSubstr("outside [0, 2)"))));
  // -1 is a code (out of range) unless it is the NODATA_value.
  const std::string negative = "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 -1\n";
  EXPECT_THAT([&] { ParseMaterialMap(negative, "classes.asc", 2, kMapField); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr("row 1, column 2"), HasSubstr("code -1 "))));
  EXPECT_EQ(ParseMaterialMap("NODATA_value -1\n" + negative, "classes.asc", 2, kMapField).class_of_cell,
            (std::vector<int16_t>{0, kNoMaterialClass}));
  EXPECT_THAT([&] { ParseMaterialMap(negative, "classes.asc", 0, kMapField); },
              ThrowsMessage<SceneInputError>(HasSubstr("needs 1 to 256 materials, got 0")));
}

TEST(MaterialMapTest, ReaderErrorsNameTheFieldTheFileAndTheLine) {
  const std::string asc = "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 one\n";
  EXPECT_THAT([&] { ParseMaterialMap(asc, "classes.asc", 2, kMapField); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr(std::string(kMapField) + ": classes.asc: line 6"),
                                                   HasSubstr("'one'"))));
}

// --- BuildScene -----------------------------------------------------------------------

// Quad (r, c) of the terrain grid has its NW-SW-NE triangle in cell (r, c) of a map on
// the same cells and its NE-SW-SE triangle in cell (r + 1, c + 1) (material_map.h). With
// columns 0..49 mud: 50 + 49 of the 100 quad columns give mud, 50 + 51 rock, per quad row.
TEST(MaterialMapSceneTest, HalfMudHalfRockSplitsTrianglesByTheMapCells) {
  const auto plain = BuildScene(testing::FlatScene(30.0));
  const auto scene = BuildScene(MudRockScene());
  ASSERT_EQ(scene->meshes().size(), 2u);
  const SceneMesh& mud = scene->meshes()[0];
  const SceneMesh& rock = scene->meshes()[1];
  EXPECT_EQ(mud.name, "flat.asc#mud");
  EXPECT_EQ(rock.name, "flat.asc#rock");
  EXPECT_EQ(mud.material, "mud");
  EXPECT_EQ(rock.material, "rock");
  EXPECT_EQ(mud.object_id, 0u);
  EXPECT_EQ(rock.object_id, 0u);
  EXPECT_EQ(mud.mesh_W.triangles.size(), 100u * (50 + 49));
  EXPECT_EQ(rock.mesh_W.triangles.size(), 100u * (50 + 51));
  // Compacted: mud uses grid columns 0..49 and column 50 as the NE corner of quads
  // (r, 49), rows 0..99; rock columns 50..100 and column 49 as the SW corner of quads
  // (r, 49), rows 1..100.
  EXPECT_EQ(mud.mesh_W.vertices_m.size(), 101u * 50 + 100);
  EXPECT_EQ(rock.mesh_W.vertices_m.size(), 101u * 51 + 100);
  for (const SceneMesh* mesh : {&mud, &rock}) {
    std::vector<bool> used(mesh->mesh_W.vertices_m.size(), false);
    for (const auto& tri : mesh->mesh_W.triangles) {
      for (uint32_t v : tri) {
        ASSERT_LT(v, used.size());
        used[v] = true;
      }
    }
    EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](bool u) { return u; })) << mesh->name;
  }
  // Every centroid lies on its mesh's side of easting 198 m.
  for (const auto& tri : mud.mesh_W.triangles) {
    const double east = (mud.mesh_W.vertices_m[tri[0]].y() + mud.mesh_W.vertices_m[tri[1]].y() +
                         mud.mesh_W.vertices_m[tri[2]].y()) / 3.0;
    ASSERT_LT(east, 198.0);
  }
  for (const auto& tri : rock.mesh_W.triangles) {
    const double east = (rock.mesh_W.vertices_m[tri[0]].y() + rock.mesh_W.vertices_m[tri[1]].y() +
                         rock.mesh_W.vertices_m[tri[2]].y()) / 3.0;
    ASSERT_GT(east, 198.0);
  }
  // Together they are the unsplit seabed, triangle for triangle, with the same winding.
  TriangleMesh merged;
  AppendTransformed(mud.mesh_W, Eigen::Isometry3d::Identity(), 1.0, &merged);
  AppendTransformed(rock.mesh_W, Eigen::Isometry3d::Identity(), 1.0, &merged);
  EXPECT_EQ(TriangleKeys(merged), TriangleKeys(plain->meshes()[0].mesh_W));
  EXPECT_EQ(scene->info().triangle_count(), plain->info().triangle_count());
  EXPECT_EQ(scene->info().vertex_count(), plain->info().vertex_count() + 2u * 100u);
  EXPECT_EQ(scene->info().object_count(), 0u);
  // The memory estimate counts both meshes: the 200 extra vertices and one more mesh.
  EXPECT_GT(scene->memory_bytes(), plain->memory_bytes());
  EXPECT_LT(scene->memory_bytes(), plain->memory_bytes() + 200 * 12 * 2 + 4096);
  EXPECT_EQ(scene->bvh().Intersect({10, 10, 0}, {0, 0, 1}, 100.0f).geometry_index, 0u);
  EXPECT_EQ(scene->bvh().Intersect({10, 390, 0}, {0, 0, 1}, 100.0f).geometry_index, 1u);
  EXPECT_EQ(scene->bvh().Intersect({10, 390, 0}, {0, 0, 1}, 100.0f).object_id, 0u);
}

TEST(MaterialMapSceneTest, ObjectsFollowTheSeabedMeshesAndCountAsObjects) {
  v1::SceneDescription description = MudRockScene();
  *description.add_objects() = testing::FlatSceneWithBox(30.0, 100.0, 100.0, 2, 2, 2).objects(0);
  const auto scene = BuildScene(description);
  ASSERT_EQ(scene->meshes().size(), 3u);
  EXPECT_EQ(scene->meshes()[2].object_id, 1u);
  EXPECT_EQ(scene->info().object_count(), 1u);
}

// 2 x 2 cells of 200 m over the whole terrain: NW NODATA, NE gravel, SW rock, SE NODATA;
// the terrain material (mud) takes the NODATA quarters. Quarter boundaries at 200 m cut
// no quad's centroids ambiguously: each quarter holds 50 x 50 quads, 5000 triangles.
TEST(MaterialMapSceneTest, NodataAndUnmappedSeabedTakeTheTerrainMaterial) {
  const std::string quarters =
      "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 200\nNODATA_value -9999\n"
      "-9999 1\n0 -9999\n";
  const auto scene = BuildScene(FlatSceneWithMap(quarters, {"rock", "gravel"}, "mud"));
  EXPECT_EQ(TrianglesByMaterial(*scene),
            (std::map<std::string, size_t>{{"gravel", 5000}, {"mud", 10000}, {"rock", 5000}}));
  ASSERT_EQ(scene->meshes().size(), 3u);
  EXPECT_EQ(scene->meshes()[0].name, "flat.asc#rock");  // order of the materials list,
  EXPECT_EQ(scene->meshes()[2].name, "flat.asc#mud");   // then the terrain material

  // A map over the south-west quarter only: the rest is outside, sand by default.
  const std::string south_west = "ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 200\n0\n";
  EXPECT_EQ(TrianglesByMaterial(*BuildScene(FlatSceneWithMap(south_west, {"rock"}))),
            (std::map<std::string, size_t>{{"rock", 5000}, {"sand", 15000}}));
}

TEST(MaterialMapSceneTest, TheOriginPlacesTheMapInGridCoordinates) {
  // Terrain cell centres at grid easting 1000 .. 1400 m, northing 500 .. 900 m; the origin
  // (500, 1000) puts NED x = northing - 500, y = easting - 1000. The south-west map
  // quarter moves with the grid.
  v1::SceneDescription scene = FlatSceneWithMap(
      "ncols 1\nnrows 1\nxllcorner 1000\nyllcorner 500\ncellsize 200\n0\n", {"rock"});
  std::string asc = testing::FlatSeabedAsc(30.0);
  asc.replace(asc.find("xllcenter 0"), 11, "xllcenter 1000");
  asc.replace(asc.find("yllcenter 0"), 11, "yllcenter 500");
  scene.mutable_terrain()->mutable_file()->set_content(asc);
  scene.mutable_terrain()->set_origin_northing_m(500.0);
  scene.mutable_terrain()->set_origin_easting_m(1000.0);
  EXPECT_EQ(TrianglesByMaterial(*BuildScene(scene)),
            (std::map<std::string, size_t>{{"rock", 5000}, {"sand", 15000}}));
}

TEST(MaterialMapSceneTest, CodesNamingTheSameMaterialShareOneMesh) {
  const auto scene = BuildScene(FlatSceneWithMap(HalfAndHalfMapAsc(), {"mud", "MUD"}, "mud"));
  ASSERT_EQ(scene->meshes().size(), 1u);
  EXPECT_EQ(scene->meshes()[0].name, "flat.asc#mud");
  EXPECT_EQ(scene->meshes()[0].mesh_W.triangles.size(), 20000u);
  EXPECT_EQ(scene->meshes()[0].mesh_W.vertices_m.size(), 101u * 101u);
}

TEST(MaterialMapSceneTest, WithoutAMapTheSeabedIsOneMeshAsBefore) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  ASSERT_EQ(scene->meshes().size(), 1u);
  EXPECT_EQ(scene->meshes()[0].name, "flat.asc");
  EXPECT_EQ(scene->meshes()[0].material, "sand");
  EXPECT_EQ(scene->meshes()[0].mesh_W.triangles.size(), 20000u);
}

TEST(MaterialMapSceneTest, BadCellsAreRefusedWhenTheSceneIsBuilt) {
  std::string map = HalfAndHalfMapAsc();
  map[map.rfind('1')] = '2';  // last row, last column
  const v1::SceneDescription scene = FlatSceneWithMap(map, {"mud", "rock"});
  EXPECT_EQ(ValidateSceneDescription(scene), "");
  EXPECT_THAT([&] { BuildScene(scene); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr(kMapField), HasSubstr("'classes.asc'"),
                                                   HasSubstr("row 101, column 101"),
                                                   HasSubstr("code 2 is outside [0, 2)"))));
}

// --- Validation, resolution, bundles --------------------------------------------------

TEST(MaterialMapValidationTest, MaterialsMustBeSeabedMaterials) {
  EXPECT_EQ(ValidateSceneDescription(MudRockScene()), "");
  EXPECT_EQ(ValidateSceneDescription(FlatSceneWithMap(HalfAndHalfMapAsc(), {"Gravel", "SAND"})), "");
  EXPECT_THAT(ValidateSceneDescription(FlatSceneWithMap(HalfAndHalfMapAsc(), {})),
              AllOf(HasSubstr("scene.terrain.material_map.materials must name 1 to 256"), HasSubstr("got 0")));
  EXPECT_EQ(ValidateSceneDescription(FlatSceneWithMap(HalfAndHalfMapAsc(), {"mud", "steel"})),
            "scene.terrain.material_map.materials[1] 'steel' is not a seabed material (mud, sand, gravel, rock)");
  EXPECT_THAT(ValidateSceneDescription(FlatSceneWithMap(HalfAndHalfMapAsc(), {"object"})),
              HasSubstr("materials[0] 'object' is not a seabed material"));
  EXPECT_THAT(ValidateSceneDescription(FlatSceneWithMap(HalfAndHalfMapAsc(), {"basalt"})),
              HasSubstr("materials[0] 'basalt' is not a seabed material"));
  EXPECT_THAT(ValidateSceneDescription(FlatSceneWithMap(HalfAndHalfMapAsc(), {"mud", ""})),
              HasSubstr("materials[1] '' is not a seabed material"));
}

TEST(MaterialMapValidationTest, TheMapFileMustBeANonEmptyAscWithoutSidecar) {
  v1::SceneDescription scene = MudRockScene();
  scene.mutable_terrain()->mutable_material_map()->mutable_file()->set_name("classes.png");
  EXPECT_EQ(ValidateSceneDescription(scene),
            "scene.terrain.material_map.file 'classes.png' must be an ESRI ASCII grid (.asc)");
  scene = MudRockScene();
  scene.mutable_terrain()->mutable_material_map()->mutable_file()->clear_content();
  EXPECT_EQ(ValidateSceneDescription(scene), "scene.terrain.material_map.file 'classes.asc' is empty");
  scene = MudRockScene();
  scene.mutable_terrain()->mutable_material_map()->mutable_file()->set_sidecar_content("x: 1");
  EXPECT_THAT(ValidateSceneDescription(scene), HasSubstr("material_map.file 'classes.asc' has a sidecar"));
  scene = testing::FlatScene(30.0);
  scene.mutable_terrain()->mutable_material_map();  // set, but empty
  EXPECT_EQ(ValidateSceneDescription(scene), "scene.terrain.material_map.file.name must be set");
}

class MaterialMapFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("material_map_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "classes.asc") << HalfAndHalfMapAsc();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(MaterialMapFilesTest, ANamedMapIsReadFromTheTerrainsDirectory) {
  v1::SceneDescription by_name = MudRockScene();
  by_name.mutable_terrain()->mutable_material_map()->mutable_file()->clear_content();
  ResolveSceneFiles(dir_, &by_name);
  EXPECT_EQ(by_name.terrain().material_map().file().content(), HalfAndHalfMapAsc());
  EXPECT_EQ(ComputeSceneId(by_name), ComputeSceneId(MudRockScene()));

  v1::SceneDescription missing = MudRockScene();
  missing.mutable_terrain()->mutable_material_map()->mutable_file()->set_name("nope.asc");
  missing.mutable_terrain()->mutable_material_map()->mutable_file()->clear_content();
  EXPECT_THAT([&] { ResolveSceneFiles(dir_, &missing); },
              ThrowsMessage<SceneFileMissing>(AllOf(HasSubstr(kMapField), HasSubstr("'nope.asc' not found"))));
  missing.mutable_terrain()->mutable_material_map()->mutable_file()->set_name("../classes.asc");
  EXPECT_THAT([&] { ResolveSceneFiles(dir_, &missing); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr(kMapField), HasSubstr("must not leave"))));
  missing.mutable_terrain()->mutable_material_map()->mutable_file()->set_name("classes.asc");
  EXPECT_THAT([&] { ResolveSceneFiles({}, &missing); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr(kMapField), HasSubstr("no --terrains"))));
  missing.mutable_terrain()->mutable_material_map()->mutable_file()->clear_name();
  EXPECT_THAT([&] { ResolveSceneFiles(dir_, &missing); },
              ThrowsMessage<SceneInputError>(HasSubstr("scene.terrain.material_map.file.name must be set")));
}

TEST_F(MaterialMapFilesTest, TheSceneStoreRefusesABadMapAndThenLoadsAGoodOne) {
  SceneStore store(dir_, 4, uint64_t{1} << 30);
  v1::SceneDescription bad = MudRockScene();
  bad.mutable_terrain()->mutable_material_map()->mutable_file()->set_content(
      "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 7\n");
  EXPECT_THAT([&] { store.Load(bad); },
              ThrowsMessage<SceneInputError>(AllOf(HasSubstr(kMapField), HasSubstr("code 7"))));
  v1::SceneDescription by_name = MudRockScene();
  by_name.mutable_terrain()->mutable_material_map()->mutable_file()->clear_content();
  const auto scene = store.Load(by_name);
  EXPECT_EQ(scene->id(), ComputeSceneId(MudRockScene()));
  EXPECT_EQ(scene->meshes().size(), 2u);
}

TEST(MaterialMapBundleTest, BundlesCarryTheMapAndKeepTheId) {
  const v1::SceneDescription scene = MudRockScene();
  const std::string id = ComputeSceneId(scene);
  const std::vector<v1::SceneUploadChunk> chunks = ChunkSceneBundle(scene, id, 4096);
  SceneBundleAssembler assembler(1u << 24);
  for (const v1::SceneUploadChunk& chunk : chunks) assembler.Add(chunk);
  EXPECT_EQ(ComputeSceneId(assembler.Finish()), id);

  v1::SceneDescription by_name = scene;
  by_name.mutable_terrain()->mutable_material_map()->mutable_file()->clear_content();
  EXPECT_THAT(FindFileWithoutContent(by_name),
              AllOf(HasSubstr(kMapField), HasSubstr("'classes.asc' has no content")));
}

// --- Scene ids ------------------------------------------------------------------------

// The id of a scene without a map, as computed before maps existed (SHA-256 of the
// canonical stream; recomputed independently with Python's hashlib).
TEST(MaterialMapIdTest, ScenesWithoutAMapKeepTheirIds) {
  EXPECT_EQ(ComputeSceneId(testing::FlatScene(30.0)),
            "5af0fc77b1ea45312769430c1607086a9214e9b9fc4d49d622f8179bfb348604");
}

TEST(MaterialMapIdTest, TheMapFileAndItsMaterialsChangeTheId) {
  const std::string plain = ComputeSceneId(testing::FlatScene(30.0));
  const std::string mapped = ComputeSceneId(MudRockScene());
  EXPECT_NE(mapped, plain);
  EXPECT_EQ(ComputeSceneId(MudRockScene()), mapped);

  v1::SceneDescription other_materials = FlatSceneWithMap(HalfAndHalfMapAsc(), {"mud", "gravel"});
  EXPECT_NE(ComputeSceneId(other_materials), mapped);
  v1::SceneDescription swapped = FlatSceneWithMap(HalfAndHalfMapAsc(), {"rock", "mud"});
  EXPECT_NE(ComputeSceneId(swapped), mapped);
  std::string map = HalfAndHalfMapAsc();
  map[map.rfind('1')] = '0';
  EXPECT_NE(ComputeSceneId(FlatSceneWithMap(map, {"mud", "rock"})), mapped);
  // The map's file name counts only through its extension, as for every scene file.
  v1::SceneDescription renamed = MudRockScene();
  renamed.mutable_terrain()->mutable_material_map()->mutable_file()->set_name("other.asc");
  EXPECT_EQ(ComputeSceneId(renamed), mapped);
  // An empty map (refused by validation) still differs from no map.
  v1::SceneDescription empty_map = testing::FlatScene(30.0);
  empty_map.mutable_terrain()->mutable_material_map();
  EXPECT_NE(ComputeSceneId(empty_map), plain);
}

// --- Camera ---------------------------------------------------------------------------

TEST(MaterialMapCameraTest, EverySeabedMeshGetsTexturedTilesWithItsAlbedo) {
  const auto scene = BuildScene(MudRockScene());
  const auto geometry = BuildTiledGeometry(*scene);
  ASSERT_EQ(geometry->meshes.size(), 2u);
  EXPECT_EQ(geometry->triangle_count, 20000u);
  const char* materials[] = {"mud", "rock"};
  for (size_t i = 0; i < 2; ++i) {
    const MeshTiles& tiles = geometry->meshes[i];
    EXPECT_EQ(tiles.object_id, 0u);
    EXPECT_TRUE(tiles.textured);
    EXPECT_TRUE(tiles.albedo.isApprox(MaterialAlbedo(materials[i]).cast<float>())) << materials[i];
    uint32_t indices = 0;
    for (const GeometryTile& tile : tiles.tiles) indices += tile.index_count[0];
    EXPECT_EQ(indices, 3 * scene->meshes()[i].mesh_W.triangles.size());
  }
  EXPECT_FALSE(MaterialAlbedo("mud").isApprox(MaterialAlbedo("rock")));
}

// A down-looking frame over the boundary: west of it the pixels of a frame over an all-mud
// seabed, east of it those over all rock (same pose and seed; the boundary triangles,
// easting 196 to 200 m, and a margin are left out).
TEST(MaterialMapCameraTest, AFrameOverTheBoundaryShowsBothAlbedos) {
  constexpr double kSeabedM = 12.0, kAltitudeM = 6.0;
  v1::SceneDescription mapped = MudRockScene();
  mapped.mutable_terrain()->mutable_file()->set_content(testing::FlatSeabedAsc(kSeabedM));
  const RigidTransform X_WB =
      MakeTransform({200.0, 198.0, kSeabedM - kAltitudeM}, Eigen::Quaterniond::Identity());
  v1::CameraSpec spec = testing::SmallCameraSpec(testing::DownLookingR_BC());
  spec.mutable_noise()->set_gain(2.0);
  const v1::CameraResult frame = testing::RenderFrame(*BuildScene(mapped), X_WB, spec);
  std::map<std::string, v1::CameraResult> uniform;
  for (const char* material : {"mud", "rock"}) {
    v1::SceneDescription scene = testing::FlatScene(kSeabedM);
    scene.mutable_terrain()->set_material(material);
    uniform[material] = testing::RenderFrame(*BuildScene(scene), X_WB, spec);
  }
  // Image x is east; 160 px span 2 * 6 tan(30 deg) = 6.9 m, 23 px/m: the boundary's
  // +-2 m about the image centre cover columns 34 to 126.
  const uint32_t width = frame.width_px(), height = frame.height_px();
  ASSERT_EQ(frame.image().size(), 3u * width * height);
  Eigen::Array3d west = Eigen::Array3d::Zero(), east = Eigen::Array3d::Zero();
  int differing = 0, distinct = 0, compared = 0;
  for (uint32_t v = 0; v < height; ++v) {
    for (uint32_t u = 0; u < width; ++u) {
      if (u >= 30 && u < 130) continue;
      const v1::CameraResult& expected = uniform[u < 30 ? "mud" : "rock"];
      for (int ch = 0; ch < 3; ++ch) {
        const size_t i = 3 * (static_cast<size_t>(v) * width + u) + static_cast<size_t>(ch);
        const int got = static_cast<uint8_t>(frame.image()[i]);
        differing += std::abs(got - static_cast<uint8_t>(expected.image()[i])) > 1;
        distinct += std::abs(static_cast<uint8_t>(uniform["mud"].image()[i]) -
                             static_cast<uint8_t>(uniform["rock"].image()[i])) > 1;
        ++compared;
        (u < 30 ? west : east)[ch] += got;
      }
    }
  }
  // Measured: none differs; 1 % leaves room for a rasteriser's tie-breaking.
  EXPECT_LE(differing, compared / 100) << "of " << compared;
  // The comparison can tell the materials apart: the uniform frames differ.
  EXPECT_GT(distinct, compared / 3) << "of " << compared;
  // Rock is brighter than mud in every channel (camera_params.h albedos).
  for (int ch = 0; ch < 3; ++ch) EXPECT_GT(east[ch], west[ch]) << "channel " << ch;
}

}  // namespace
}  // namespace bathyray
