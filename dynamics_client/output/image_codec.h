// The client's image files without OpenCV (issue 18: the dynamics_client binary links
// no OpenCV): PNG on libpng, JPEG on libjpeg(-turbo), float32 TIFF written directly.
//
// PNG and TIFF files are byte-identical to what OpenCV 4.6 (Debian 12) wrote for the same
// pixels and parameters, so outputs did not change when OpenCV left the client
// (tests/dynamics_client/output/image_codec_test.cpp encodes with both and compares):
//   PngCompression{} (no IMWRITE_PNG_COMPRESSION given to imwrite/imencode): the SUB
//     filter on every row, zlib level 1 (Z_BEST_SPEED), strategy Z_RLE;
//   PngCompression{level} (IMWRITE_PNG_COMPRESSION = level, strategy DEFAULT): that
//     zlib level, Z_DEFAULT_STRATEGY and libpng's adaptive filters;
//   WriteFloat32Tiff: OpenCV's uncompressed strips of 8 KiB (libtiff's layout).
// Pixels are in memory order R, G, B(, A); OpenCV's are B, G, R(, A) and it asks libpng to
// swap them (png_set_bgr), so the files agree. 16-bit samples are in host byte order and
// written big-endian, as PNG wants (OpenCV's png_set_swap on little-endian hosts).
// JPEG output does not promise OpenCV's bytes.
// Thread safety: free functions without shared state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace bathyray {

enum class PixelFormat : uint8_t { kGray8, kGray16, kRgb8, kRgba8 };

size_t BytesPerPixel(PixelFormat format);

// Pixels the caller owns: rows top-down, tightly packed (width x BytesPerPixel bytes a
// row); 16-bit samples as uint16_t in host order.
struct ImageView {
  const void* pixels = nullptr;
  uint32_t width = 0;
  uint32_t height = 0;
  PixelFormat format = PixelFormat::kGray8;
};

// zlib_level < 0: OpenCV's default (SUB filter, level 1, Z_RLE); 0..9: that level with
// OpenCV's IMWRITE_PNG_COMPRESSION choices (see above).
struct PngCompression {
  int zlib_level = -1;
};

// The PNG file's bytes. Throws std::invalid_argument for an empty image, null pixels or a
// zlib level above 9; std::runtime_error if libpng fails.
std::vector<uint8_t> EncodePng(const ImageView& image, PngCompression compression = {});
// EncodePng into a file. Throws as EncodePng, std::runtime_error naming path when the file
// cannot be written.
void WritePngFile(const std::string& path, const ImageView& image,
                  PngCompression compression = {});

// One-channel float32 TIFF, little-endian, uncompressed, as OpenCV's imwrite of a CV_32FC1
// image. Throws std::invalid_argument naming path for an empty image or one too large for
// classic TIFF (4 GiB), std::runtime_error naming path when it cannot be written.
void WriteFloat32Tiff(const std::string& path, std::span<const float> values, uint32_t width,
                      uint32_t height);

struct Rgb8Image {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgb;  // height rows of width x 3 bytes, top-down
};

// A PNG or JPEG (told apart by their signatures) as RGB8, as OpenCV's IMREAD_COLOR gives
// it (without EXIF rotation): grey expanded, palettes applied, alpha dropped, 16-bit
// samples cut to their high byte. The size is checked against max_pixels from the header,
// before any pixel buffer is allocated. Throws std::invalid_argument for another format,
// corrupt data or more than max_pixels pixels (the message says which).
Rgb8Image DecodeToRgb8(std::span<const uint8_t> bytes, uint64_t max_pixels);

// Baseline JPEG (libjpeg defaults: 4:2:0, Huffman tables not optimised) at quality 1..100.
// Throws std::invalid_argument for a bad quality or an image whose buffer does not match
// its size, std::runtime_error if libjpeg fails.
std::vector<uint8_t> EncodeJpeg(const Rgb8Image& image, int quality);

// Shrinks by area averaging (OpenCV's INTER_AREA when shrinking): each output pixel is
// the mean of the source rectangle it covers, source pixels weighted by the fraction
// covered, rounded half to even. Throws std::invalid_argument unless 1 <= width <=
// image.width and 1 <= height <= image.height.
Rgb8Image DownscaleArea(const Rgb8Image& image, uint32_t width, uint32_t height);

// OpenCV's saturate_cast<uint8_t>(double): rounded half to even to an int (values that
// round outside int, and NaN, become INT_MIN, as x86's cvtsd2si gives), then clamped to
// 0..255.
uint8_t SaturateToU8(double value);

}  // namespace bathyray
