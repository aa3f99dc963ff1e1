// Helpers of the import tests: a fresh temporary folder, writing text files, and a
// minimal MilkShape 3D (.ms3d, version 4) box writer for SubSim's stand-in models.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace bathyray::import_test {

inline std::string DataDir() { return std::string(BATHYRAY_SOURCE_DIR) + "/tests/data/import"; }

// A new empty folder named after the running test.
inline std::filesystem::path FreshDir(const std::string& tag) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("bathyray_import_" + tag + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void WriteFile(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << content;
}

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// An axis-aligned box [-hx, hx] x [-hy, hy] x [-hz, hz] as MilkShape 3D binary (12
// triangles, one group), little-endian as the format is.
inline std::string Ms3dBox(float hx, float hy, float hz) {
  std::string out;
  auto put = [&out](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  auto u8 = [&](uint8_t v) { put(&v, 1); };
  auto u16 = [&](uint16_t v) { put(&v, 2); };
  auto i32 = [&](int32_t v) { put(&v, 4); };
  auto f32 = [&](float v) { put(&v, 4); };
  put("MS3D000000", 10);
  i32(4);
  const float corners[8][3] = {{-hx, -hy, -hz}, {hx, -hy, -hz}, {hx, hy, -hz}, {-hx, hy, -hz},
                               {-hx, -hy, hz},  {hx, -hy, hz},  {hx, hy, hz},  {-hx, hy, hz}};
  u16(8);
  for (const auto& c : corners) {
    u8(0);
    f32(c[0]);
    f32(c[1]);
    f32(c[2]);
    u8(static_cast<uint8_t>(-1));  // bone id -1
    u8(1);
  }
  const uint16_t faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                 {3, 6, 2}, {3, 7, 6}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  u16(12);
  for (const auto& f : faces) {
    u16(0);
    u16(f[0]);
    u16(f[1]);
    u16(f[2]);
    for (int k = 0; k < 9; ++k) f32(0.0f);  // vertex normals
    for (int k = 0; k < 6; ++k) f32(0.0f);  // s, t
    u8(1);  // smoothing group
    u8(0);  // group index
  }
  u16(1);
  u8(0);
  char name[32] = {};
  std::strncpy(name, "box", sizeof(name) - 1);
  put(name, 32);
  u16(12);
  for (uint16_t t = 0; t < 12; ++t) u16(t);
  u8(static_cast<uint8_t>(-1));  // no material
  u16(0);    // materials
  f32(24.0f);  // animation fps
  f32(0.0f);   // current time
  i32(1);      // total frames
  u16(0);    // joints
  return out;
}

}  // namespace bathyray::import_test
