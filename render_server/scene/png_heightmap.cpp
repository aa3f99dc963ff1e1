#include "render_server/scene/png_heightmap.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "render_server/scene/scene_error.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

enum SidecarKey { kCellSize, kScale, kOffset, kNorthOfRow0, kEastOfCol0, kNodata, kNumKeys };
constexpr std::array<const char*, kNumKeys> kKeyNames = {"cell_size_m",     "elevation_scale_m", "elevation_offset_m",
                                                         "north_of_row0_m", "east_of_col0_m",    "nodata_value"};

struct Sidecar {
  double cell_size_m = 0.0;
  double elevation_scale_m = 0.0;
  double elevation_offset_m = 0.0;
  double north_of_row0_m = 0.0;
  double east_of_col0_m = 0.0;
  std::optional<int64_t> nodata_count;
  int nodata_line = 0;
};

// yaml-cpp's messages quote the offending character raw; an error message must stay
// UTF-8 (it travels in proto3 string fields), so anything but printable ASCII becomes '?'.
std::string PrintableAscii(std::string text) {
  for (char& c : text) {
    if (!(c >= 0x20 && c < 0x7f)) c = '?';
  }
  return text;
}

// 1-based line of a YAML node, 0 when yaml-cpp has none (e.g. a missing node).
int LineOf(const YAML::Mark& mark) { return mark.line >= 0 ? mark.line + 1 : 0; }

std::string ScalarOf(const YAML::Node& value, const char* key, std::string_view sidecar_name) {
  if (!value.IsScalar()) {
    throw SceneError(sidecar_name, LineOf(value.Mark()), std::string("sidecar key '") + key + "' needs a number");
  }
  return value.Scalar();
}

double FiniteValue(const YAML::Node& value, const char* key, std::string_view sidecar_name) {
  const std::string text = ScalarOf(value, key, sidecar_name);
  const std::optional<double> number = ParseDouble(text);
  if (!number || !std::isfinite(*number)) {
    throw SceneError(sidecar_name, LineOf(value.Mark()),
                     std::string("sidecar key '") + key + "' must be a finite number, got " + Quoted(text));
  }
  return *number;
}

Sidecar ParseSidecar(std::string_view yaml, std::string_view sidecar_name) {
  // Six keys fit in a few hundred bytes; a bigger sidecar is not one (yaml-cpp would hold
  // a node per scalar of it).
  if (yaml.size() > kMaxSidecarBytes) {
    throw SceneError(sidecar_name, "sidecar of " + std::to_string(yaml.size()) + " bytes; at most " +
                                       std::to_string(kMaxSidecarBytes) + " bytes are accepted");
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw SceneError(sidecar_name, LineOf(e.mark), "YAML does not parse: " + PrintableAscii(e.msg));
  }
  if (root.IsNull()) {
    throw SceneError(sidecar_name, "empty sidecar: it needs at least cell_size_m and elevation_scale_m");
  }
  if (!root.IsMap()) throw SceneError(sidecar_name, LineOf(root.Mark()), "sidecar must be a YAML mapping of keys");

  std::array<YAML::Node, kNumKeys> values;
  std::array<int, kNumKeys> key_lines{};
  for (const auto& entry : root) {
    const int line = LineOf(entry.first.Mark());
    if (!entry.first.IsScalar()) throw SceneError(sidecar_name, line, "sidecar keys must be plain names");
    const std::string& name = entry.first.Scalar();
    int key = 0;
    while (key < kNumKeys && name != kKeyNames[key]) ++key;
    if (key == kNumKeys) {
      throw SceneError(sidecar_name, line,
                       "unknown sidecar key " + Quoted(name) +
                           " (expected cell_size_m, elevation_scale_m, elevation_offset_m, north_of_row0_m, "
                           "east_of_col0_m, nodata_value)");
    }
    if (key_lines[key] != 0) {
      throw SceneError(sidecar_name, line,
                       "duplicate sidecar key " + Quoted(name) + " (first on line " + std::to_string(key_lines[key]) +
                           ")");
    }
    key_lines[key] = line > 0 ? line : -1;
    values[key] = entry.second;
  }
  for (SidecarKey required : {kCellSize, kScale}) {
    if (key_lines[required] == 0) {
      throw SceneError(sidecar_name, std::string("missing required sidecar key '") + kKeyNames[required] + "'");
    }
  }

  Sidecar sidecar;
  sidecar.cell_size_m = FiniteValue(values[kCellSize], kKeyNames[kCellSize], sidecar_name);
  if (sidecar.cell_size_m <= 0.0) {
    throw SceneError(sidecar_name, LineOf(values[kCellSize].Mark()),
                     "sidecar key 'cell_size_m' must be > 0, got " + FormatNumber(sidecar.cell_size_m));
  }
  sidecar.elevation_scale_m = FiniteValue(values[kScale], kKeyNames[kScale], sidecar_name);
  if (sidecar.elevation_scale_m == 0.0) {
    throw SceneError(sidecar_name, LineOf(values[kScale].Mark()),
                     "sidecar key 'elevation_scale_m' must not be 0 (every count would be the same elevation)");
  }
  if (key_lines[kOffset] != 0) sidecar.elevation_offset_m = FiniteValue(values[kOffset], kKeyNames[kOffset], sidecar_name);
  if (key_lines[kNorthOfRow0] != 0) {
    sidecar.north_of_row0_m = FiniteValue(values[kNorthOfRow0], kKeyNames[kNorthOfRow0], sidecar_name);
  }
  if (key_lines[kEastOfCol0] != 0) {
    sidecar.east_of_col0_m = FiniteValue(values[kEastOfCol0], kKeyNames[kEastOfCol0], sidecar_name);
  }
  if (key_lines[kNodata] != 0) {
    const std::string text = ScalarOf(values[kNodata], kKeyNames[kNodata], sidecar_name);
    sidecar.nodata_count = ParseInteger(text);
    sidecar.nodata_line = LineOf(values[kNodata].Mark());
    if (!sidecar.nodata_count || *sidecar.nodata_count < 0 || *sidecar.nodata_count > 65535) {
      throw SceneError(sidecar_name, sidecar.nodata_line,
                       "sidecar key 'nodata_value' must be an integer count in [0, 65535], got " + Quoted(text));
    }
  }
  return sidecar;
}

uint32_t ReadBigEndian32(std::string_view bytes, std::size_t offset) {
  uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(bytes[offset + i]);
  return value;
}

// Checks what the PNG header (signature + IHDR, the first 26 bytes) promises before
// decoding, so a colour image or a huge one is refused without decoding it. Returns the
// image's chunks that decoding needs (signature, IHDR, IDAT, IEND): ancillary chunks are
// dropped, so a compressed text or ICC profile chunk (zTXt, iTXt, iCCP: a decompression
// bomb for libpng) never reaches the decoder.
std::string CriticalPngChunks(std::string_view png_bytes, std::string_view file_name) {
  constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  if (png_bytes.substr(0, kSignature.size()) != kSignature) {
    throw SceneError(file_name, "not a PNG file (the PNG signature is missing)");
  }
  if (png_bytes.size() < 26 || png_bytes.substr(12, 4) != "IHDR") {
    throw SceneError(file_name, "PNG file is truncated or has no IHDR header chunk");
  }
  const uint32_t width = ReadBigEndian32(png_bytes, 16);
  const uint32_t height = ReadBigEndian32(png_bytes, 20);
  const int bit_depth = static_cast<unsigned char>(png_bytes[24]);
  const int colour_type = static_cast<unsigned char>(png_bytes[25]);
  if (colour_type != 0) {
    const char* kind = colour_type == 2   ? "RGB"
                       : colour_type == 3 ? "palette"
                       : colour_type == 4 ? "grey + alpha"
                       : colour_type == 6 ? "RGBA"
                                          : "unknown";
    throw SceneError(file_name, std::string("colour PNG (colour type ") + std::to_string(colour_type) + ", " + kind +
                                    "); a heightmap must be a single-channel greyscale PNG");
  }
  if (bit_depth != 8 && bit_depth != 16) {
    throw SceneError(file_name, "PNG bit depth " + std::to_string(bit_depth) + "; a heightmap must be 8- or 16-bit");
  }
  if (width == 0 || height == 0 || static_cast<uint64_t>(width) * height > static_cast<uint64_t>(kMaxGridCells)) {
    throw SceneError(file_name, "PNG of " + std::to_string(width) + " x " + std::to_string(height) +
                                    " pixels; a heightmap must have 1 to " + std::to_string(kMaxGridCells) +
                                    " pixels");
  }
  // Every chunk (length, type, data, CRC) must fit in the file: libpng sizes its buffer from
  // a chunk's declared length before reading it, so a 94-byte file declaring a 2 GB zTXt
  // chunk made it allocate and clear 2 GB (found by fuzzing).
  std::string critical;
  critical.reserve(png_bytes.size());
  critical.append(kSignature);
  std::size_t offset = kSignature.size();
  while (offset < png_bytes.size()) {
    const std::size_t left = png_bytes.size() - offset;
    if (left < 12) {
      throw SceneError(file_name, "PNG does not decode: the chunk at byte " + std::to_string(offset) +
                                      " is cut off (truncated?)");
    }
    const uint32_t length = ReadBigEndian32(png_bytes, offset);
    if (length > left - 12) {
      throw SceneError(file_name, "PNG does not decode: the " + Quoted(png_bytes.substr(offset + 4, 4)) +
                                      " chunk at byte " + std::to_string(offset) + " declares " +
                                      std::to_string(length) + " bytes but only " + std::to_string(left - 12) +
                                      " follow (truncated?)");
    }
    const std::string_view type = png_bytes.substr(offset + 4, 4);
    // Upper-case first letter: a critical chunk (IHDR, PLTE, IDAT, IEND).
    if (type[0] >= 'A' && type[0] <= 'Z') critical.append(png_bytes.substr(offset, 12 + length));
    offset += 12 + length;
    if (type == "IEND") break;
  }
  return critical;
}

template <typename Count>
void ConvertCounts(const cv::Mat& image, const Sidecar& sidecar, std::vector<float>* elevation_m) {
  for (int r = 0; r < image.rows; ++r) {
    const Count* counts = image.ptr<Count>(r);
    for (int c = 0; c < image.cols; ++c) {
      const bool no_data = sidecar.nodata_count && counts[c] == *sidecar.nodata_count;
      elevation_m->push_back(no_data ? std::numeric_limits<float>::quiet_NaN()
                                     : static_cast<float>(sidecar.elevation_offset_m +
                                                          sidecar.elevation_scale_m * counts[c]));
    }
  }
}

}  // namespace

std::string SidecarFileName(std::string_view png_file_name) { return std::string(png_file_name) + ".yaml"; }

std::optional<GridSize> PeekPngHeightmapSize(std::string_view png_bytes) {
  if (png_bytes.size() < 26 || png_bytes.substr(12, 4) != "IHDR") return std::nullopt;
  return GridSize{ReadBigEndian32(png_bytes, 20), ReadBigEndian32(png_bytes, 16)};
}

ElevationGrid ParsePngHeightmap(std::string_view png_bytes, std::string_view sidecar_yaml,
                                std::string_view file_name) {
  const std::string sidecar_name = SidecarFileName(file_name);
  const Sidecar sidecar = ParseSidecar(sidecar_yaml, sidecar_name);
  if (png_bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw SceneError(file_name, "PNG file of " + std::to_string(png_bytes.size()) + " bytes is too large");
  }
  std::string critical = CriticalPngChunks(png_bytes, file_name);

  cv::Mat image;
  try {
    // imdecode only reads the buffer.
    const cv::Mat encoded(1, static_cast<int>(critical.size()), CV_8UC1, critical.data());
    image = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw SceneError(file_name, std::string("PNG does not decode: ") + e.what());
  }
  critical = std::string();
  if (image.empty()) throw SceneError(file_name, "PNG does not decode (corrupt or truncated image data)");
  if (image.channels() != 1) {
    throw SceneError(file_name, "PNG decodes to " + std::to_string(image.channels()) +
                                    " channels; a heightmap must be a single-channel greyscale PNG");
  }
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    throw SceneError(file_name, "PNG decodes to an unsupported pixel type; a heightmap must be 8- or 16-bit");
  }
  const int64_t max_count = image.depth() == CV_8U ? 255 : 65535;
  if (sidecar.nodata_count && *sidecar.nodata_count > max_count) {
    throw SceneError(sidecar_name, sidecar.nodata_line,
                     "nodata_value " + std::to_string(*sidecar.nodata_count) +
                                       " is above the largest count of this " +
                                       (image.depth() == CV_8U ? "8" : "16") + "-bit image (" +
                                       std::to_string(max_count) + ")");
  }

  ElevationGrid grid;
  grid.rows = image.rows;
  grid.cols = image.cols;
  grid.cell_size_m = sidecar.cell_size_m;
  grid.north_of_row0_m = sidecar.north_of_row0_m;
  grid.east_of_col0_m = sidecar.east_of_col0_m;
  grid.elevation_m.reserve(static_cast<std::size_t>(image.rows) * image.cols);
  if (image.depth() == CV_8U) {
    ConvertCounts<uint8_t>(image, sidecar, &grid.elevation_m);
  } else {
    ConvertCounts<uint16_t>(image, sidecar, &grid.elevation_m);
  }
  return grid;
}

}  // namespace bathyray
