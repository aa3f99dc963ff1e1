// The shipped object catalogue and its meshes (terrains/objects/), and the catalogue
// loader's errors.
#include "dynamics_client/dataset/object_catalogue.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "proto/seabed_material.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/triangle_mesh.h"
#include "tests/render_server/scene/mesh_checks.h"

namespace bathyray {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Closed and consistently wound: every directed edge once, and its reverse once.
int CountBadEdges(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++bad;
  }
  return bad;
}

struct Nominal {
  Eigen::Vector3d size_m;  // x, y, z extent
  double volume_m3;        // analytic, of the smooth shape
  double volume_tolerance;  // relative
};

TEST(ObjectCatalogueTest, ShippedCatalogueMeshesAreClosedOutwardRestingAndToSize) {
  const LoadedCatalogue catalogue = LoadObjectCatalogue(DefaultCataloguePath());
  const double r_cyl = 0.265, r_pipe = 0.25, r_cable = 0.04;
  const std::map<std::string, Nominal> nominal = {
      {"mine_cylinder", {{2.0, 0.53, 0.53}, kPi * r_cyl * r_cyl * 2.0, 0.01}},
      {"mine_sphere", {{1.0, 1.0, 1.0}, 4.0 / 3.0 * kPi * 0.125, 0.03}},
      // Frustum V = pi h (R^2 + R r + r^2) / 3, R = 0.49, r = 0.20.
      {"manta_mine", {{0.98, 0.98, 0.48}, kPi * 0.48 * (0.49 * 0.49 + 0.49 * 0.2 + 0.04) / 3.0, 0.01}},
      // Elliptical torus: 2 pi R * pi a b.
      {"tyre", {{0.65, 0.65, 0.20}, 2.0 * kPi * 0.265 * kPi * 0.06 * 0.10, 0.04}},
      {"pipe", {{12.0, 0.5, 0.5}, kPi * r_pipe * r_pipe * 12.0, 0.01}},
      // The sinuous path is a little longer than 20 m.
      {"cable", {{20.0, 0.0, 0.08}, kPi * r_cable * r_cable * 20.0, 0.12}},
      {"box", {{1.2, 0.8, 0.8}, 1.2 * 0.8 * 0.8, 1e-6}},
      {"wreck", {{20.0, 6.0, 4.0}, 0.0, 0.0}},
      {"rock", {{1.5, 0.0, 0.0}, 0.0, 0.0}},
  };
  ASSERT_EQ(catalogue.spec.objects_size(), 9);
  ASSERT_EQ(catalogue.classes.size(), 9u);
  for (int i = 0; i < catalogue.spec.objects_size(); ++i) {
    const v1::CatalogueObject& object = catalogue.spec.objects(i);
    const CatalogueClass& loaded = catalogue.classes[static_cast<std::size_t>(i)];
    SCOPED_TRACE(object.class_name());
    ASSERT_EQ(nominal.count(object.class_name()), 1u);
    const Nominal& expected = nominal.at(object.class_name());
    // The server's own reader, as a scene would use it.
    const TriangleMesh mesh = ParseObjectMesh(loaded.mesh_bytes, loaded.mesh_file_name);
    EXPECT_EQ(mesh.triangles.size(), loaded.triangle_count);
    EXPECT_EQ(CountBadEdges(mesh), 0);
    const double volume_m3 = scene_test::SignedVolume(mesh);
    EXPECT_GT(volume_m3, 0.0);  // outward winding
    if (expected.volume_m3 > 0.0) {
      EXPECT_NEAR(volume_m3, expected.volume_m3, expected.volume_tolerance * expected.volume_m3);
    }
    const Eigen::AlignedBox3d bounds = Bounds(mesh);
    EXPECT_NEAR(bounds.max().z(), 0.0, 1e-6);  // resting on z = 0, z down
    EXPECT_NEAR(bounds.center().x(), 0.0, 1e-6);
    EXPECT_NEAR(bounds.center().y(), 0.0, 1e-6);
    EXPECT_TRUE(bounds.min().isApprox(loaded.bounds_min_O_m, 1e-12));
    const Eigen::Vector3d size = bounds.sizes();
    if (object.class_name() == "rock") {
      EXPECT_NEAR(size.x(), 1.5, 0.2);
    } else if (object.class_name() == "cable") {
      EXPECT_NEAR(size.x(), 20.0, 0.05);
      EXPECT_NEAR(size.z(), 0.08, 1e-3);
      EXPECT_GT(size.y(), 0.3);  // sinuous
      EXPECT_LT(size.y(), 1.5);
    } else {
      for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(size[axis], expected.size_m[axis], 0.005 * expected.size_m[axis] + 1e-6);
    }
    for (const std::string& material : object.materials()) {
      EXPECT_TRUE(ParseSeabedMaterial(material).has_value()) << material;
    }
    EXPECT_FALSE(object.description().empty());
  }
  EXPECT_TRUE(catalogue.spec.objects(catalogue.IndexOf("rock")).max_tilt_deg() > 0.0);
  EXPECT_FALSE(catalogue.spec.objects(catalogue.IndexOf("box")).buriable());
  EXPECT_EQ(catalogue.IndexOf("no_such_class"), -1);
}

TEST(ObjectCatalogueTest, SpareRockMeshesAndTheBoxLoadWithTheServerReader) {
  for (const char* name : {"rock_2.off", "rock_3.off", "box_2x2x1.off"}) {
    const std::string path = std::string(BATHYRAY_SOURCE_DIR) + "/terrains/objects/" + name;
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(in.good()) << path;
    const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const TriangleMesh mesh = ParseObjectMesh(content, name);
    EXPECT_EQ(CountBadEdges(mesh), 0) << name;
    EXPECT_GT(scene_test::SignedVolume(mesh), 0.0) << name;
    EXPECT_NEAR(Bounds(mesh).max().z(), 0.0, 1e-6) << name;
  }
}

class CatalogueErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("bathyray_catalogue_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    Write("box.off", "OFF\n8 6 0\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n"
                     "4 0 1 2 3\n4 4 7 6 5\n4 0 4 5 1\n4 1 5 6 2\n4 2 6 7 3\n4 3 7 4 0\n");
    // Floating 5 cm above z = 0 (its lowest point at z = -0.05).
    Write("floating.off", "OFF\n8 6 0\n-1 -1 -0.05\n1 -1 -0.05\n1 1 -0.05\n-1 1 -0.05\n-1 -1 -1\n1 -1 -1\n"
                          "1 1 -1\n-1 1 -1\n4 0 1 2 3\n4 4 7 6 5\n4 0 4 5 1\n4 1 5 6 2\n4 2 6 7 3\n4 3 7 4 0\n");
    Write("offcentre.off", "OFF\n8 6 0\n0 -1 0\n2 -1 0\n2 1 0\n0 1 0\n0 -1 -1\n2 -1 -1\n2 1 -1\n0 1 -1\n"
                           "4 0 1 2 3\n4 4 7 6 5\n4 0 4 5 1\n4 1 5 6 2\n4 2 6 7 3\n4 3 7 4 0\n");
    Write("broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream out(dir_ / name, std::ios::binary);
    out << text;
  }
  // Loads a catalogue with the given YAML and returns the error message ("" if none).
  std::string ErrorOf(const std::string& yaml) const {
    Write("catalogue.yaml", yaml);
    try {
      LoadObjectCatalogue((dir_ / "catalogue.yaml").string());
    } catch (const std::exception& error) {
      return error.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(CatalogueErrorsTest, GoodCatalogueLoads) {
  EXPECT_EQ(ErrorOf("objects:\n  - {class_name: crate, mesh: box.off, materials: [steel, wood]}\n"), "");
}

TEST_F(CatalogueErrorsTest, ErrorsNameFileFieldAndValue) {
  const struct {
    const char* yaml;
    std::vector<std::string> needles;
  } cases[] = {
      {"objects:\n  - {class_name: crate, mesh: box.off, materials: [steel, gold]}\n",
       {"catalogue.yaml", "objects[0].materials[1]", "unknown material 'gold'", "steel"}},
      {"objects:\n  - {class_name: crate, mesh: box.off}\n  - {class_name: crate, mesh: box.off}\n",
       {"catalogue.yaml", "objects[1].class_name", "duplicate class 'crate'"}},
      {"objects:\n  - {class_name: crate, mesh: missing.off}\n",
       {"catalogue.yaml", "objects[0].mesh", "missing.off", "not found"}},
      {"objects:\n  - {class_name: crate, mesh: floating.off}\n",
       {"objects[0].mesh", "floating.off", "lowest point at z = 0", "-0.05"}},
      {"objects:\n  - {class_name: crate, mesh: offcentre.off}\n",
       {"objects[0].mesh", "offcentre.off", "centred", "(1, 0)"}},
      {"objects:\n  - {class_name: crate, mesh: broken.off}\n", {"objects[0].mesh", "broken.off"}},
      {"objects:\n  - {class_name: crate}\n", {"objects[0].mesh", "must be set"}},
      {"objects:\n  - {class_name: 'a crate', mesh: box.off}\n", {"objects[0].class_name", "'a crate'"}},
      {"objects:\n  - {class_name: crate, mesh: box.off, scale: {min: 2, max: 1}}\n",
       {"objects[0].scale", "min 2, max 1"}},
      {"objects:\n  - {class_name: crate, mesh: box.off, scale: {min: -1, max: 1}}\n", {"objects[0].scale", "min -1"}},
      {"objects:\n  - {class_name: crate, mesh: box.off, max_tilt_deg: 95}\n", {"objects[0].max_tilt_deg", "95"}},
      {"objects: []\n", {"catalogue.yaml", "objects", "no objects"}},
      {"objects:\n  - {class_name: crate, mesh: box.off, colour: red}\n", {"catalogue.yaml", "colour"}},
  };
  for (const auto& c : cases) {
    const std::string error = ErrorOf(c.yaml);
    SCOPED_TRACE(c.yaml);
    ASSERT_FALSE(error.empty());
    for (const std::string& needle : c.needles) EXPECT_NE(error.find(needle), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace bathyray
