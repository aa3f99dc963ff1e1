#include "proto/ply_header.h"

#include <gtest/gtest.h>

namespace bathyray {
namespace {

TEST(PlyVertexHeaderTest, LinesInOrder) {
  EXPECT_EQ(PlyVertexHeader("ascii", "two points", 2, {{"double", "x"}, {"uchar", "quality"}}),
            "ply\nformat ascii 1.0\ncomment two points\nelement vertex 2\nproperty double x\n"
            "property uchar quality\nend_header\n");
}

TEST(PlyVertexHeaderTest, NoVerticesNoProperties) {
  EXPECT_EQ(PlyVertexHeader("binary_little_endian", "empty", 0, {}),
            "ply\nformat binary_little_endian 1.0\ncomment empty\nelement vertex 0\nend_header\n");
}

}  // namespace
}  // namespace bathyray
