// libFuzzer target: PNG heightmaps through LoadTerrainMesh (the entry point BuildScene
// uses) with a fixed, valid sidecar. The loader must throw SceneError naming the PNG or
// its sidecar, or return a mesh that meets the TriangleMesh contract (fuzz_support.h).
//
// Every complete chunk's CRC-32 is recomputed before decoding: otherwise libpng rejects
// almost every mutation at its first CRC check and the decoder behind it is never reached.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "render_server/scene/scene_error.h"
#include "render_server/scene/terrain_loader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

constexpr std::string_view kSidecar =
    "cell_size_m: 2\nelevation_scale_m: -0.01\nelevation_offset_m: -10\nnodata_value: 0\n";

uint32_t Crc32(std::string_view bytes) {
  static const std::array<uint32_t, 256> kTable = [] {
    std::array<uint32_t, 256> table{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[n] = c;
    }
    return table;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (const char b : bytes) crc = kTable[(crc ^ static_cast<unsigned char>(b)) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

uint32_t ReadBigEndian32(const std::string& bytes, std::size_t offset) {
  uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(bytes[offset + i]);
  return value;
}

// Chunks after the 8-byte signature: length (4), type (4), data (length), CRC (4) over
// type and data.
void FixChunkCrcs(std::string* png) {
  std::size_t offset = 8;
  while (offset + 12 <= png->size()) {
    const uint32_t length = ReadBigEndian32(*png, offset);
    if (length > png->size() - offset - 12) break;
    const uint32_t crc = Crc32(std::string_view(*png).substr(offset + 4, 4 + length));
    for (std::size_t i = 0; i < 4; ++i) {
      (*png)[offset + 8 + length + i] = static_cast<char>((crc >> (24 - 8 * i)) & 0xFF);
    }
    offset += 12 + length;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string png(reinterpret_cast<const char*>(data), size);
  FixChunkCrcs(&png);
  constexpr std::string_view kFileName = "fuzz.png";
  bathyray::fuzz::RunGuarded<bathyray::SceneError>(kFileName, [&] {
    bathyray::fuzz::CheckMesh(bathyray::LoadTerrainMesh(kFileName, png, kSidecar, bathyray::GridPlacement{}),
                              kFileName);
  });
  return 0;
}
