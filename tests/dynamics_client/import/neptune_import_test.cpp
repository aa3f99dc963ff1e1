// The URIS project of seed 001 (URIS.UUV, URIS.DYN, URIS.MON exactly as printed, with
// stand-in VRML files): sensors, world, frames, the written files and `run` on the
// originals.
#include "dynamics_client/import/neptune_import.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dynamics_client/import/import_run.h"
#include "dynamics_client/import/y_up_frame.h"
#include "dynamics_client/mission/mission_runner.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/transport/render_connection.h"
#include "proto/message_file.h"
#include "proto/proto_conversions.h"
#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/object_mesh.h"
#include "tests/dynamics_client/import/import_test_files.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

const std::string kDir = import_test::DataDir() + "/neptune";

TEST(YUpFrameTest, KnownPointsAndVectorsMapToNed) {
  // 2 m below the surface (y = -2), 4 m along -z: north 0, east -4, down 2.
  EXPECT_EQ(NedFromYUp(Eigen::Vector3d(0, -2, -4)), Eigen::Vector3d(0, -4, 2));
  // Gravity (0, -9.81, 0) points down; x stays north; z is east.
  EXPECT_EQ(NedFromYUp(Eigen::Vector3d(0, -9.81, 0)), Eigen::Vector3d(0, 0, 9.81));
  EXPECT_EQ(NedFromYUp(Eigen::Vector3d(1, 0, 0)), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(NedFromYUp(Eigen::Vector3d(0, 0, 1)), Eigen::Vector3d(0, 1, 0));
  // A proper rotation: meshes keep their winding.
  EXPECT_DOUBLE_EQ(NedFromYUp().determinant(), 1.0);
  EXPECT_TRUE((NedFromYUp() * NedFromYUp().transpose()).isIdentity(0.0));
}

TEST(NeptuneImportTest, UrisUuvSensorsAndPose) {
  ImportReport report;
  const NeptuneUuv uuv = ImportNeptuneUuv(kDir + "/URIS.UUV", {}, &report);
  EXPECT_EQ(uuv.vehicle.name(), "URIS");
  ASSERT_EQ(uuv.vehicle.sensors_size(), 2);
  const v1::SensorConfig& down = uuv.vehicle.sensors(0);
  EXPECT_EQ(down.name(), "downward");
  ASSERT_TRUE(down.has_echo_sounder());
  EXPECT_EQ(down.echo_sounder().max_range_m(), 10.0);
  EXPECT_EQ(down.echo_sounder().cone_half_angle_rad(), 0.15);
  EXPECT_EQ(down.echo_sounder().range_resolution_m(), 0.3);
  // position <0.5 0.25 0.5 0.0 -90.0 0.0>: metres in FRD, pitch -90 deg looks down +z.
  const RigidTransform X_BS = ToEigen(down.echo_sounder().mount_body());
  EXPECT_TRUE(X_BS.translation().isApprox(Eigen::Vector3d(0.5, 0.25, 0.5)));
  EXPECT_TRUE((X_BS.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  const v1::SensorConfig& fwd = uuv.vehicle.sensors(1);
  const Eigen::Vector3d boresight = ToEigen(fwd.echo_sounder().mount_body()).linear() * Eigen::Vector3d::UnitX();
  // pitch -30 deg: forward and 30 deg down.
  EXPECT_TRUE(boresight.isApprox(Eigen::Vector3d(std::cos(M_PI / 6), 0, std::sin(M_PI / 6)), 1e-12));
  EXPECT_TRUE(ToEigen(uuv.initial_pose_ned).isApprox(RigidTransform::Identity()));
  // Nothing silently dropped: the unmapped values of URIS.UUV are reported with lines.
  for (const char* field : {"model", "scale", "radius", "sensor downward.inc_z", "sensor forward.inc_z"}) {
    EXPECT_TRUE(report.Mentions(field)) << field;
  }
  for (const ImportNote& n : report.notes()) {
    if (n.field == "radius") {
      EXPECT_EQ(n.line, 4);
    }
    if (n.field == "sensor forward.inc_z") {
      EXPECT_EQ(n.line, 17);
    }
  }
  // uris.dyn is found as URIS.DYN (NEPTUNE ran on Windows), with a note.
  EXPECT_TRUE(report.Mentions("dynamic"));
}

TEST(NeptuneImportTest, ProjectFolderGivesTankTerrainAndPlacedObject) {
  const ImportResult r = ImportNeptune({kDir}, {});
  ASSERT_EQ(r.vehicles.size(), 1u);
  EXPECT_EQ(r.scenario.vehicle_file(), "vehicles/URIS.json");
  EXPECT_EQ(r.scenario.scene_file(), "scene.json");
  // The tank: 4.5 m x 1 m deep in the VRML, scaled by 2 -> 9 m across, 2 m deep, on
  // 0.01 m cells.
  const ElevationGrid grid = ParseEsriAsciiGrid(r.scene.terrain().file().content(), "tank.asc");
  EXPECT_EQ(grid.rows, 900);
  EXPECT_EQ(grid.cols, 900);
  EXPECT_DOUBLE_EQ(grid.cell_size_m, 0.01);
  EXPECT_NEAR(grid.north_of_row0_m, 4.5 - 0.005, 1e-6);
  EXPECT_NEAR(grid.east_of_col0_m, -4.5 + 0.005, 1e-6);
  for (float e : grid.elevation_m) ASSERT_FLOAT_EQ(e, -2.0f);
  // The camera: position <0.0 -2.0 -4.0 ...> in the y-up world -> N 0, E -4, D 2 (on the
  // floor), its 2-unit cube scaled by 0.05.
  ASSERT_EQ(r.scene.objects_size(), 1);
  const v1::SceneObject& cam = r.scene.objects(0);
  EXPECT_EQ(ToEigen(cam.pose_ned()).translation(), Eigen::Vector3d(0, -4, 2));
  EXPECT_EQ(cam.scale(), 0.05);
  const TriangleMesh mesh = ParseObjectMesh(cam.mesh().content(), "cam.obj");
  EXPECT_EQ(mesh.triangles.size(), 12u);
  const Eigen::AlignedBox3d box = Bounds(mesh);
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-1, -1, -1)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(1, 1, 1)));
  EXPECT_TRUE(r.report.Mentions("object underwater_camera.radius"));
  EXPECT_TRUE(r.report.Mentions("world.resolution"));
}

TEST(NeptuneImportTest, WrittenFilesLoadAsABathyrayScenario) {
  const std::filesystem::path out = import_test::FreshDir("neptune");
  WriteImport(ImportNeptune({kDir + "/URIS.MON", kDir + "/URIS.UUV"}, {}), out.string());
  for (const char* f : {"scenario.json", "scene.json", "vehicles/URIS.json", "terrain/water_tank.asc",
                        "meshes/underwater_camera.obj", "import_report.txt"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out / f)) << f;
  }
  EXPECT_THAT(import_test::ReadText(out / "import_report.txt"), HasSubstr("URIS.UUV:17: sensor forward.inc_z"));
  const RunSetup from_files = LoadScenarioRun((out / "scenario.json").string());
  const RunSetup in_memory = LoadScenarioRun(kDir + "/URIS.MON");
  ASSERT_EQ(from_files.vehicles.size(), 1u);
  ASSERT_EQ(in_memory.vehicles.size(), 1u);
  EXPECT_EQ(from_files.vehicles[0].vehicle.SerializeAsString(), in_memory.vehicles[0].vehicle.SerializeAsString());
  EXPECT_EQ(from_files.scene.SerializeAsString(), in_memory.scene.SerializeAsString());
  EXPECT_EQ(from_files.vehicles[0].sensors.size(), 2u);
}

TEST(NeptuneImportTest, RunFliesTheDynDirectly) {
  const RunSetup setup = MakeOpenLoopRun(kDir + "/URIS.DYN", 2.0, {{"motor0", 1000}, {"motor1", 1000}},
                                         std::string(BATHYRAY_SOURCE_DIR) + "/terrains/flat_30m.asc");
  ASSERT_EQ(setup.vehicles.size(), 1u);
  EXPECT_EQ(setup.vehicles[0].vehicle.thrusters_size(), 4);
  const std::filesystem::path out = import_test::FreshDir("neptune_run");
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(setup, *connection, out.string());
  EXPECT_EQ(summary.frames_failed, 0u);
  ASSERT_EQ(summary.vehicles.size(), 1u);
  EXPECT_GT(summary.vehicles[0].end_ned_m.x() - summary.vehicles[0].start_ned_m.x(), 0.3);
}

TEST(NeptuneImportTest, MalformedMonNamesFileAndLine) {
  const std::filesystem::path dir = import_test::FreshDir("neptune_bad");
  std::filesystem::copy(kDir, dir, std::filesystem::copy_options::recursive);
  const auto error_of = [&dir](const std::string& file, const std::string& text) -> std::string {
    import_test::WriteFile(dir / file, text);
    try {
      (void)ImportNeptune({dir.string()}, {});
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_THAT(error_of("URIS.MON", "world<\n  <water_tank.wrl>\n  scale <2.0>\n  resolution <0.0l>\n>\n"),
              HasSubstr("URIS.MON:4: resolution: '0.0l' is not a number"));
  EXPECT_THAT(error_of("URIS.MON", "world<\n  <water_tank.wrl>\n  colour <2.0>\n>\n"),
              HasSubstr("URIS.MON:3: unknown key 'colour' in world"));
  EXPECT_THAT(error_of("URIS.MON", "world<\n  <water_tank.wrl>\n  resolution <0.1\n>\n"),
              HasSubstr("URIS.MON:3: missing '>'"));
  import_test::WriteFile(dir / "URIS.MON", "world<\n  <water_tank.wrl>\n  resolution <0.1>\n>\n");
  const std::string vrml = error_of(
      "water_tank.wrl", "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {\n coord Coordinate { point [ 0 0 0, 1 0 0 ] \n");
  EXPECT_THAT(vrml, HasSubstr("water_tank.wrl"));
  EXPECT_THAT(vrml, HasSubstr("not a readable VRML97"));
}

// Two robots in one project fly as vehicles[] of one scenario.
TEST(NeptuneImportTest, TwoRobotsBecomeVehiclesOfOneScenario) {
  const std::filesystem::path dir = import_test::FreshDir("neptune_two");
  std::filesystem::copy(kDir, dir, std::filesystem::copy_options::recursive);
  std::string second = import_test::ReadText(dir / "URIS.UUV");
  second.replace(second.find("position <0.0 0.0 0.0"), 21, "position <1.0 -0.5 2.0");
  import_test::WriteFile(dir / "URIS2.UUV", second);
  const ImportResult r = ImportNeptune({dir.string()}, {});
  ASSERT_EQ(r.scenario.vehicles_size(), 2);
  EXPECT_EQ(r.scenario.vehicles(1).name(), "URIS2");
  EXPECT_EQ(r.scenario.vehicles(1).vehicle_file(), "vehicles/URIS2.json");
  // (1, -0.5, 2) in the y-up world: N 1, E 2, D 0.5.
  EXPECT_EQ(ToEigen(r.scenario.vehicles(1).initial_pose_ned()).translation(), Eigen::Vector3d(1, 2, 0.5));
  const std::filesystem::path out = dir / "out";
  WriteImport(r, out.string());
  const RunSetup setup = LoadScenarioRun((out / "scenario.json").string());
  ASSERT_EQ(setup.vehicles.size(), 2u);
  EXPECT_EQ(setup.vehicles[1].out_subdir, "vehicles/URIS2");
}

// An object in another mesh format goes through Assimp, with the same frames.
TEST(NeptuneImportTest, ObjectInAnotherMeshFormat) {
  const std::filesystem::path dir = import_test::FreshDir("neptune_ms3d");
  std::filesystem::copy(kDir, dir, std::filesystem::copy_options::recursive);
  import_test::WriteFile(dir / "rock.ms3d", import_test::Ms3dBox(1.0f, 0.5f, 2.0f));
  import_test::WriteFile(dir / "URIS.MON",
                         "world<\n  <water_tank.wrl>\n  scale <2.0>\n  resolution <0.05>\n>\n"
                         "object<\n  <rock.ms3d>\n  position <1.0 -2.0 0.5 0.0 0.0 90.0>\n>\n");
  const ImportResult r = ImportNeptune({dir.string()}, {});
  ASSERT_EQ(r.scene.objects_size(), 1);
  const TriangleMesh mesh = ParseObjectMesh(r.scene.objects(0).mesh().content(), "rock.obj");
  EXPECT_EQ(mesh.triangles.size(), 12u);
  // Half-extents (1, 0.5, 2) along the file's x, y (up), z -> north 1, east 2, down 0.5.
  EXPECT_TRUE(Bounds(mesh).max().isApprox(Eigen::Vector3d(1, 2, 0.5)));
  const RigidTransform X_WO = ToEigen(r.scene.objects(0).pose_ned());
  EXPECT_TRUE(X_WO.translation().isApprox(Eigen::Vector3d(1, 0.5, 2)));
  EXPECT_TRUE((X_WO.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(r.report.Mentions("object.scale"));  // not given: 1
}

}  // namespace
}  // namespace bathyray
