// Scenes for render_server tests, written in memory so each test states its truth.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>

#include "bathyray/v1/scene.pb.h"
#include "proto/proto_conversions.h"

namespace bathyray::testing {

// A PNG of signature, IHDR (greyscale, bit_depth) and IEND only: it declares a size but
// cannot be decoded (no IDAT; CRCs zero), so a refusal that names its size proves that
// nothing tried to decode it first.
inline std::string HeaderOnlyPng(uint32_t width, uint32_t height, int bit_depth = 16) {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  const auto be32 = [&png](uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) png.push_back(static_cast<char>((v >> shift) & 0xff));
  };
  be32(13);
  png += "IHDR";
  be32(width);
  be32(height);
  png.push_back(static_cast<char>(bit_depth));
  png.append(4, '\0');  // greyscale, deflate, adaptive filtering, no interlace
  be32(0);
  be32(0);
  png += "IEND";
  be32(0);
  return png;
}

// An ESRI ASCII grid of a flat seabed `depth_m` deep: cells of `cell_m`, grid
// coordinates (cell centres) from 0 to (cells - 1) * cell_m north and east.
inline std::string FlatSeabedAsc(double depth_m, int cells = 101, double cell_m = 4.0) {
  std::ostringstream os;
  os << "ncols " << cells << "\nnrows " << cells << "\nxllcenter 0\nyllcenter 0\ncellsize "
     << cell_m << "\nNODATA_value -9999\n";
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells; ++c) os << (c ? " " : "") << -depth_m;
    os << "\n";
  }
  return os.str();
}

// A plane seabed as an ESRI ASCII grid: depth(n, e) = depth_m + dz_dn * n + dz_de * e
// (NED z, metres) over cell centres 0 .. (cells - 1) * cell_m.
inline std::string PlaneSeabedAsc(double depth_m, double dz_dn, double dz_de, int cells = 101,
                                  double cell_m = 4.0) {
  std::ostringstream os;
  os.precision(10);
  os << "ncols " << cells << "\nnrows " << cells << "\nxllcenter 0\nyllcenter 0\ncellsize "
     << cell_m << "\n";
  for (int r = 0; r < cells; ++r) {
    const double north = (cells - 1 - r) * cell_m;
    for (int c = 0; c < cells; ++c) {
      os << (c ? " " : "") << -(depth_m + dz_dn * north + dz_de * c * cell_m);
    }
    os << "\n";
  }
  return os.str();
}

// An axis-aligned box of size (sx, sy, sz) m as OFF text; its mesh frame origin is the
// centre of its base and the box extends to z = -sz (up in NED). Faces wind outwards.
inline std::string BoxOff(double sx, double sy, double sz) {
  std::ostringstream os;
  os << "OFF\n8 6 0\n";
  const double hx = sx / 2, hy = sy / 2;
  for (int i = 0; i < 8; ++i) {
    os << ((i & 1) ? hx : -hx) << " " << ((i & 2) ? hy : -hy) << " " << ((i & 4) ? -sz : 0.0)
       << "\n";
  }
  os << "4 1 3 2 0\n4 6 7 5 4\n4 4 5 1 0\n4 3 7 6 2\n4 2 6 4 0\n4 5 7 3 1\n";
  return os.str();
}

// A vertical cylindrical wall of radius_m, `segments` flat panels, from z = 0 up to
// z = -height_m (its mesh frame origin at the centre of its base).
inline std::string CylinderWallOff(double radius_m, double height_m, int segments) {
  std::ostringstream os;
  os.precision(12);
  os << "OFF\n" << 2 * segments << " " << segments << " 0\n";
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    os << radius_m * std::cos(a) << " " << radius_m * std::sin(a) << " 0\n";
    os << radius_m * std::cos(a) << " " << radius_m * std::sin(a) << " " << -height_m << "\n";
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    os << "4 " << 2 * i << " " << 2 * j << " " << 2 * j + 1 << " " << 2 * i + 1 << "\n";
  }
  return os.str();
}

inline v1::SceneDescription FlatScene(double depth_m) {
  v1::SceneDescription scene;
  scene.set_name("flat");
  scene.mutable_terrain()->mutable_file()->set_name("flat.asc");
  scene.mutable_terrain()->mutable_file()->set_content(FlatSeabedAsc(depth_m));
  return scene;
}

inline v1::SceneDescription PlaneScene(double depth_m, double dz_dn, double dz_de) {
  v1::SceneDescription scene;
  scene.set_name("plane");
  scene.mutable_terrain()->mutable_file()->set_name("plane.asc");
  scene.mutable_terrain()->mutable_file()->set_content(PlaneSeabedAsc(depth_m, dz_dn, dz_de));
  return scene;
}

// The flat scene with a box of (sx, sy, sz) standing on the seabed at (north, east).
inline v1::SceneDescription FlatSceneWithBox(double depth_m, double north_m, double east_m,
                                             double sx, double sy, double sz) {
  v1::SceneDescription scene = FlatScene(depth_m);
  v1::SceneObject* box = scene.add_objects();
  box->set_id(1);
  box->set_name("box");
  box->mutable_mesh()->set_name("box.off");
  box->mutable_mesh()->set_content(BoxOff(sx, sy, sz));
  *box->mutable_pose_ned() = MakePoseProto({north_m, east_m, depth_m}, RollPitchYaw{});
  return scene;
}

}  // namespace bathyray::testing
