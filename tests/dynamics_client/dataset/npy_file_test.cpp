#include "dynamics_client/dataset/npy_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "proto/message_file.h"
#include "proto/random.h"

namespace bathyray {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "npy_file_test_" + name;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

TEST(NpyFileTest, HeaderMatchesNumpysFormat) {
  const std::string header = NpyFloat32Header(3, 4);
  // Magic, version 1.0, little-endian header length.
  ASSERT_GE(header.size(), 10u);
  EXPECT_EQ(header.substr(0, 6), std::string("\x93NUMPY", 6));
  EXPECT_EQ(header[6], '\x01');
  EXPECT_EQ(header[7], '\x00');
  const size_t header_length = static_cast<unsigned char>(header[8]) |
                               static_cast<size_t>(static_cast<unsigned char>(header[9])) << 8;
  EXPECT_EQ(10 + header_length, header.size());
  // The data starts on a 64-byte boundary; np.save (numpy >= 1.24) puts it at 128 here.
  EXPECT_EQ(header.size() % 64, 0u);
  EXPECT_EQ(header.size(), 128u);
  // The dict text numpy writes (sorted keys, repr of values, trailing ", "), then spaces
  // and one final newline.
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }";
  EXPECT_EQ(header.substr(10, dict.size()), dict);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(header.find_first_not_of(' ', 10 + dict.size()), header.size() - 1);
  for (const auto& [rows, cols] : {std::pair<uint64_t, uint64_t>{0, 0},
                                   {1, 1},
                                   {1000, 4096},
                                   {12345678901ull, 7},
                                   {7, 12345678901ull}}) {
    const std::string h = NpyFloat32Header(rows, cols);
    EXPECT_EQ(h.size() % 64, 0u) << rows << "x" << cols;
    EXPECT_NE(h.find("'shape': (" + std::to_string(rows) + ", " + std::to_string(cols) + "), }"),
              std::string::npos);
  }
}

TEST(NpyFileTest, RoundTripIsBitExact) {
  const uint64_t rows = 37, cols = 53;
  std::vector<float> data(rows * cols);
  SplitMix64 rng(2026);
  for (float& v : data) {
    const uint32_t bits = static_cast<uint32_t>(rng.NextU64());
    std::memcpy(&v, &bits, sizeof(v));  // every bit pattern, NaN payloads and denormals included
  }
  data[0] = -0.0f;
  data[1] = std::numeric_limits<float>::infinity();
  data[2] = std::numeric_limits<float>::denorm_min();
  const std::string path = TempPath("round_trip.npy");
  WriteNpyFloat32(path, data.data(), rows, cols);
  const std::string bytes = ReadFileBytes(path);
  EXPECT_EQ(bytes.size(), NpyFloat32Header(rows, cols).size() + rows * cols * 4);
  // '<f4' little-endian C order: element (r, c) at data offset (r * cols + c) * 4.
  uint32_t first = 0;
  std::memcpy(&first, bytes.data() + 128 + 4 * (1 * cols + 2), 4);
  uint32_t want = 0;
  std::memcpy(&want, &data[1 * cols + 2], 4);
  EXPECT_EQ(first, want);
  const NpyFloat32Array back = ReadNpyFloat32(path);
  EXPECT_EQ(back.rows, rows);
  EXPECT_EQ(back.cols, cols);
  ASSERT_EQ(back.data.size(), data.size());
  EXPECT_EQ(std::memcmp(back.data.data(), data.data(), data.size() * sizeof(float)), 0);

  const std::string empty = TempPath("empty.npy");
  WriteNpyFloat32(empty, nullptr, 0, 5);
  const NpyFloat32Array none = ReadNpyFloat32(empty);
  EXPECT_EQ(none.rows, 0u);
  EXPECT_EQ(none.cols, 5u);
  EXPECT_TRUE(none.data.empty());
}

TEST(NpyFileTest, ReaderAcceptsOtherValidHeaders) {
  // numpy < 1.24 wrote no spare spaces; keys may come in any order; version 2.0 has a
  // 4-byte header length.
  const float values[2] = {1.5f, -2.0f};
  std::string payload(reinterpret_cast<const char*>(values), sizeof(values));
  const auto wrap = [](std::string dict, bool v2) {
    const size_t prefix = v2 ? 12 : 10;
    while ((prefix + dict.size() + 1) % 64 != 0) dict += ' ';
    dict += '\n';
    std::string h("\x93NUMPY", 6);
    h += v2 ? '\x02' : '\x01';
    h += '\x00';
    h += static_cast<char>(dict.size() & 0xff);
    h += static_cast<char>(dict.size() >> 8);
    if (v2) h += std::string(2, '\0');
    return h + dict;
  };
  const std::string a = TempPath("old.npy");
  WriteBytes(a,
             wrap("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 1), }", false) + payload);
  NpyFloat32Array arr = ReadNpyFloat32(a);
  EXPECT_EQ(arr.rows, 2u);
  EXPECT_EQ(arr.cols, 1u);
  EXPECT_EQ(arr.data, (std::vector<float>{1.5f, -2.0f}));
  WriteBytes(a, wrap("{'shape': (1, 2), 'fortran_order': False, 'descr': '<f4'}", true) + payload);
  arr = ReadNpyFloat32(a);
  EXPECT_EQ(arr.rows, 1u);
  EXPECT_EQ(arr.cols, 2u);
}

TEST(NpyFileTest, ReaderIsStrict) {
  const float values[2] = {1.5f, -2.0f};
  const std::string payload(reinterpret_cast<const char*>(values), sizeof(values));
  const std::string good = NpyFloat32Header(1, 2);
  const std::string path = TempPath("bad.npy");
  const auto rejects = [&path](const std::string& bytes) {
    WriteBytes(path, bytes);
    try {
      ReadNpyFloat32(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).find(path) != std::string::npos;
    }
    return false;
  };
  const auto replaced = [&good](const std::string& from, const std::string& to) {
    std::string h = good;
    const size_t at = h.find(from);
    h.replace(at, from.size(), to);
    // Keep the header length: take or give padding spaces before the final '\n'.
    while (h.size() > good.size()) h.erase(h.size() - 2, 1);
    while (h.size() < good.size()) h.insert(h.size() - 1, 1, ' ');
    return h;
  };
  WriteBytes(path, good + payload);
  EXPECT_NO_THROW(ReadNpyFloat32(path));
  EXPECT_TRUE(rejects("PK\x03\x04" + payload));                                  // not npy
  EXPECT_TRUE(rejects(std::string("\x93NUMPX", 6) + good.substr(6) + payload));  // magic
  EXPECT_TRUE(rejects(replaced(std::string("\x01\x00", 2), std::string("\x03\x00", 2)) + payload));
  EXPECT_TRUE(rejects(replaced("'<f4'", "'<f8'") + payload));
  EXPECT_TRUE(rejects(replaced("'<f4'", "'>f4'") + payload));
  EXPECT_TRUE(rejects(replaced("False", "True ") + payload));
  EXPECT_TRUE(rejects(replaced("(1, 2)", "(2,)  ") + payload));
  EXPECT_TRUE(rejects(replaced("(1, 2)", "(1,2,1)") + payload));
  EXPECT_TRUE(rejects(good + payload.substr(0, 7)));  // truncated data
  EXPECT_TRUE(rejects(good + payload + "x"));         // trailing bytes
  EXPECT_TRUE(rejects(good.substr(0, 40)));           // truncated header
  EXPECT_THROW(ReadNpyFloat32(TempPath("missing.npy")), std::runtime_error);
  EXPECT_THROW(WriteNpyFloat32("/nonexistent_dir/a.npy", values, 1, 2), std::runtime_error);
}

}  // namespace
}  // namespace bathyray
