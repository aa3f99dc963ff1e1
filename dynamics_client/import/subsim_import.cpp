#include "dynamics_client/import/subsim_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <pugixml.hpp>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/import/import_mesh.h"
#include "dynamics_client/import/mesh_export.h"
#include "dynamics_client/import/neptune_import.h"
#include "dynamics_client/import/y_up_frame.h"
#include "proto/message_file.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"
#include "proto/text_scan.h"

#include "dynamics_client/import/import_limits.h"

namespace bathyray {
namespace {

constexpr double kDefaultGravityMps2 = 9.81;

// One parsed XML file with line lookup for its nodes.
class XmlFile {
 public:
  XmlFile(std::string path, std::string text, ImportReport* report)
      : path_(std::move(path)), text_(std::move(text)), report_(report) {
    CheckImportFileSize(text_, path_, "the XML reader (pugixml)");
    line_starts_.push_back(0);
    for (size_t i = 0; i < text_.size(); ++i) {
      if (text_[i] == '\n') line_starts_.push_back(i + 1);
    }
    const pugi::xml_parse_result result =
        doc_.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_auto);
    if (!result) {
      ThrowImportError(path_, LineOf(static_cast<size_t>(result.offset)),
                       "malformed XML: ", result.description());
    }
  }

  const std::string& path() const { return path_; }
  std::string dir() const { return std::filesystem::path(path_).parent_path().string(); }
  ImportReport* report() const { return report_; }

  int Line(const pugi::xml_node& node) const {
    const ptrdiff_t offset = node.offset_debug();
    return offset < 0 ? 0 : LineOf(static_cast<size_t>(offset));
  }

  [[noreturn]] void Fail(const pugi::xml_node& node, const std::string& message) const {
    ThrowImportError(path_, Line(node), message);
  }

  pugi::xml_node Root(const std::vector<std::string>& names) const {
    pugi::xml_node root = doc_.document_element();
    for (const std::string& n : names) {
      if (root.name() == n) return root;
    }
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "<" : ", <") + n + ">";
    Fail(root, "the root element is <" + std::string(root.name()) + ">, expected " + list);
  }

  // Element children must be in `allowed`; attributes in `attributes`. Text is reported.
  void Check(const pugi::xml_node& node, const std::vector<std::string>& allowed,
             const std::vector<std::string>& attributes) const {
    for (const pugi::xml_attribute& a : node.attributes()) {
      if (std::find(attributes.begin(), attributes.end(), a.name()) == attributes.end()) {
        std::string list;
        for (const std::string& n : attributes) list += (list.empty() ? "" : ", ") + n;
        Fail(node, "<" + std::string(node.name()) + ">: unknown attribute '" + a.name() +
                       "' (known: " + (list.empty() ? std::string("none") : list) + ")");
      }
    }
    for (const pugi::xml_node& child : node.children()) {
      if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
        std::string text = child.value();
        text.erase(std::remove_if(text.begin(), text.end(),
                                  [](char c) { return std::isspace(static_cast<unsigned char>(c)); }),
                   text.end());
        if (!text.empty()) {
          report_->NotMapped(path_, Line(child), std::string(node.name()) + " text",
                             "'" + text + "' inside <" + node.name() + "> is not SubSim data");
        }
        continue;
      }
      if (child.type() != pugi::node_element) continue;
      if (std::find(allowed.begin(), allowed.end(), child.name()) == allowed.end()) {
        std::string list;
        for (const std::string& n : allowed) list += (list.empty() ? "<" : ", <") + n + ">";
        Fail(child, "unknown element <" + std::string(child.name()) + "> in <" + node.name() +
                        "> (known: " + (list.empty() ? std::string("none") : list) + ")");
      }
    }
  }

  pugi::xml_node Child(const pugi::xml_node& node, const char* name, bool required) const {
    pugi::xml_node found;
    for (const pugi::xml_node& child : node.children(name)) {
      if (found) Fail(child, "<" + std::string(name) + "> is given twice in <" + node.name() + ">");
      found = child;
    }
    if (!found && required) {
      Fail(node, "<" + std::string(node.name()) + "> needs a <" + name + "> element");
    }
    return found;
  }

  std::string Text(const pugi::xml_node& node, const char* attribute) const {
    const pugi::xml_attribute a = node.attribute(attribute);
    if (!a) Fail(node, "<" + std::string(node.name()) + "> needs the attribute " + attribute);
    return a.value();
  }

  double Number(const pugi::xml_node& node, const char* attribute) const {
    const std::string text = Text(node, attribute);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    while (end != nullptr && *end != '\0' && std::isspace(static_cast<unsigned char>(*end))) ++end;
    if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v)) {
      Fail(node, "<" + std::string(node.name()) + " " + attribute + ">: '" + text +
                     "' is not a number");
    }
    return v;
  }

  double Number(const pugi::xml_node& node, const char* attribute, double fallback) const {
    return node.attribute(attribute) ? Number(node, attribute) : fallback;
  }

  // x, y, z attributes (all required).
  Eigen::Vector3d Vector(const pugi::xml_node& node) const {
    Check(node, {}, {"x", "y", "z"});
    return {Number(node, "x"), Number(node, "y"), Number(node, "z")};
  }

  std::string Where(const pugi::xml_node& node) const { return SourceLocation(path_, Line(node)); }

 private:
  int LineOf(size_t offset) const {
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    return static_cast<int>(it - line_starts_.begin());
  }

  std::string path_;
  std::string text_;
  ImportReport* report_;
  std::vector<size_t> line_starts_;
  pugi::xml_document doc_;
};

std::unique_ptr<XmlFile> OpenReferenced(const XmlFile& from, const pugi::xml_node& node,
                                        const char* attribute, const std::string& field) {
  const ResolvedFile f = ReadReferencedFile(from.dir(), from.Text(node, attribute), from.path(),
                                            from.Line(node), field, from.report());
  return std::make_unique<XmlFile>(f.path, f.content, from.report());
}

void SetVector(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x() + 0.0);
  out->set_y(v.y() + 0.0);
  out->set_z(v.z() + 0.0);
}

struct World {
  double gravity_mps2 = kDefaultGravityMps2;
  double density_kgpm3 = 1026.0;
  bool have_water = false;
  double linear_viscosity_per_s = 0.0;
  double angular_viscosity_per_s = 0.0;
  std::string file;
};

// A mesh of an object XML's Graphics section in NED axes, metres.
struct ObjectGraphics {
  bool present = false;
  TriangleMesh mesh_ned;
  std::string model_name;
};

ObjectGraphics ReadGraphics(const XmlFile& x, const pugi::xml_node& graphics, bool load) {
  ObjectGraphics g;
  if (!graphics) return g;
  x.Check(graphics, {"Origin", "Scale", "Model"}, {});
  const pugi::xml_node model = x.Child(graphics, "Model", true);
  x.Check(model, {}, {"file"});
  g.present = true;
  g.model_name = x.Text(model, "file");
  if (!load) return g;
  Eigen::Vector3d scale(1, 1, 1), origin(0, 0, 0);
  if (const pugi::xml_node s = x.Child(graphics, "Scale", false)) scale = x.Vector(s);
  if (const pugi::xml_node o = x.Child(graphics, "Origin", false)) origin = x.Vector(o);
  const ResolvedFile f = ReadReferencedFile(x.dir(), g.model_name, x.path(), x.Line(model),
                                            "Graphics.Model.file", x.report());
  TriangleMesh m = ScaledMesh(ReadImportMesh(f.content, f.path), scale);
  for (Eigen::Vector3f& v : m.vertices_m) v += origin.cast<float>();
  g.mesh_ned = TransformedMesh(m, NedFromYUp(), 1.0);
  return g;
}

World ReadWorld(const XmlFile& x, ImportResult* result, std::vector<std::string>* object_files,
                std::vector<std::pair<const XmlFile*, pugi::xml_node>>* object_nodes) {
  ImportReport* report = x.report();
  World w;
  w.file = x.path();
  const pugi::xml_node root = x.Root({"World"});
  x.Check(root, {"Environment", "WorldObjects"}, {});
  const pugi::xml_node env = x.Child(root, "Environment", true);
  x.Check(env, {"Physics", "Water", "Terrain", "Visibility"}, {});
  if (const pugi::xml_node physics = x.Child(env, "Physics", false)) {
    x.Check(physics, {"Engine", "Gravity"}, {});
    if (const pugi::xml_node engine = x.Child(physics, "Engine", false)) {
      x.Check(engine, {}, {"engine"});
      report->NotMapped(x.path(), x.Line(engine), "Environment.Physics.Engine",
                        "'" + x.Text(engine, "engine") + "': Bathyray integrates Fossen's "
                        "equations itself (RK4)");
    }
    if (const pugi::xml_node gravity = x.Child(physics, "Gravity", false)) {
      const Eigen::Vector3d g = x.Vector(gravity);
      if (g.x() != 0.0 || g.z() != 0.0 || !(g.y() < 0.0)) {
        x.Fail(gravity, "<Gravity>: only a downward gravity (0, -g, 0) in SubSim's y-up world "
                        "is supported");
      }
      w.gravity_mps2 = -g.y();
      report->Assume(x.path(), x.Line(gravity), "Environment.Physics.Gravity",
                     "g = " + ExactNumber(w.gravity_mps2) + " m/s^2 (down = -y) makes the "
                     "vehicles' weight and buoyancy" +
                         std::string(w.gravity_mps2 != kDefaultGravityMps2
                                         ? "; Bathyray's IMU and pressure sensors use 9.81"
                                         : ""));
    }
  }
  if (const pugi::xml_node water = x.Child(env, "Water", false)) {
    x.Check(water, {"Dimensions", "Texture"}, {"density", "linear_viscosity", "angular_viscosity"});
    w.have_water = true;
    w.density_kgpm3 = x.Number(water, "density", 1026.0);
    if (!(w.density_kgpm3 > 900.0 && w.density_kgpm3 <= 1100.0)) {
      x.Fail(water, "<Water density>: " + ExactNumber(w.density_kgpm3) +
                        " kg/m^3 is outside Bathyray's (900, 1100]");
    }
    result->scenario.mutable_environment()->set_water_density_kgpm3(w.density_kgpm3);
    w.linear_viscosity_per_s = x.Number(water, "linear_viscosity", 0.0);
    w.angular_viscosity_per_s = x.Number(water, "angular_viscosity", 0.0);
    if (w.linear_viscosity_per_s < 0.0 || w.angular_viscosity_per_s < 0.0) {
      x.Fail(water, "<Water>: viscosities must be >= 0");
    }
    if (const pugi::xml_node dims = x.Child(water, "Dimensions", false)) {
      x.Check(dims, {}, {"width", "length"});
      report->NotMapped(x.path(), x.Line(dims), "Environment.Water.Dimensions",
                        ExactNumber(x.Number(dims, "width")) + " m x " +
                            ExactNumber(x.Number(dims, "length")) +
                            " m: Bathyray's water has no lateral bounds (the terrain bounds it)");
    }
    if (const pugi::xml_node tex = x.Child(water, "Texture", false)) {
      x.Check(tex, {}, {"file"});
      report->NotMapped(x.path(), x.Line(tex), "Environment.Water.Texture",
                        "'" + x.Text(tex, "file") + "' (graphics only)");
    }
  } else {
    report->Assume(x.path(), x.Line(env), "Environment.Water", "not given: sea water, 1026 kg/m^3");
  }
  const pugi::xml_node terrain = x.Child(env, "Terrain", true);
  x.Check(terrain, {"Origin", "Dimensions", "Heightmap", "Texture"}, {});
  const pugi::xml_node dims = x.Child(terrain, "Dimensions", true);
  x.Check(dims, {}, {"width", "length", "depth"});
  const double width_m = x.Number(dims, "width"), length_m = x.Number(dims, "length"),
               depth_m = x.Number(dims, "depth");
  if (!(width_m > 0.0) || !(length_m > 0.0) || !(depth_m >= 0.0)) {
    x.Fail(dims, "<Terrain><Dimensions>: width and length must be > 0 m and depth >= 0 m");
  }
  Eigen::Vector3d origin(0, 0, 0);
  if (const pugi::xml_node o = x.Child(terrain, "Origin", false)) origin = x.Vector(o);
  const pugi::xml_node hm = x.Child(terrain, "Heightmap", true);
  x.Check(hm, {}, {"file"});
  const ResolvedFile image_file = ReadReferencedFile(x.dir(), x.Text(hm, "file"), x.path(), x.Line(hm),
                                                     "Environment.Terrain.Heightmap.file", report);
  const std::vector<uchar> bytes(image_file.content.begin(), image_file.content.end());
  const cv::Mat raw = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  if (raw.empty()) x.Fail(hm, "<Heightmap file>: '" + image_file.path + "' is not an image OpenCV reads");
  cv::Mat grey = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
  if (raw.channels() > 1) {
    report->Assume(x.path(), x.Line(hm), "Environment.Terrain.Heightmap",
                   "a colour image: heights from its grey level");
  }
  const double max_count = grey.depth() == CV_16U ? 65535.0 : 255.0;
  cv::Mat heights;
  grey.convertTo(heights, CV_64F, depth_m / max_count, origin.y());
  const double dx = width_m / heights.cols, dz = length_m / heights.rows;
  double cell_m = dx;
  if (std::abs(dx - dz) > 1e-9 * std::max(dx, dz)) {
    cell_m = std::min(dx, dz);
    const int cols = static_cast<int>(std::lround(width_m / cell_m));
    const int rows = static_cast<int>(std::lround(length_m / cell_m));
    cv::Mat resized;
    cv::resize(heights, resized, cv::Size(cols, rows), 0, 0, cv::INTER_LINEAR);
    heights = resized;
    cell_m = width_m / cols;
    report->Assume(x.path(), x.Line(hm), "Environment.Terrain.Heightmap",
                   "pixels of " + ExactNumber(dx) + " m x " + ExactNumber(dz) +
                       " m resampled (bilinear) to square cells of " + ExactNumber(cell_m) + " m");
  }
  // Image column u runs along x (north), row v along z (east); grid row 0 is north.
  ElevationGrid grid;
  grid.rows = heights.cols;
  grid.cols = heights.rows;
  grid.cell_size_m = cell_m;
  // The heightmap is centred on the terrain's Origin (the seed's Mako starts at x = 10,
  // z = 0: inside a 25 m x 50 m pool only if the pool is centred there).
  grid.north_of_row0_m = origin.x() - 0.5 * width_m + (grid.rows - 0.5) * cell_m;
  grid.east_of_col0_m = origin.z() - 0.5 * length_m + 0.5 * cell_m;
  grid.elevation_m.resize(static_cast<size_t>(grid.rows) * static_cast<size_t>(grid.cols));
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      grid.elevation_m[static_cast<size_t>(r) * static_cast<size_t>(grid.cols) + static_cast<size_t>(c)] =
          static_cast<float>(heights.at<double>(c, grid.rows - 1 - r));
    }
  }
  report->Assume(x.path(), x.Line(terrain), "Environment.Terrain",
                 "heightmap " + std::to_string(heights.cols) + " x " + std::to_string(heights.rows) +
                     " px over " + ExactNumber(width_m) + " m (x, north) x " + ExactNumber(length_m) +
                     " m (z, east) centred on (" + ExactNumber(origin.x()) + ", " + ExactNumber(origin.z()) +
                     "); elevation = " + ExactNumber(origin.y()) + " + " + ExactNumber(depth_m) +
                     " m x count / " + ExactNumber(max_count) + " (black: " +
                     ExactNumber(-origin.y()) + " m deep), y = 0 the surface");
  const std::string name = "terrain/" + SafeStem(std::filesystem::path(x.Text(hm, "file")).stem().string()) + ".asc";
  const std::string asc = EsriAsciiText(grid);
  result->files.push_back({name, asc});
  result->scene.mutable_terrain()->mutable_file()->set_name(name);
  result->scene.mutable_terrain()->mutable_file()->set_content(asc);
  if (const pugi::xml_node tex = x.Child(terrain, "Texture", false)) {
    x.Check(tex, {}, {"file"});
    report->NotMapped(x.path(), x.Line(tex), "Environment.Terrain.Texture",
                      "'" + x.Text(tex, "file") + "' (graphics only)");
  }
  if (const pugi::xml_node vis = x.Child(env, "Visibility", false)) {
    x.Check(vis, {"Fog"}, {});
    if (const pugi::xml_node fog = x.Child(vis, "Fog", false)) {
      x.Check(fog, {}, {"density", "depth"});
      report->NotMapped(x.path(), x.Line(fog), "Environment.Visibility.Fog",
                        "density " + ExactNumber(x.Number(fog, "density", 0.0)) + ", depth " +
                            ExactNumber(x.Number(fog, "depth", 0.0)) +
                            ": Bathyray's camera models water by Jerlov type (camera water_type)");
    }
  }
  if (const pugi::xml_node objects = x.Child(root, "WorldObjects", false)) {
    x.Check(objects, {"WorldObject"}, {});
    for (const pugi::xml_node& o : objects.children("WorldObject")) {
      x.Check(o, {}, {"file"});
      object_files->push_back(x.Text(o, "file"));
      object_nodes->emplace_back(&x, o);
    }
  }
  return w;
}

struct Body {
  double mass_kg = 0.0;
  double volume_m3 = 0.0;
  Eigen::Vector3d first_moment_mass = Eigen::Vector3d::Zero();    // sum m p (FRD)
  Eigen::Vector3d first_moment_volume = Eigen::Vector3d::Zero();  // sum V p
  Eigen::Matrix3d inertia_O = Eigen::Matrix3d::Zero();
  std::set<std::string> names;
};

void ReadPrimitives(const XmlFile& x, const pugi::xml_node& primitives, Body* body) {
  x.Check(primitives, {"Box", "Sphere"}, {});
  for (const pugi::xml_node& p : primitives.children()) {
    if (p.type() != pugi::node_element) continue;
    const bool box = std::string(p.name()) == "Box";
    x.Check(p, box ? std::vector<std::string>{"Position", "Dimensions", "Mass"}
                   : std::vector<std::string>{"Position", "Radius", "Mass"},
            {"name"});
    body->names.insert(p.attribute("name").value());
    Eigen::Vector3d p_yup(0, 0, 0);
    if (const pugi::xml_node pos = x.Child(p, "Position", false)) p_yup = x.Vector(pos);
    const Eigen::Vector3d p_B = NedFromYUp(p_yup);
    const pugi::xml_node mass_node = x.Child(p, "Mass", true);
    x.Check(mass_node, {}, {"mass"});
    const double m = x.Number(mass_node, "mass");
    if (!(m > 0.0)) x.Fail(mass_node, "<Mass mass>: must be > 0 kg, got " + ExactNumber(m));
    Eigen::Matrix3d I_c = Eigen::Matrix3d::Zero();
    double volume = 0.0;
    if (box) {
      const pugi::xml_node d = x.Child(p, "Dimensions", true);
      x.Check(d, {}, {"width", "height", "depth"});
      // width along x (forward), height along y (up -> FRD z), depth along z (-> FRD y).
      const double ex = x.Number(d, "width"), ez = x.Number(d, "height"), ey = x.Number(d, "depth");
      if (!(ex > 0.0 && ey > 0.0 && ez > 0.0)) x.Fail(d, "<Dimensions>: must be > 0 m");
      volume = ex * ey * ez;
      I_c.diagonal() << m / 12.0 * (ey * ey + ez * ez), m / 12.0 * (ex * ex + ez * ez),
          m / 12.0 * (ex * ex + ey * ey);
    } else {
      const pugi::xml_node rn = x.Child(p, "Radius", true);
      x.Check(rn, {}, {"radius"});
      const double r = x.Number(rn, "radius");
      if (!(r > 0.0)) x.Fail(rn, "<Radius radius>: must be > 0 m");
      volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
      I_c = 0.4 * m * r * r * Eigen::Matrix3d::Identity();
    }
    body->mass_kg += m;
    body->volume_m3 += volume;
    body->first_moment_mass += m * p_B;
    body->first_moment_volume += volume * p_B;
    // Parallel axis theorem: inertia about O.
    body->inertia_O += I_c + m * (p_B.squaredNorm() * Eigen::Matrix3d::Identity() - p_B * p_B.transpose());
  }
  if (body->mass_kg == 0.0) x.Fail(primitives, "<Primitives> holds no Box or Sphere");
}

// X_BS with S's +x along `axis` (FRD), at `position` (FRD).
v1::Pose AxisMount(const Eigen::Vector3d& position, const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), axis);
  v1::Pose pose;
  SetVector(position, pose.mutable_position_m());
  pose.mutable_orientation()->set_w(q.w());
  pose.mutable_orientation()->set_x(q.x() + 0.0);
  pose.mutable_orientation()->set_y(q.y() + 0.0);
  pose.mutable_orientation()->set_z(q.z() + 0.0);
  return pose;
}

struct Placement {
  Eigen::Vector3d position_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitX();
};

Placement ReadPlacement(const XmlFile& x, const pugi::xml_node& node, const Body& body,
                        bool needs_axis) {
  Placement out;
  if (const pugi::xml_node pos = x.Child(node, "Position", false)) out.position_B = NedFromYUp(x.Vector(pos));
  if (const pugi::xml_node axis = x.Child(node, "Axis", needs_axis)) {
    const Eigen::Vector3d a = NedFromYUp(x.Vector(axis));
    if (!(a.norm() > 0.0)) x.Fail(axis, "<Axis>: must not be zero");
    out.axis_B = a.normalized();
  }
  if (const pugi::xml_node c = x.Child(node, "Connection", false)) {
    x.Check(c, {}, {"connects"});
    const std::string target = x.Text(c, "connects");
    if (!body.names.count(target)) {
      x.Fail(c, "<Connection connects>: '" + target + "' is not a primitive of this object");
    }
  }
  return out;
}

struct VehicleRead {
  v1::VehicleSpec vehicle;
  v1::Pose initial_pose_ned;
};

VehicleRead ReadSubmarine(const XmlFile& x, const World& world, const SubSimOptions& options) {
  ImportReport* report = x.report();
  const pugi::xml_node root = x.Root({"Submarine"});
  x.Check(root, {"Origin", "Graphics", "Noise", "Physics"}, {"name"});
  VehicleRead out;
  v1::VehicleSpec& v = out.vehicle;
  v.set_name(root.attribute("name") ? root.attribute("name").value()
                                    : std::filesystem::path(x.path()).stem().string());
  Eigen::Vector3d origin(0, 0, 0);
  if (const pugi::xml_node o = x.Child(root, "Origin", false)) origin = x.Vector(o);
  out.initial_pose_ned = MakePoseProto(NedFromYUp(origin) + Eigen::Vector3d::Zero(), RollPitchYaw{});
  const ObjectGraphics graphics = ReadGraphics(x, x.Child(root, "Graphics", false), false);
  if (graphics.present) {
    report->NotMapped(x.path(), x.Line(x.Child(root, "Graphics", false)), "Graphics",
                      "model '" + graphics.model_name + "' (the vehicle's graphics): Bathyray's "
                      "VehicleSpec has no visual model");
  }
  const pugi::xml_node physics = x.Child(root, "Physics", true);
  x.Check(physics, {"Primitives", "Sensors", "Actuators"}, {});
  Body body;
  ReadPrimitives(x, x.Child(physics, "Primitives", true), &body);
  v.set_mass_kg(body.mass_kg);
  const Eigen::Matrix3d& I = body.inertia_O;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) v.add_inertia_kgm2(I(i, j) + 0.0);
  }
  const Eigen::Vector3d r_bg = body.first_moment_mass / body.mass_kg;
  const Eigen::Vector3d r_bb = body.first_moment_volume / body.volume_m3;
  SetVector(r_bg, v.mutable_center_of_gravity_body_m());
  SetVector(r_bb, v.mutable_center_of_buoyancy_body_m());
  v.set_weight_n(body.mass_kg * world.gravity_mps2);
  v.set_buoyancy_n(world.density_kgpm3 * world.gravity_mps2 * body.volume_m3);
  const int prim_line = x.Line(x.Child(physics, "Primitives", true));
  report->Assume(x.path(), prim_line, "Physics.Primitives",
                 "one rigid body: mass " + ExactNumber(body.mass_kg) + " kg, volume " +
                     ExactNumber(body.volume_m3) + " m^3, W = m g = " + ExactNumber(v.weight_n()) +
                     " N, B = rho g V = " + ExactNumber(v.buoyancy_n()) +
                     " N, inertia of the solids about the origin, CB at the volume centre");
  report->Assume(x.path(), prim_line, "added_mass", "SubSim models none: zero");
  if (v.buoyancy_n() > 1.5 * v.weight_n()) {
    report->Assume(x.path(), prim_line, "buoyancy",
                   "B is " + ExactNumber(v.buoyancy_n() / v.weight_n()) +
                       " x W: the vehicle floats high (the primitives' mass and volume as given)");
  }
  v1::Matrix6* d = v.mutable_linear_damping();
  for (int i = 0; i < 3; ++i) d->add_values(body.mass_kg * world.linear_viscosity_per_s);
  for (int i = 0; i < 3; ++i) d->add_values(I(i, i) * world.angular_viscosity_per_s);
  report->Assume(world.file, 0, "Environment.Water.linear_viscosity",
                 "read as Newton's damping rates (1/s): " + v.name() +
                     "'s linear damping D = m c_l = " + ExactNumber(d->values(0)) +
                     " N/(m/s) (surge, sway, heave) and I c_a (roll, pitch, yaw)");

  std::map<std::string, v1::SensorConfig*> sensors;
  std::map<std::string, std::string> sensor_kind;
  std::set<std::string> actuators;
  if (const pugi::xml_node list = x.Child(physics, "Sensors", false)) {
    x.Check(list, {"Velocimeter", "PSD", "EchoSounder", "Inclinometer", "Compass", "Gyroscope"}, {});
    for (const pugi::xml_node& s : list.children()) {
      if (s.type() != pugi::node_element) continue;
      const std::string kind = s.name();
      x.Check(s, {"Position", "Axis", "Connection"}, {"name"});
      const std::string name = x.Text(s, "name");
      if (sensors.count(name)) x.Fail(s, "sensor '" + name + "' is defined twice");
      const bool ranged = kind == "PSD" || kind == "EchoSounder";
      const Placement pl = ReadPlacement(x, s, body, kind == "Velocimeter" || ranged);
      v1::SensorConfig* c = v.add_sensors();
      c->set_name(SafeStem(name));
      c->set_rate_hz(options.sensor_rate_hz);
      const v1::Pose mount = AxisMount(pl.position_B, pl.axis_B);
      if (kind == "Velocimeter") {
        *c->mutable_velocimeter()->mutable_mount_body() = mount;
      } else if (ranged) {
        v1::EchoSounderSpec* e = c->mutable_echo_sounder();
        *e->mutable_mount_body() = mount;
        e->set_cone_half_angle_rad(0.001);
        e->set_ray_count(1);
        e->set_max_range_m(options.psd_max_range_m);
        e->set_range_resolution_m(0.01);
        report->Assume(x.path(), x.Line(s), kind + " " + name,
                       "a single ray along Axis (echo_sounder, ray_count 1), max range " +
                           ExactNumber(options.psd_max_range_m) + " m, 0.01 m bins (not in the file)");
      } else if (kind == "Inclinometer") {
        *c->mutable_inclinometer()->mutable_mount_body() = mount;
      } else if (kind == "Compass") {
        *c->mutable_compass()->mutable_mount_body() = mount;
      } else {
        *c->mutable_imu()->mutable_mount_body() = mount;
        report->Assume(x.path(), x.Line(s), kind + " " + name,
                       "an imu: its gyroscope part; the accelerometer part is logged too");
      }
      report->Assume(x.path(), x.Line(s), kind + " " + name + ".rate",
                     "not in the file: " + ExactNumber(options.sensor_rate_hz) + " Hz");
      sensors[name] = c;
      sensor_kind[name] = kind;
    }
  }
  if (const pugi::xml_node list = x.Child(physics, "Actuators", false)) {
    x.Check(list, {"Propeller", "ImpulseActuator"}, {});
    for (const pugi::xml_node& a : list.children()) {
      if (a.type() != pugi::node_element) continue;
      const std::string kind = a.name();
      const bool propeller = kind == "Propeller";
      x.Check(a, propeller ? std::vector<std::string>{"Position", "Axis", "Connection", "Alpha"}
                           : std::vector<std::string>{"Position", "Axis", "Connection"},
              {"name"});
      const std::string name = x.Text(a, "name");
      if (!actuators.insert(name).second) x.Fail(a, "actuator '" + name + "' is defined twice");
      const Placement pl = ReadPlacement(x, a, body, true);
      v1::ThrusterSpec* t = v.add_thrusters();
      t->set_name(SafeStem(name));
      SetVector(pl.position_B, t->mutable_position_body_m());
      SetVector(pl.axis_B, t->mutable_direction_body());
      if (propeller) {
        const pugi::xml_node alpha = x.Child(a, "Alpha", true);
        x.Check(alpha, {}, {"lumped"});
        const double lumped = x.Number(alpha, "lumped");
        if (!(lumped > 0.0)) x.Fail(alpha, "<Alpha lumped>: must be > 0");
        t->set_thrust_coeff_forward_n_per_rpm2(lumped);
        t->set_thrust_coeff_backward_n_per_rpm2(lumped);
        report->Assume(x.path(), x.Line(alpha), "Propeller " + name + ".Alpha",
                       "lumped " + ExactNumber(lumped) + ": T = alpha |u| u (Yoerger's lumped "
                       "model) as an affine thruster; SubSim's command u is the thruster command");
      } else {
        t->set_thrust_coeff_forward_n_per_rpm2(1.0);
        t->set_thrust_coeff_backward_n_per_rpm2(1.0);
        v1::ThrustLookupTableSpec* table = t->mutable_lookup_table();
        for (double c : {-1e6, 0.0, 1e6}) {
          table->add_command(c);
          table->add_thrust_n(c);
        }
        report->Assume(x.path(), x.Line(a), "ImpulseActuator " + name,
                       "a force along Axis equal to the command, in N (lookup table, "
                       "linear up to 1e6)");
      }
    }
  }
  if (const pugi::xml_node noise = x.Child(root, "Noise", false)) {
    x.Check(noise, {"WhiteNoise"}, {});
    for (const pugi::xml_node& n : noise.children("WhiteNoise")) {
      x.Check(n, {}, {"strength", "connects"});
      const double strength = x.Number(n, "strength");
      if (!(strength >= 0.0)) x.Fail(n, "<WhiteNoise strength>: must be >= 0");
      const std::string target = x.Text(n, "connects");
      if (actuators.count(target)) {
        report->NotMapped(x.path(), x.Line(n), "Noise.WhiteNoise " + target,
                          "strength " + ExactNumber(strength) + " on an actuator's control "
                          "signal: Bathyray's error models are for sensors");
        continue;
      }
      auto it = sensors.find(target);
      if (it == sensors.end()) {
        x.Fail(n, "<WhiteNoise connects>: no sensor or actuator '" + target + "'");
      }
      v1::SensorConfig* c = it->second;
      const std::string& kind = sensor_kind[target];
      if (kind == "PSD" || kind == "EchoSounder") {
        c->mutable_echo_sounder()->set_range_noise_stddev_m(strength / 1000.0);
        report->Assume(x.path(), x.Line(n), "Noise.WhiteNoise " + target,
                       "strength " + ExactNumber(strength) + " in millimetres (RoBIOS PSDGet): "
                       "range_noise_stddev_m = " + ExactNumber(strength / 1000.0));
      } else {
        v1::ErrorModelSpec* e = kind == "Velocimeter"    ? c->mutable_velocimeter()->mutable_error()
                                : kind == "Inclinometer" ? c->mutable_inclinometer()->mutable_error()
                                : kind == "Compass"      ? c->mutable_compass()->mutable_error()
                                                         : c->mutable_imu()->mutable_gyroscope();
        e->set_white_noise_stddev(strength);
        report->Assume(x.path(), x.Line(n), "Noise.WhiteNoise " + target,
                       "strength " + ExactNumber(strength) + " as the white noise standard "
                       "deviation in the sensor's SI unit");
      }
    }
  }
  try {
    (void)MakeVehicleModel(v);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(x.path() + ": the imported vehicle is not valid: " + e.what());
  }
  return out;
}

void AddWorldObject(const XmlFile& x, uint32_t id, ImportResult* result, std::set<std::string>* used) {
  ImportReport* report = x.report();
  const pugi::xml_node root = x.Root({"WorldObject", "Submarine", "Object"});
  x.Check(root, {"Origin", "Graphics", "Noise", "Physics"}, {"name"});
  const std::string name = root.attribute("name") ? root.attribute("name").value()
                                                  : std::filesystem::path(x.path()).stem().string();
  Eigen::Vector3d origin(0, 0, 0);
  if (const pugi::xml_node o = x.Child(root, "Origin", false)) origin = x.Vector(o);
  const ObjectGraphics g = ReadGraphics(x, x.Child(root, "Graphics", true), true);
  std::string stem = SafeStem(name);
  for (int k = 2; used->count(stem); ++k) stem = SafeStem(name) + "_" + std::to_string(k);
  used->insert(stem);
  const std::string file = "meshes/" + stem + ".obj";
  const std::string obj = ObjText(g.mesh_ned, "From " + g.model_name + " (SubSim, y up) by "
                                  "dynamics_client import subsim:\nGraphics Scale and Origin applied, "
                                  "axes turned to NED (north = x, east = z, down = -y).");
  result->files.push_back({file, obj});
  v1::SceneObject* object = result->scene.add_objects();
  object->set_id(id);
  object->set_name(stem);
  object->mutable_mesh()->set_name(file);
  object->mutable_mesh()->set_content(obj);
  object->set_scale(1.0);
  object->set_material("object");
  *object->mutable_pose_ned() = MakePoseProto(NedFromYUp(origin) + Eigen::Vector3d::Zero(), RollPitchYaw{});
  if (const pugi::xml_node physics = x.Child(root, "Physics", false)) {
    report->NotMapped(x.path(), x.Line(physics), "Physics",
                      "passive object '" + name + "': Bathyray's scene objects are static");
  }
  if (const pugi::xml_node noise = x.Child(root, "Noise", false)) {
    report->NotMapped(x.path(), x.Line(noise), "Noise", "on a passive object");
  }
}

}  // namespace

ImportResult ImportSubSim(const std::string& sub_path, const SubSimOptions& options) {
  ImportResult result;
  ImportReport* report = &result.report;
  const XmlFile sub(sub_path, ReadFileBytes(sub_path), report);
  const pugi::xml_node root = sub.Root({"Simulation"});
  sub.Check(root, {"Docu", "World", "WorldObjects", "SimulatorSettings"}, {});
  result.scenario.set_name(std::filesystem::path(sub_path).stem().string());
  if (const pugi::xml_node docu = sub.Child(root, "Docu", false)) {
    sub.Check(docu, {}, {"text"});
    result.scenario.set_name(sub.Text(docu, "text"));
  }
  const pugi::xml_node world_node = sub.Child(root, "World", true);
  sub.Check(world_node, {}, {"file"});
  const std::unique_ptr<XmlFile> world_xml = OpenReferenced(sub, world_node, "file", "World.file");
  std::vector<std::string> object_files;
  std::vector<std::pair<const XmlFile*, pugi::xml_node>> object_nodes;
  const World world = ReadWorld(*world_xml, &result, &object_files, &object_nodes);

  std::vector<std::unique_ptr<XmlFile>> opened;
  std::vector<VehicleRead> subs;
  if (const pugi::xml_node objects = sub.Child(root, "WorldObjects", false)) {
    sub.Check(objects, {"Submarine", "WorldObject"}, {});
    for (const pugi::xml_node& o : objects.children()) {
      if (o.type() != pugi::node_element) continue;
      if (std::string(o.name()) == "Submarine") {
        sub.Check(o, {"Client"}, {"file", "hdtfile"});
        if (o.attribute("hdtfile")) {
          report->NotMapped(sub_path, sub.Line(o), "Submarine.hdtfile",
                            "'" + std::string(o.attribute("hdtfile").value()) +
                                "' (SubSim's hydrodynamics table; its format is not published)");
        }
        if (const pugi::xml_node client = sub.Child(o, "Client", false)) {
          sub.Check(client, {}, {"file"});
          report->NotMapped(sub_path, sub.Line(client), "Submarine.Client",
                            "'" + sub.Text(client, "file") + "' (the controller program) is not "
                            "run: the vehicle gets no commands; add commands or a mission to "
                            "scenario.json");
        }
        const std::unique_ptr<XmlFile> auv = OpenReferenced(sub, o, "file", "Submarine.file");
        subs.push_back(ReadSubmarine(*auv, world, options));
      } else {
        sub.Check(o, {}, {"file"});
        object_nodes.emplace_back(&sub, o);
      }
    }
  }
  if (subs.empty()) sub.Fail(root, "no <Submarine> in <WorldObjects>");
  std::set<std::string> used_meshes;
  uint32_t id = 1;
  for (const auto& [from, node] : object_nodes) {
    const std::unique_ptr<XmlFile> obj = OpenReferenced(*from, node, "file", "WorldObject.file");
    AddWorldObject(*obj, id++, &result, &used_meshes);
  }
  if (const pugi::xml_node settings = sub.Child(root, "SimulatorSettings", false)) {
    sub.Check(settings, {"Physics", "View", "Visualize"}, {});
    if (const pugi::xml_node physics = sub.Child(settings, "Physics", false)) {
      sub.Check(physics, {}, {"noise", "speed"});
      if (physics.attribute("noise")) {
        report->NotMapped(sub_path, sub.Line(physics), "SimulatorSettings.Physics.noise",
                          ExactNumber(sub.Number(physics, "noise")) + " (global physics noise): "
                          "Bathyray's noise lives in each sensor's error model");
      }
      if (physics.attribute("speed")) {
        report->NotMapped(sub_path, sub.Line(physics), "SimulatorSettings.Physics.speed",
                          ExactNumber(sub.Number(physics, "speed")) + ": the run is offline (as "
                          "fast as possible); run --pacing real-time --speedup N paces it");
      }
    }
    for (const char* gui : {"View", "Visualize"}) {
      if (const pugi::xml_node n = sub.Child(settings, gui, false)) {
        std::string attrs;
        for (const pugi::xml_attribute& a : n.attributes()) {
          if (!attrs.empty()) attrs += ' ';
          attrs.append(a.name()).append("=").append(a.value());
        }
        report->NotMapped(sub_path, sub.Line(n), std::string("SimulatorSettings.") + gui,
                          attrs + " (SubSim's GUI)");
      }
    }
  }
  result.scenario.set_duration_s(kImportedDurationS);
  report->Assume(sub_path, 0, "duration",
                 "SubSim runs until stopped: scenario duration_s = " + ExactNumber(kImportedDurationS) + " s");
  std::vector<std::pair<v1::VehicleSpec, v1::Pose>> vehicles;
  for (const VehicleRead& v : subs) vehicles.emplace_back(v.vehicle, v.initial_pose_ned);
  AddImportedVehicles(vehicles, &result);
  result.scene.set_name(std::filesystem::path(world.file).stem().string());
  result.scenario.set_scene_file(result.scene_file);
  return result;
}

}  // namespace bathyray
