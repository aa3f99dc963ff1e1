// SubSim's Programs 13.5-13.7 (seed 002) completed with stand-in model files written
// here: they import and run, the pool's dimensions and depth come out right, and
// malformed files are errors with file and line.
#include "dynamics_client/import/subsim_import.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/import/import_run.h"
#include "dynamics_client/mission/mission_runner.h"
#include "dynamics_client/transport/render_connection.h"
#include "proto/proto_conversions.h"
#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/object_mesh.h"
#include "tests/dynamics_client/import/import_test_files.h"

namespace bathyray {
namespace {

using import_test::WriteFile;
using ::testing::HasSubstr;

// Program 13.5 as printed (line numbers dropped).
const char* kSub = R"(<Simulation>
<Docu text="FloorFollowing Example"/>
<World file="terrain.xml" />

<WorldObjects>
<Submarine file="./mako/mako.xml"
 hdtfile="./mako/mako.hdt">
<Client file="./floorfollowing.dll" />
</Submarine>
<WorldObject file="./buoy/buoy.xml" />
</WorldObjects>

<SimulatorSettings>
<Physics noise="0.002" speed="40"/>
<View rotx="0" roty="0" strafex="0" strafey="0"
zoom="40" followobject="Mako AUV"/>
<Visualize psd="dynamic"/>
</SimulatorSettings>
</Simulation>
)";

// Program 13.6 with the scan's "<Modelfile=" read as "<Model file=" and its elided
// sensors and actuators ("...") completed: the two PSDs its Noise section names and a
// second propeller.
const char* kMako = R"(<?xml version="1.0"?>
<Submarine name="Mako AUV">
<Origin x="10" y="0" z="0"/>
<Graphics>
<Origin x="0" y="0" z="0"/>
<Scale x="0.18" y="0.18" z="0.18" />
<Model file="mako.ms3d" />
</Graphics>
<Noise>
<WhiteNoise strength="5.0" connects="psd_down" />
<WhiteNoise strength="0.5" connects="psd_front"/>
</Noise>

<Physics>
<Primitives>
<Box name="Mako AUV">
<Position x="0" y="0" z="0" />
<Dimensions width="1.8" height="0.5"
 depth="0.5" />
<Mass mass= "0.5"> </Mass>
</Box>
</Primitives>

<Sensors>
<Velocimeter name="vel0">
<Axis x="1" y="0" z="0"></Axis>
<Connection connects="Mako AUV">
</Connection>
</Velocimeter>
<PSD name="psd_down">
<Position x="0" y="0" z="0"></Position>
<Axis x="0" y="-1" z="0"></Axis>
<Connection connects="Mako AUV"></Connection>
</PSD>
<PSD name="psd_front">
<Position x="0.9" y="0" z="0"></Position>
<Axis x="1" y="0" z="0"></Axis>
<Connection connects="Mako AUV"></Connection>
</PSD>
</Sensors>

<Actuators>
<ImpulseActuator name="fakeprop1">
<Position x="0" y="0" z="0.25"></Position>
<Axis x="1" y="0" z="0"></Axis>
<Connection connects="Mako AUV"></Connection>
</ImpulseActuator>
<Propeller name="prop0">
<Position x="0" y="0" z="0.25"></Position>
<Axis x="1" y="0" z="0"></Axis>
<Connection connects="Mako AUV"></Connection>
<Alpha lumped="0.05"></Alpha>
</Propeller>
<Propeller name="prop1">
<Position x="0" y="0" z="-0.25"></Position>
<Axis x="1" y="0" z="0"></Axis>
<Connection connects="Mako AUV"></Connection>
<Alpha lumped="0.05"></Alpha>
</Propeller>
</Actuators>
</Physics>
</Submarine>
)";

// Program 13.7 with the scan's missing space before linear_viscosity restored.
const char* kWorld = R"(<?xml version="1.0"?>
<World>
<Environment>
<Physics>
<Engine engine="Newton" />
<Gravity x="0" y="-9.81" z="0" />
</Physics>
<Water density="1030.0" linear_viscosity="0.00120"
 angular_viscosity="0.00120">
<Dimensions width="24" length="49" />
<Texture file="water.bmp" />
</Water>

<Terrain>
<Origin x="0" y="-3" z="0" />
<Dimensions width="25" length="50" depth="4" />
<Heightmap file="pool.bmp" />
<Texture file="stone.bmp" />
</Terrain>

<Visibility>
<Fog density="0.0" depth="100" />
</Visibility>
</Environment>

<WorldObjects>
<WorldObject file="buoy/buoy.xml" />
</WorldObjects>
</World>
)";

// A stand-in passive object: a 2-unit MilkShape cube scaled to 1 m, floating at
// x = 5, z = 10.
const char* kBuoy = R"(<?xml version="1.0"?>
<WorldObject name="buoy">
<Origin x="5" y="0" z="10"/>
<Graphics>
<Origin x="0" y="0" z="0"/>
<Scale x="0.5" y="0.5" z="0.5" />
<Model file="buoy.ms3d" />
</Graphics>
</WorldObject>
)";

// The pool heightmap: 50 px along x (25 m), 100 px along z (50 m); a white rim (walls
// up to origin.y + depth = +1 m), a black floor (origin.y = -3 m) and one grey pixel
// at column 10, row 20 (elevation -3 + 4 * 128 / 255).
std::filesystem::path WriteSimulation(const std::string& tag) {
  const std::filesystem::path dir = import_test::FreshDir(tag);
  WriteFile(dir / "sim.sub", kSub);
  WriteFile(dir / "terrain.xml", kWorld);
  WriteFile(dir / "mako" / "mako.xml", kMako);
  WriteFile(dir / "mako" / "mako.ms3d", import_test::Ms3dBox(5.0f, 1.4f, 1.4f));
  WriteFile(dir / "buoy" / "buoy.xml", kBuoy);
  WriteFile(dir / "buoy" / "buoy.ms3d", import_test::Ms3dBox(1.0f, 1.0f, 1.0f));
  cv::Mat pool(100, 50, CV_8UC1, cv::Scalar(0));
  pool.row(0).setTo(255);
  pool.row(99).setTo(255);
  pool.col(0).setTo(255);
  pool.col(49).setTo(255);
  pool.at<uchar>(20, 10) = 128;
  cv::imwrite((dir / "pool.bmp").string(), pool);
  return dir;
}

// Elevation of the grid cell whose centre is (north, east).
float CellAt(const ElevationGrid& g, double north_m, double east_m) {
  const int r = static_cast<int>(std::lround((g.north_of_row0_m - north_m) / g.cell_size_m));
  const int c = static_cast<int>(std::lround((east_m - g.east_of_col0_m) / g.cell_size_m));
  EXPECT_TRUE(r >= 0 && r < g.rows && c >= 0 && c < g.cols) << north_m << ", " << east_m;
  return g.elevation_m[static_cast<size_t>(r) * static_cast<size_t>(g.cols) + static_cast<size_t>(c)];
}

TEST(SubSimImportTest, PoolDimensionsAndDepth) {
  const ImportResult r = ImportSubSim((WriteSimulation("subsim_pool") / "sim.sub").string());
  EXPECT_EQ(r.scenario.name(), "FloorFollowing Example");
  EXPECT_EQ(r.scenario.environment().water_density_kgpm3(), 1030.0);
  const ElevationGrid g = ParseEsriAsciiGrid(r.scene.terrain().file().content(), "pool.asc");
  // 25 m (x, north) by 50 m (z, east) in 0.5 m cells, centred on the Origin's x, z.
  EXPECT_EQ(g.rows, 50);
  EXPECT_EQ(g.cols, 100);
  EXPECT_DOUBLE_EQ(g.cell_size_m, 0.5);
  EXPECT_DOUBLE_EQ(g.north_of_row0_m + 0.5 * g.cell_size_m, 12.5);
  EXPECT_DOUBLE_EQ(g.north_of_row0_m - (g.rows - 0.5) * g.cell_size_m, -12.5);
  EXPECT_DOUBLE_EQ(g.east_of_col0_m - 0.5 * g.cell_size_m, -25.0);
  EXPECT_DOUBLE_EQ(g.east_of_col0_m + (g.cols - 0.5) * g.cell_size_m, 25.0);
  // Floor 3 m deep; walls 1 m above the water.
  EXPECT_FLOAT_EQ(CellAt(g, 0.25, 0.25), -3.0f);
  EXPECT_FLOAT_EQ(CellAt(g, 12.25, 0.25), 1.0f);
  EXPECT_FLOAT_EQ(CellAt(g, 0.25, -24.75), 1.0f);
  // The grey pixel (column 10 along x, row 20 along z) lands at x = -12.5 + 10.25 m
  // north, z = -25 + 20.25 m east.
  EXPECT_FLOAT_EQ(CellAt(g, -7.25, -14.75), static_cast<float>(-3.0 + 4.0 * 128.0 / 255.0));
  int floor_cells = 0;
  for (float e : g.elevation_m) floor_cells += e == -3.0f ? 1 : 0;
  EXPECT_EQ(floor_cells, 48 * 98 - 1);
  // The buoy twice (world and .sub), at x = 5, z = 10 -> N 5, E 10, its cube 1 m.
  ASSERT_EQ(r.scene.objects_size(), 2);
  for (const auto& o : r.scene.objects()) {
    EXPECT_EQ(ToEigen(o.pose_ned()).translation(), Eigen::Vector3d(5, 10, 0));
    const Eigen::AlignedBox3d box = Bounds(ParseObjectMesh(o.mesh().content(), "buoy.obj"));
    EXPECT_TRUE(box.sizes().isApprox(Eigen::Vector3d(1, 1, 1)));
  }
}

TEST(SubSimImportTest, MakoVehicleFromItsPrimitivesSensorsAndActuators) {
  const ImportResult r = ImportSubSim((WriteSimulation("subsim_mako") / "sim.sub").string());
  ASSERT_EQ(r.vehicles.size(), 1u);
  const v1::VehicleSpec& v = r.vehicles[0];
  EXPECT_EQ(v.name(), "Mako AUV");
  EXPECT_EQ(r.scenario.vehicle_file(), "vehicles/Mako_AUV.json");
  // Origin (10, 0, 0) -> N 10 at the surface.
  EXPECT_EQ(ToEigen(r.scenario.initial_pose_ned()).translation(), Eigen::Vector3d(10, 0, 0));
  const VehicleModel m = MakeVehicleModel(v);
  EXPECT_EQ(m.mass_kg, 0.5);
  // Box 1.8 (x) x 0.5 (y up -> FRD z) x 0.5 (z -> FRD y): I = m/12 (a^2 + b^2).
  EXPECT_DOUBLE_EQ(m.inertia_kgm2(0, 0), 0.5 / 12 * (0.25 + 0.25));
  EXPECT_DOUBLE_EQ(m.inertia_kgm2(1, 1), 0.5 / 12 * (3.24 + 0.25));
  EXPECT_DOUBLE_EQ(m.weight_n, 0.5 * 9.81);
  EXPECT_DOUBLE_EQ(m.buoyancy_n, 1030.0 * 9.81 * 1.8 * 0.5 * 0.5);
  EXPECT_DOUBLE_EQ(m.D_L_forward(0, 0), 0.5 * 0.0012);
  ASSERT_EQ(m.thrusters.size(), 3u);
  EXPECT_EQ(m.thrusters[0].name, "fakeprop1");
  // z = 0.25 (starboard in SubSim's y-up body) -> FRD y = 0.25.
  EXPECT_EQ(m.thrusters[1].position_body_m, Eigen::Vector3d(0, 0.25, 0));
  EXPECT_EQ(m.thrusters[1].direction_body, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(m.thrusters[1].thrust_coeff_forward_n_per_rpm2, 0.05);
  ASSERT_EQ(v.sensors_size(), 3);
  EXPECT_TRUE(v.sensors(0).has_velocimeter());
  const v1::EchoSounderSpec& down = v.sensors(1).echo_sounder();
  EXPECT_EQ(down.range_noise_stddev_m(), 0.005);
  EXPECT_TRUE((ToEigen(down.mount_body()).linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // What has no counterpart is reported.
  for (const char* f : {"Submarine.hdtfile", "Submarine.Client", "SimulatorSettings.Physics.noise",
                        "SimulatorSettings.Physics.speed", "SimulatorSettings.View",
                        "SimulatorSettings.Visualize", "Environment.Physics.Engine",
                        "Environment.Water.Dimensions", "Environment.Water.Texture",
                        "Environment.Terrain.Texture", "Environment.Visibility.Fog", "Graphics"}) {
    EXPECT_TRUE(r.report.Mentions(f)) << f;
  }
}

TEST(SubSimImportTest, ImportsAndRuns) {
  const std::filesystem::path dir = WriteSimulation("subsim_run");
  const ImportResult r = ImportSubSim((dir / "sim.sub").string());
  ImportResult shorter = r;
  shorter.scenario.set_duration_s(2.0);
  const RunSetup setup = RunSetupFromImport(shorter, "sim.sub");
  auto connection = RenderConnection::Open("");
  const std::filesystem::path out = dir / "out";
  const RunSummary summary = RunMission(setup, *connection, out.string());
  EXPECT_EQ(summary.frames_failed, 0u);
  ASSERT_EQ(summary.vehicles.size(), 1u);
  bool saw_down = false;
  for (const SensorSummary& s : summary.vehicles[0].sensors) {
    if (s.name != "psd_down") continue;
    saw_down = true;
    EXPECT_EQ(s.returns, s.frames);
    // The floor is 3 m deep; the buoyant Mako's origin stays between the surface and
    // half its displaced sphere (0.48 m) above it: 5 mm noise, 1 cm bins.
    EXPECT_GE(s.min_range_m, 3.0 - 0.05);
    EXPECT_LE(s.max_range_m, 3.0 + 0.48 + 0.05);
  }
  EXPECT_TRUE(saw_down);
  // The whole folder written by `import subsim` flies the same way.
  WriteImport(r, (dir / "converted").string());
  const RunSetup from_files = LoadScenarioRun((dir / "converted" / "scenario.json").string());
  EXPECT_EQ(from_files.scene.SerializeAsString(), setup.scene.SerializeAsString());
  EXPECT_EQ(from_files.vehicles[0].vehicle.SerializeAsString(), setup.vehicles[0].vehicle.SerializeAsString());
  // And `run --scenario sim.sub` takes the original.
  EXPECT_EQ(LoadScenarioRun((dir / "sim.sub").string()).vehicles.size(), 1u);
}

std::string ErrorAfter(const std::string& file, const std::string& from, const std::string& to) {
  const std::filesystem::path dir = WriteSimulation("subsim_bad");
  std::string text = import_test::ReadText(dir / file);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  WriteFile(dir / file, text);
  try {
    (void)ImportSubSim((dir / "sim.sub").string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SubSimImportTest, MalformedFilesNameFileAndLine) {
  // Missing '>'.
  EXPECT_THAT(ErrorAfter("terrain.xml", "<Heightmap file=\"pool.bmp\" />", "<Heightmap file=\"pool.bmp\" /"),
              HasSubstr("terrain.xml:17: malformed XML"));
  // Bad numbers.
  EXPECT_THAT(ErrorAfter("mako/mako.xml", "mass= \"0.5\"", "mass= \"0,5\""),
              HasSubstr("mako.xml:20: <Mass mass>: '0,5' is not a number"));
  EXPECT_THAT(ErrorAfter("terrain.xml", "width=\"25\"", "width=\"2S\""),
              HasSubstr("terrain.xml:16: <Dimensions width>: '2S' is not a number"));
  // Unknown tags and attributes.
  EXPECT_THAT(ErrorAfter("mako/mako.xml", "<Velocimeter name=\"vel0\">",
                         "<Sonar name=\"s0\"/><Velocimeter name=\"vel0\">"),
              HasSubstr("mako.xml:25: unknown element <Sonar> in <Sensors>"));
  EXPECT_THAT(ErrorAfter("sim.sub", "<Visualize psd=\"dynamic\"/>", "<Visualise psd=\"dynamic\"/>"),
              HasSubstr("sim.sub:17: unknown element <Visualise>"));
  EXPECT_THAT(ErrorAfter("terrain.xml", "<Fog density", "<Fog colour=\"1\" density"),
              HasSubstr("terrain.xml:22: <Fog>: unknown attribute 'colour'"));
  // A sensor the noise model names but nobody defines.
  EXPECT_THAT(ErrorAfter("mako/mako.xml", "connects=\"psd_front\"", "connects=\"psd_back\""),
              HasSubstr("mako.xml:11: <WhiteNoise connects>: no sensor or actuator 'psd_back'"));
}

}  // namespace
}  // namespace bathyray
