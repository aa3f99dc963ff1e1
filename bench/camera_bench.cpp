// Camera frames per second over synthetic terrains, in one run:
//   terrains: 501^2 vertices (0.5 M triangles) and 2001^2 (8 M), 0.5 m cells, rough seabed
//   frames:   640 x 480 and 1280 x 960, an oblique forward view 8 m above the seabed
//   stages:   render (cull, LOD, draw, finish), read-back, effects, encode (PNG, JPEG q90)
//   exposure: exposed-* rows use CameraSpec.exposure (float target, auto-exposure, noise);
//             exp+shadows adds lamp_shadows (one 1024^2 shadow map per lamp), exp+shad+det
//             seabed_detail too (the default camera's features)
//   baseline: the bare llvmpipe draw of the same mesh with a trivial shader, culled (same
//             tiles and LOD as the water path) and with every triangle submitted
//   threads:  two OSMesa contexts rendering in two threads of this process
// Medians over BATHYRAY_CAMERA_BENCH_FRAMES frames (default 30) after 3 warm-up frames.
// Run it under several LP_NUM_THREADS settings (llvmpipe reads it at start-up).
// BATHYRAY_CAMERA_CONTACT_SHEET=FILE.png writes a contact sheet instead (ContactSheet
// below; scripts/contact_sheet).
// BATHYRAY_SHADERS=DIR takes the shaders from DIR; BATHYRAY_CAMERA_BENCH_QUICK=1 runs
// only 1280 x 960 over 0.5 M triangles (=640: only 640 x 480).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "proto/frames.h"
#include "proto/proto_conversions.h"
#include "bench/bench_suite.h"
#include "render_server/camera/camera_frame.h"
#include "render_server/scene/scene_builder.h"

namespace bathyray {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// The suite's terrain (bench_suite.h), n x n vertices.
std::shared_ptr<const Scene> Terrain(int n) {
  return bench::MakeTerrainScene(bench::MakeTerrainMesh(n), "bench" + std::to_string(n));
}

CameraParams Params(int width, int height, bool lamps, v1::ImageEncoding encoding,
                    bool exposure = false, bool shadows = false, bool detail = false) {
  v1::CameraSpec spec;
  Eigen::Matrix3d R_BC;  // optical z = body x, x = body y, y = body z
  R_BC << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  ToProto(MakeTransform(Eigen::Vector3d::Zero(), Eigen::Quaterniond(R_BC)), spec.mutable_mount_body());
  spec.set_width_px(static_cast<uint32_t>(width));
  spec.set_height_px(static_cast<uint32_t>(height));
  spec.set_horizontal_fov_deg(70.0);
  spec.set_near_m(0.2);
  spec.set_far_m(60.0);
  spec.set_water_type("IB");
  spec.set_encoding(encoding);
  if (exposure) spec.mutable_exposure()->set_mode(v1::EXPOSURE_MODE_AUTO);
  spec.set_lamp_shadows(shadows);
  spec.set_seabed_detail(detail);
  if (lamps) {
    for (double y : {-0.4, 0.4}) {
      v1::CameraLamp* lamp = spec.add_lamps();
      lamp->mutable_position_body_m()->set_y(y);
      lamp->mutable_direction_body()->set_x(1.0);
      lamp->mutable_direction_body()->set_z(0.5);
      lamp->set_cone_half_angle_rad(0.7);
      lamp->set_intensity(30.0);
    }
  }
  return MakeCameraParams(spec);
}

RigidTransform Pose(int n, int frame) {
  const double centre = 0.25 * (n - 1);
  // Seabed about 40 m deep: 8 m above it, pitched 30 deg down, turning slowly.
  return MakeTransform({centre + 0.05 * frame, centre, 32.0},
                       QuaternionFromRollPitchYaw({0.0, -0.52, 0.3 + 0.002 * frame}));
}

struct Row {
  double render = 0, readback = 0, effects = 0, encode = 0, triangles = 0, tiles = 0;
};

Row WaterFrames(CameraContextPool& pool, const Scene& scene, int n, const CameraParams& base,
                int frames) {
  CameraParams params = base;
  params.want_timing = true;
  CameraFrameScratch scratch;
  v1::CameraResult result;
  std::vector<double> render, readback, effects, encode, triangles, tiles;
  for (int i = -3; i < frames; ++i) {
    RenderCameraFrame(pool, scene, Pose(n, i), params, 1, 0.0, &scratch, &result);
    if (i < 0) continue;
    render.push_back(result.timing().render_s());
    readback.push_back(result.timing().readback_s());
    effects.push_back(result.timing().effects_s());
    encode.push_back(result.timing().encode_s());
    triangles.push_back(static_cast<double>(result.timing().triangles_drawn()));
    tiles.push_back(result.timing().tiles_drawn());
  }
  return {Median(render), Median(readback), Median(effects), Median(encode), Median(triangles),
          Median(tiles)};
}

Row BareFrames(CameraContextPool& pool, const Scene& scene, int n, const CameraParams& params,
               bool cull, int frames) {
  const auto geometry = pool.Geometry(scene);
  CameraFrameBuffers buffers;
  std::vector<double> render, readback, triangles;
  const auto lease = pool.Acquire();
  for (int i = -3; i < frames; ++i) {
    CameraDrawStats stats;
    lease->renderer().Render(geometry, Pose(n, i) * params.X_BC, params, params.intrinsics,
                             {CameraShading::kBare, cull}, &buffers, &stats);
    if (i < 0) continue;
    render.push_back(stats.render_s);
    readback.push_back(stats.readback_s);
    triangles.push_back(static_cast<double>(stats.triangles_drawn));
  }
  return {Median(render), Median(readback), 0, 0, Median(triangles), 0};
}

double TwoThreadFps(CameraContextPool& pool, const Scene& scene, int n, const CameraParams& params,
                    int frames) {
  auto worker = [&](int offset) {
    CameraFrameScratch scratch;
    v1::CameraResult result;
    for (int i = 0; i < frames; ++i) {
      RenderCameraFrame(pool, scene, Pose(n, 2 * i + offset), params, 1, 0.0, &scratch, &result);
    }
  };
  worker(0);  // warm both contexts' caches
  std::thread warm(worker, 1);
  warm.join();
  const auto t0 = Clock::now();
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  return 2.0 * frames / Seconds(t0, Clock::now());
}

// The contact sheet's scene: a 40 m square of gently rippled seabed 20 m deep, its four
// quadrants mud (NW), sand (NE), gravel (SW) and rock (SE) meeting at (20, 20), with the
// catalogue's 1 m mine sphere 2.2 m east of that point and its 1.2 x 0.8 x 0.8 m crate 2.2 m west.
std::string ReadSourceFile(const std::string& relative) {
  std::ifstream in(std::string(BATHYRAY_SOURCE_DIR) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error("camera_bench: cannot read " + relative);
  return text.str();
}

std::shared_ptr<const Scene> ContactSheetScene() {
  constexpr int kCells = 161;
  constexpr double kCell = 0.25;
  std::ostringstream terrain, materials;
  for (std::ostringstream* os : {&terrain, &materials}) {
    *os << "ncols " << kCells << "\nnrows " << kCells << "\nxllcenter 0\nyllcenter 0\ncellsize "
        << kCell << "\nNODATA_value -9999\n";
  }
  for (int r = 0; r < kCells; ++r) {
    const double north = (kCells - 1 - r) * kCell;
    for (int c = 0; c < kCells; ++c) {
      const double east = c * kCell;
      terrain << (c ? " " : "") << -(20.0 + 0.15 * std::sin(0.4 * north + 0.2 * east));
      const int code = (north >= 20.0 ? 0 : 2) + (east >= 20.0 ? 1 : 0);
      materials << (c ? " " : "") << code;
    }
    terrain << "\n";
    materials << "\n";
  }
  v1::SceneDescription d;
  d.set_name("contact sheet");
  d.mutable_terrain()->mutable_file()->set_name("contact.asc");
  d.mutable_terrain()->mutable_file()->set_content(terrain.str());
  d.mutable_terrain()->set_material("sand");
  v1::MaterialMap* map = d.mutable_terrain()->mutable_material_map();
  map->mutable_file()->set_name("contact_materials.asc");
  map->mutable_file()->set_content(materials.str());
  for (const char* m : {"mud", "sand", "gravel", "rock"}) map->add_materials(m);
  auto add = [&](uint32_t id, const char* name, const char* file, double n, double e, double scale) {
    v1::SceneObject* o = d.add_objects();
    o->set_id(id);
    o->set_name(name);
    o->mutable_mesh()->set_name(file);
    o->mutable_mesh()->set_content(ReadSourceFile(std::string("terrains/objects/") + file));
    o->set_material("steel");
    o->set_scale(scale);
    const double z = 20.0 + 0.15 * std::sin(0.4 * n + 0.2 * e);
    ToProto(MakeTransform({n, e, z}, Eigen::Quaterniond::Identity()), o->mutable_pose_ned());
  };
  add(1, "sphere", "mine_sphere.off", 21.0, 22.2, 1.0);
  add(2, "box", "box.off", 19.0, 17.8, 1.0);
  return BuildScene(d);
}

// Frames of the default camera (DefaultCameraSpec: 70 deg, two lamps 0.3 m either side,
// auto-exposure, lamp shadows, seabed detail; 192 x 144 here) over altitudes 1 to 8 m
// (rows) x Jerlov I..3C x {night, day at 20 m} with the lamps on (columns), labelled.
void ContactSheet(const std::string& path) {
  const auto scene = ContactSheetScene();
  CameraContextPool pool(LoadShaderSources(""), 1);
  constexpr int kW = 192, kH = 144;
  const double altitudes[] = {1.0, 2.0, 3.0, 4.0, 6.0, 8.0};
  const char* waters[] = {"I", "IA", "IB", "II", "III", "1C", "3C"};
  const int cols = 2 * 7, rows = 6;
  cv::Mat sheet(rows * kH, cols * kW, CV_8UC3, cv::Scalar(0, 0, 0));
  CameraFrameScratch scratch;
  v1::CameraResult result;
  for (int col = 0; col < cols; ++col) {
    const bool day = col >= 7;
    v1::CameraSpec spec;
    Eigen::Matrix3d R_BC;  // looking down body z, image x starboard, image y aft
    R_BC << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    ToProto(MakeTransform(Eigen::Vector3d::Zero(), Eigen::Quaterniond(R_BC)), spec.mutable_mount_body());
    spec.set_width_px(kW);
    spec.set_height_px(kH);
    spec.set_horizontal_fov_deg(70.0);
    spec.set_near_m(0.1);
    spec.set_far_m(50.0);
    spec.set_water_type(waters[col % 7]);
    spec.set_surface_irradiance(day ? 1.0 : 0.0);
    for (double y : {-0.3, 0.3}) {
      v1::CameraLamp* lamp = spec.add_lamps();
      lamp->mutable_position_body_m()->set_y(y);
      lamp->mutable_direction_body()->set_z(1.0);
      lamp->set_cone_half_angle_rad(0.6);
      lamp->set_intensity(20.0);
    }
    spec.mutable_exposure()->set_mode(v1::EXPOSURE_MODE_AUTO);
    spec.set_lamp_shadows(true);
    spec.set_seabed_detail(true);
    spec.set_encoding(v1::IMAGE_ENCODING_RAW);
    const CameraParams params = MakeCameraParams(spec);
    for (int row = 0; row < rows; ++row) {
      const double z = 20.0 - altitudes[row];
      RenderCameraFrame(pool, *scene, MakeTransform({20.0, 20.0, z}, Eigen::Quaterniond::Identity()),
                        params, 1, 0.0, &scratch, &result);
      cv::Mat rgb(kH, kW, CV_8UC3, result.mutable_image()->data());
      cv::Mat tile = sheet(cv::Rect(col * kW, row * kH, kW, kH));
      cv::cvtColor(rgb, tile, cv::COLOR_RGB2BGR);
      char label[64];
      std::snprintf(label, sizeof label, "%s %s %.0fm", waters[col % 7], day ? "day" : "night",
                    altitudes[row]);
      cv::putText(tile, label, {4, 14}, cv::FONT_HERSHEY_PLAIN, 0.9, cv::Scalar(255, 255, 255), 1);
    }
  }
  if (!cv::imwrite(path, sheet)) throw std::runtime_error("camera_bench: cannot write " + path);
  std::printf("camera_bench: wrote %s (%d x %d frames of %d x %d px)\n", path.c_str(), cols, rows,
              kW, kH);
}

void Run() {
  if (const char* sheet = std::getenv("BATHYRAY_CAMERA_CONTACT_SHEET")) {
    ContactSheet(sheet);
    return;
  }
  const char* env = std::getenv("BATHYRAY_CAMERA_BENCH_FRAMES");
  const int frames = env ? std::max(3, std::atoi(env)) : 30;
  const char* lp = std::getenv("LP_NUM_THREADS");
  const char* shaders = std::getenv("BATHYRAY_SHADERS");
  const char* quick = std::getenv("BATHYRAY_CAMERA_BENCH_QUICK");
  CameraContextPool pool(LoadShaderSources(shaders ? shaders : ""), 2);
  std::printf("camera_bench: %s, LP_NUM_THREADS=%s, %d frames per median\n",
              pool.gl_renderer().c_str(), lp ? lp : "(default)", frames);
  std::printf("%-8s %-9s %-12s %8s %8s %8s %8s %9s %8s %7s %9s\n", "terrain", "frame", "case",
              "render", "readback", "effects", "encode", "tris", "tiles", "fps", "ratio");
  for (const int n : {501, 2001}) {
    if (quick && n != 501) continue;
    const auto t_build = Clock::now();
    const auto scene = Terrain(n);
    (void)pool.Geometry(*scene);
    const double build_s = Seconds(t_build, Clock::now());
    const double mtris = 2.0 * (n - 1) * (n - 1) / 1e6;
    std::printf("-- terrain %.1f M triangles (BVH + tiles built in %.1f s)\n", mtris, build_s);
    for (const auto [w, h] : {std::pair{640, 480}, std::pair{1280, 960}}) {
      if (quick && w != (std::string(quick) == "640" ? 640 : 1280)) continue;
      char label[16], frame[16];
      std::snprintf(label, sizeof label, "%.1fM", mtris);
      std::snprintf(frame, sizeof frame, "%dx%d", w, h);
      const CameraParams sun_raw = Params(w, h, false, v1::IMAGE_ENCODING_RAW);
      const Row bare = BareFrames(pool, *scene, n, sun_raw, true, frames);
      const Row bare_all = BareFrames(pool, *scene, n, sun_raw, false, std::min(frames, 10));
      const Row water = WaterFrames(pool, *scene, n, sun_raw, frames);
      const Row lamps = WaterFrames(pool, *scene, n, Params(w, h, true, v1::IMAGE_ENCODING_RAW), frames);
      const Row exposed = WaterFrames(pool, *scene, n, Params(w, h, false, v1::IMAGE_ENCODING_RAW, true), frames);
      const Row exposed_lamps =
          WaterFrames(pool, *scene, n, Params(w, h, true, v1::IMAGE_ENCODING_RAW, true), frames);
      const Row shadowed = WaterFrames(
          pool, *scene, n, Params(w, h, true, v1::IMAGE_ENCODING_RAW, true, true), frames);
      const Row all_on = WaterFrames(
          pool, *scene, n, Params(w, h, true, v1::IMAGE_ENCODING_RAW, true, true, true), frames);
      const Row png = WaterFrames(pool, *scene, n, Params(w, h, false, v1::IMAGE_ENCODING_PNG), std::min(frames, 10));
      const Row jpeg = WaterFrames(pool, *scene, n, Params(w, h, false, v1::IMAGE_ENCODING_JPEG), frames);
      const double bare_s = bare.render + bare.readback;
      auto print = [&](const char* name, const Row& r, double total_s) {
        std::printf("%-8s %-9s %-12s %7.2fms %7.2fms %7.2fms %7.2fms %9.0f %8.0f %7.1f %9.2f\n",
                    label, frame, name, 1e3 * r.render, 1e3 * r.readback, 1e3 * r.effects,
                    1e3 * r.encode, r.triangles, r.tiles, 1.0 / total_s, total_s / bare_s);
      };
      print("bare-all", bare_all, bare_all.render + bare_all.readback);
      print("bare-culled", bare, bare_s);
      print("water-raw", water, water.render + water.readback + water.effects + water.encode);
      print("water+lamps", lamps, lamps.render + lamps.readback + lamps.effects + lamps.encode);
      print("exposed-raw", exposed, exposed.render + exposed.readback + exposed.effects + exposed.encode);
      print("exposed+lamps", exposed_lamps, exposed_lamps.render + exposed_lamps.readback +
                                                exposed_lamps.effects + exposed_lamps.encode);
      print("exp+shadows", shadowed,
            shadowed.render + shadowed.readback + shadowed.effects + shadowed.encode);
      print("exp+shad+det", all_on, all_on.render + all_on.readback + all_on.effects + all_on.encode);
      print("water-png", png, png.render + png.readback + png.effects + png.encode);
      print("water-jpeg90", jpeg, jpeg.render + jpeg.readback + jpeg.effects + jpeg.encode);
      std::printf("%-8s %-9s %-12s two contexts in two threads: %.1f fps raw (one: %.1f)\n", label,
                  frame, "threads", TwoThreadFps(pool, *scene, n, sun_raw, frames),
                  1.0 / (water.render + water.readback + water.effects + water.encode));
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace bathyray

int main() {
  try {
    bathyray::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "camera_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
