#include "tests/hostile/hostile_inputs.h"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace bathyray::hostile {
namespace {

void AppendBigEndian32(uint32_t value, std::string* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<char>((value >> shift) & 0xff));
}

// Streams input into a zlib stream, output appended to a string as it comes.
class Deflater {
 public:
  explicit Deflater(int level) {
    if (deflateInit(&stream_, level) != Z_OK) throw std::runtime_error("deflateInit failed");
  }
  ~Deflater() { deflateEnd(&stream_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  void Add(std::string_view input) { Run(input, Z_NO_FLUSH); }
  std::string Finish() {
    Run({}, Z_FINISH);
    return std::move(out_);
  }

 private:
  void Run(std::string_view input, int flush) {
    stream_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(input.data()));
    stream_.avail_in = static_cast<uInt>(input.size());
    int result = Z_OK;
    do {
      stream_.next_out = buffer_.data();
      stream_.avail_out = static_cast<uInt>(buffer_.size());
      result = deflate(&stream_, flush);
      if (result == Z_STREAM_ERROR) throw std::runtime_error("deflate failed");
      out_.append(reinterpret_cast<const char*>(buffer_.data()), buffer_.size() - stream_.avail_out);
    } while (stream_.avail_out == 0 || (flush == Z_FINISH && result != Z_STREAM_END));
  }

  z_stream stream_{};
  std::vector<Bytef> buffer_ = std::vector<Bytef>(64 << 10);
  std::string out_;
};

std::string Ihdr16(uint32_t width_px, uint32_t height_px) {
  std::string data;
  AppendBigEndian32(width_px, &data);
  AppendBigEndian32(height_px, &data);
  data += std::string("\x10\x00\x00\x00\x00", 5);  // 16-bit, greyscale, deflate, filter 0, no interlace
  return PngChunk("IHDR", data);
}

constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);

}  // namespace

std::string PngChunk(std::string_view type, std::string_view data) {
  std::string chunk;
  chunk.reserve(12 + data.size());
  AppendBigEndian32(static_cast<uint32_t>(data.size()), &chunk);
  chunk.append(type);
  chunk.append(data);
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, reinterpret_cast<const Bytef*>(chunk.data() + 4), static_cast<uInt>(4 + data.size()));
  AppendBigEndian32(static_cast<uint32_t>(crc), &chunk);
  return chunk;
}

std::string DeflatedZeros(uint64_t zero_bytes, int level) {
  const std::string zeros(1u << 20, '\0');
  Deflater deflater(level);
  for (uint64_t done = 0; done < zero_bytes; done += zeros.size()) {
    deflater.Add(std::string_view(zeros).substr(0, std::min<uint64_t>(zeros.size(), zero_bytes - done)));
  }
  return deflater.Finish();
}

std::string UniformGrey16Png(uint32_t width_px, uint32_t height_px, uint16_t count,
                             std::string_view extra_chunks) {
  // One filter-type byte, then the big-endian counts; the same row every time.
  std::string row(1 + 2 * static_cast<size_t>(width_px), '\0');
  for (size_t c = 0; c < width_px; ++c) {
    row[1 + 2 * c] = static_cast<char>(count >> 8);
    row[2 + 2 * c] = static_cast<char>(count & 0xff);
  }
  Deflater deflater(9);
  for (uint32_t r = 0; r < height_px; ++r) deflater.Add(row);
  std::string png(kPngSignature);
  png += Ihdr16(width_px, height_px);
  png += extra_chunks;
  png += PngChunk("IDAT", deflater.Finish());
  png += PngChunk("IEND", "");
  return png;
}

std::string ClaimedSizePng(uint32_t width_px, uint32_t height_px) {
  Deflater deflater(9);
  deflater.Add(std::string(1 + 2 * 16, '\0'));  // one short row: the claim is never decoded
  std::string png(kPngSignature);
  png += Ihdr16(width_px, height_px);
  png += PngChunk("IDAT", deflater.Finish());
  png += PngChunk("IEND", "");
  return png;
}

std::string ZtxtChunk(std::string_view deflated) {
  std::string data("Comment\0\0", 9);  // keyword, NUL, compression method 0
  data.append(deflated);
  return PngChunk("zTXt", data);
}

std::string IccpChunk(std::string_view deflated) {
  std::string data("bomb\0\0", 6);  // profile name, NUL, compression method 0
  data.append(deflated);
  return PngChunk("iCCP", data);
}

std::string AsciiGrid(int64_t ncols, int64_t nrows, int64_t data_rows, std::string_view trailing) {
  std::string text = "ncols " + std::to_string(ncols) + "\nnrows " + std::to_string(nrows) +
                     "\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n";
  if (data_rows > 0) {
    std::string row;
    row.reserve(4 * static_cast<size_t>(ncols));
    for (int64_t c = 0; c < ncols; ++c) row += c == 0 ? "-30" : " -30";
    row += "\n";
    text.reserve(text.size() + row.size() * static_cast<size_t>(data_rows) + trailing.size());
    for (int64_t r = 0; r < data_rows; ++r) text += row;
  }
  text.append(trailing);
  return text;
}

v1::SceneDescription TerrainScene(const std::string& file_name, std::string content, std::string sidecar) {
  v1::SceneDescription scene;
  scene.set_name("hostile");
  v1::SceneFile* file = scene.mutable_terrain()->mutable_file();
  file->set_name(file_name);
  file->set_content(std::move(content));
  if (!sidecar.empty()) file->set_sidecar_content(std::move(sidecar));
  return scene;
}

}  // namespace bathyray::hostile
