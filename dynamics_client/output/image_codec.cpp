#include "dynamics_client/output/image_codec.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace bathyray {
namespace {

// libpng and libjpeg report errors with longjmp. The functions that call setjmp keep
// only trivially destructible locals, and every buffer they fill is allocated by their
// caller, so a longjmp skips no destructor.

struct CodecError {
  char message[JMSG_LENGTH_MAX > 200 ? JMSG_LENGTH_MAX : 200] = {};
};

void CopyMessage(CodecError* error, const char* message) {
  std::snprintf(error->message, sizeof error->message, "%s", message);
}

[[noreturn]] void OnPngError(png_structp png, png_const_charp message) {
  CopyMessage(static_cast<CodecError*>(png_get_error_ptr(png)), message);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp /*png*/, png_const_charp /*message*/) {}

// Collects the encoded bytes; an allocation failure is remembered, not thrown through
// libpng's C frames.
struct PngSink {
  std::vector<uint8_t>* out = nullptr;
  bool out_of_memory = false;
};

void WritePngBytes(png_structp png, png_bytep data, size_t size) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  if (sink->out_of_memory) return;
  try {
    sink->out->insert(sink->out->end(), data, data + size);
  } catch (...) {
    sink->out_of_memory = true;
  }
}

void FlushPng(png_structp /*png*/) {}

bool EncodePngRows(png_structp png, png_infop info, const ImageView& image,
                   PngCompression compression, png_bytepp rows, PngSink* sink) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, sink, WritePngBytes, FlushPng);
  // OpenCV 4.6's PngEncoder::write, call for call.
  if (compression.zlib_level >= 0) {
    png_set_compression_level(png, compression.zlib_level);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  } else {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, Z_BEST_SPEED);
    png_set_compression_strategy(png, Z_RLE);
  }
  int color_type = PNG_COLOR_TYPE_GRAY;
  if (image.format == PixelFormat::kRgb8) color_type = PNG_COLOR_TYPE_RGB;
  if (image.format == PixelFormat::kRgba8) color_type = PNG_COLOR_TYPE_RGBA;
  const bool sixteen = image.format == PixelFormat::kGray16;
  png_set_IHDR(png, info, image.width, image.height, sixteen ? 16 : 8, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (sixteen && std::endian::native == std::endian::little) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

void CheckView(const ImageView& image, const char* what) {
  if (image.pixels == nullptr || image.width == 0 || image.height == 0) {
    throw std::invalid_argument(std::string(what) + ": the image is empty (" +
                                std::to_string(image.width) + " x " +
                                std::to_string(image.height) + ")");
  }
}

void WriteFile(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

// --- PNG decoding: header first (size checked), then the rows into the caller's buffer.

struct PngSource {
  const uint8_t* data = nullptr;
  size_t size = 0;
  size_t pos = 0;
};

void ReadPngBytes(png_structp png, png_bytep out, size_t size) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (size > source->size - source->pos) png_error(png, "the PNG data end early");
  std::memcpy(out, source->data + source->pos, size);
  source->pos += size;
}

struct PngHeader {
  png_uint_32 width = 0, height = 0;
};

bool ReadPngHeader(png_structp png, png_infop info, PngSource* source, PngHeader* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, source, ReadPngBytes);
  png_read_info(png, info);
  int bit_depth = 0, color_type = 0;
  png_get_IHDR(png, info, &header->width, &header->height, &bit_depth, &color_type, nullptr,
               nullptr, nullptr);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (bit_depth == 16) png_set_strip_16(png);
  if ((color_type & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  if (color_type == PNG_COLOR_TYPE_GRAY || color_type == PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_set_gray_to_rgb(png);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<size_t>(header->width) * 3) {
    png_error(png, "the PNG does not read as 8-bit RGB");
  }
  return true;
}

bool ReadPngRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

void CheckPixels(uint64_t width, uint64_t height, uint64_t max_pixels, const char* format) {
  if (width == 0 || height == 0 || width * height > max_pixels) {
    throw std::invalid_argument(std::string(format) + " of " + std::to_string(width) + " x " +
                                std::to_string(height) + " pixels: more than the " +
                                std::to_string(max_pixels) + " allowed, or none");
  }
}

Rgb8Image DecodePng(std::span<const uint8_t> bytes, uint64_t max_pixels) {
  CodecError error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, OnPngError, OnPngWarning);
  if (png == nullptr) throw std::runtime_error("PNG: libpng cannot start");
  png_infop info = png_create_info_struct(png);
  PngSource source{bytes.data(), bytes.size(), 0};
  PngHeader header;
  if (info == nullptr || !ReadPngHeader(png, info, &source, &header)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::invalid_argument(std::string("PNG: ") + error.message);
  }
  Rgb8Image image;
  std::vector<png_bytep> rows;
  try {
    CheckPixels(header.width, header.height, max_pixels, "PNG");
    image.width = header.width;
    image.height = header.height;
    image.rgb.resize(static_cast<size_t>(image.width) * image.height * 3);
    rows.resize(image.height);
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  for (uint32_t y = 0; y < image.height; ++y) {
    rows[y] = image.rgb.data() + static_cast<size_t>(y) * image.width * 3;
  }
  const bool ok = ReadPngRows(png, info, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw std::invalid_argument(std::string("PNG: ") + error.message);
  return image;
}

// --- JPEG.

struct JpegError {
  jpeg_error_mgr manager;  // first: libjpeg passes a pointer to it
  std::jmp_buf jump;
  CodecError error;
};

[[noreturn]] void OnJpegError(j_common_ptr cinfo) {
  auto* error = reinterpret_cast<JpegError*>(cinfo->err);
  char message[JMSG_LENGTH_MAX];
  (*cinfo->err->format_message)(cinfo, message);
  CopyMessage(&error->error, message);
  std::longjmp(error->jump, 1);
}

void SilenceJpeg(j_common_ptr /*cinfo*/) {}

void InitJpegError(JpegError* error) {
  jpeg_std_error(&error->manager);
  error->manager.error_exit = OnJpegError;
  error->manager.output_message = SilenceJpeg;
}

bool ReadJpegHeader(jpeg_decompress_struct* cinfo, JpegError* error,
                    std::span<const uint8_t> bytes) {
  if (setjmp(error->jump)) return false;
  jpeg_create_decompress(cinfo);
  jpeg_mem_src(cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(cinfo, TRUE);
  cinfo->out_color_space = JCS_RGB;
  return true;
}

bool ReadJpegRows(jpeg_decompress_struct* cinfo, JpegError* error, uint8_t* rgb) {
  if (setjmp(error->jump)) return false;
  jpeg_start_decompress(cinfo);
  if (cinfo->output_components != 3) {
    CopyMessage(&error->error, "the JPEG does not read as RGB");
    return false;
  }
  const size_t stride = static_cast<size_t>(cinfo->output_width) * 3;
  while (cinfo->output_scanline < cinfo->output_height) {
    JSAMPROW row = rgb + static_cast<size_t>(cinfo->output_scanline) * stride;
    jpeg_read_scanlines(cinfo, &row, 1);
  }
  jpeg_finish_decompress(cinfo);
  return true;
}

Rgb8Image DecodeJpeg(std::span<const uint8_t> bytes, uint64_t max_pixels) {
  jpeg_decompress_struct cinfo;
  JpegError error;
  cinfo.err = &error.manager;
  InitJpegError(&error);
  if (!ReadJpegHeader(&cinfo, &error, bytes)) {
    jpeg_destroy_decompress(&cinfo);
    throw std::invalid_argument(std::string("JPEG: ") + error.error.message);
  }
  Rgb8Image image;
  try {
    CheckPixels(cinfo.image_width, cinfo.image_height, max_pixels, "JPEG");
    image.width = cinfo.image_width;
    image.height = cinfo.image_height;
    image.rgb.resize(static_cast<size_t>(image.width) * image.height * 3);
  } catch (...) {
    jpeg_destroy_decompress(&cinfo);
    throw;
  }
  const bool ok = ReadJpegRows(&cinfo, &error, image.rgb.data());
  jpeg_destroy_decompress(&cinfo);
  if (!ok) throw std::invalid_argument(std::string("JPEG: ") + error.error.message);
  return image;
}

bool EncodeJpegRows(jpeg_compress_struct* cinfo, JpegError* error, const Rgb8Image& image,
                    int quality, unsigned char** out, unsigned long* out_size) {
  if (setjmp(error->jump)) return false;
  jpeg_create_compress(cinfo);
  jpeg_mem_dest(cinfo, out, out_size);
  cinfo->image_width = image.width;
  cinfo->image_height = image.height;
  cinfo->input_components = 3;
  cinfo->in_color_space = JCS_RGB;
  jpeg_set_defaults(cinfo);
  jpeg_set_quality(cinfo, quality, TRUE);
  jpeg_start_compress(cinfo, TRUE);
  const size_t stride = static_cast<size_t>(image.width) * 3;
  while (cinfo->next_scanline < cinfo->image_height) {
    // libjpeg reads the row only; its API is not const.
    JSAMPROW row = const_cast<uint8_t*>(image.rgb.data()) +
                   static_cast<size_t>(cinfo->next_scanline) * stride;
    jpeg_write_scanlines(cinfo, &row, 1);
  }
  jpeg_finish_compress(cinfo);
  return true;
}

void CheckRgb8(const Rgb8Image& image, const char* what) {
  if (image.width == 0 || image.height == 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument(std::string(what) + ": an RGB8 image of " +
                                std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " holds " +
                                std::to_string(image.rgb.size()) + " bytes");
  }
}

// --- Area averaging: which source pixels (and what fraction of each) make one output
// pixel along one axis.
struct AreaTap {
  uint32_t dst = 0;
  uint32_t src = 0;
  double weight = 0.0;  // fraction of the output pixel's area
};

std::vector<AreaTap> AreaTaps(uint32_t src_n, uint32_t dst_n) {
  std::vector<AreaTap> taps;
  const double scale = static_cast<double>(src_n) / dst_n;
  for (uint32_t d = 0; d < dst_n; ++d) {
    const double f0 = d * scale;
    const double f1 = std::min(static_cast<double>(src_n), (d + 1) * scale);
    const auto s0 = static_cast<uint32_t>(std::floor(f0));
    const auto s1 = std::min(src_n, static_cast<uint32_t>(std::ceil(f1)));
    for (uint32_t s = s0; s < s1; ++s) {
      const double covered = std::min(s + 1.0, f1) - std::max(static_cast<double>(s), f0);
      if (covered > 1e-12) taps.push_back({d, s, covered / (f1 - f0)});
    }
  }
  return taps;
}

}  // namespace

size_t BytesPerPixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGray8:
      return 1;
    case PixelFormat::kGray16:
      return 2;
    case PixelFormat::kRgb8:
      return 3;
    case PixelFormat::kRgba8:
      return 4;
  }
  return 1;
}

std::vector<uint8_t> EncodePng(const ImageView& image, PngCompression compression) {
  CheckView(image, "PNG");
  if (compression.zlib_level > 9) {
    throw std::invalid_argument("PNG: zlib level " + std::to_string(compression.zlib_level) +
                                " (0..9, or < 0 for the default)");
  }
  const size_t stride = static_cast<size_t>(image.width) * BytesPerPixel(image.format);
  std::vector<png_bytep> rows(image.height);
  // libpng copies each row before it transforms it; the pixels are only read.
  auto* pixels = const_cast<uint8_t*>(static_cast<const uint8_t*>(image.pixels));
  for (uint32_t y = 0; y < image.height; ++y) rows[y] = pixels + y * stride;
  std::vector<uint8_t> out;
  PngSink sink{&out, false};
  CodecError error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, OnPngError, OnPngWarning);
  if (png == nullptr) throw std::runtime_error("PNG: libpng cannot start");
  png_infop info = png_create_info_struct(png);
  const bool ok = info != nullptr && EncodePngRows(png, info, image, compression, rows.data(), &sink);
  png_destroy_write_struct(&png, &info);
  if (!ok) throw std::runtime_error(std::string("PNG: ") + error.message);
  if (sink.out_of_memory) throw std::bad_alloc();
  return out;
}

void WritePngFile(const std::string& path, const ImageView& image, PngCompression compression) {
  std::vector<uint8_t> png;
  try {
    png = EncodePng(image, compression);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  WriteFile(path, png.data(), png.size());
}

void WriteFloat32Tiff(const std::string& path, std::span<const float> values, uint32_t width,
                      uint32_t height) {
  const uint64_t row_bytes = uint64_t{width} * 4;
  const uint64_t data_bytes = row_bytes * height;
  if (width == 0 || height == 0 || values.size() != uint64_t{width} * height) {
    throw std::invalid_argument(path + ": a float32 TIFF of " + std::to_string(width) + " x " +
                                std::to_string(height) + " from " +
                                std::to_string(values.size()) + " values");
  }
  // OpenCV: rows per strip = 8 KiB / row size, at least 1, at most the height.
  const uint64_t rows_per_strip = std::clamp<uint64_t>(8192 / row_bytes, 1, height);
  const uint64_t strips = (height + rows_per_strip - 1) / rows_per_strip;
  const uint64_t strip_bytes = rows_per_strip * row_bytes;
  constexpr uint64_t kEntries = 11;
  const uint64_t ifd_bytes = 2 + 12 * kEntries + 4;
  // libtiff writes a strip's byte count as SHORT when there are several strips and the
  // strip size fits 16 bits, else as LONG; offsets are LONG; arrays of more than 4 bytes
  // follow the directory, the counts first.
  const bool short_counts = strips > 1 && strip_bytes <= 0xFFFF;
  const uint64_t counts_bytes = strips * (short_counts ? 2 : 4);
  const uint64_t offsets_bytes = strips * 4;
  const uint64_t ifd_offset = 8 + data_bytes;  // a multiple of 4: no padding
  const uint64_t counts_offset = ifd_offset + ifd_bytes;
  const uint64_t offsets_offset = counts_offset + (counts_bytes > 4 ? counts_bytes : 0);
  const uint64_t file_bytes = offsets_offset + (offsets_bytes > 4 ? offsets_bytes : 0);
  if (file_bytes > 0xFFFFFFFFull) {
    throw std::invalid_argument(path + ": " + std::to_string(width) + " x " +
                                std::to_string(height) +
                                " float32 pixels do not fit a classic TIFF (4 GiB)");
  }
  static_assert(std::endian::native == std::endian::little,
                "the TIFF writer writes its little-endian memory as it is");
  std::vector<uint8_t> tail;
  const auto put16 = [&tail](uint64_t v) {
    tail.push_back(static_cast<uint8_t>(v));
    tail.push_back(static_cast<uint8_t>(v >> 8));
  };
  const auto put32 = [&tail](uint64_t v) {
    for (int shift = 0; shift < 32; shift += 8) tail.push_back(static_cast<uint8_t>(v >> shift));
  };
  constexpr uint16_t kShort = 3, kLong = 4;
  // One directory entry; a value of at most 4 bytes sits in the entry, left-justified.
  const auto entry = [&](uint16_t tag, uint16_t type, uint64_t count, uint64_t value) {
    put16(tag);
    put16(type);
    put32(count);
    if (type == kShort && count == 1) {
      put16(value);
      put16(0);
    } else {
      put32(value);
    }
  };
  const auto short_or_long = [](uint64_t v) { return v <= 0xFFFF ? kShort : kLong; };
  put16(kEntries);
  entry(256, short_or_long(width), 1, width);    // ImageWidth
  entry(257, short_or_long(height), 1, height);  // ImageLength
  entry(258, kShort, 1, 32);                     // BitsPerSample
  entry(259, kShort, 1, 1);                      // Compression: none
  entry(262, kShort, 1, 1);                      // Photometric: min is black
  entry(273, kLong, strips, strips == 1 ? 8 : offsets_offset);  // StripOffsets
  entry(277, kShort, 1, 1);                                     // SamplesPerPixel
  entry(278, short_or_long(rows_per_strip), 1, rows_per_strip);  // RowsPerStrip
  if (strips == 1) {
    entry(279, kLong, 1, data_bytes);  // StripByteCounts
  } else if (short_counts && strips == 2) {
    put16(279);
    put16(kShort);
    put32(2);
    put16(strip_bytes);
    put16(data_bytes - strip_bytes);
  } else {
    entry(279, short_counts ? kShort : kLong, strips, counts_offset);
  }
  entry(284, kShort, 1, 1);  // PlanarConfiguration: contiguous
  entry(339, kShort, 1, 3);  // SampleFormat: IEEE float
  put32(0);                  // no next directory
  if (counts_bytes > 4) {
    for (uint64_t s = 0; s < strips; ++s) {
      const uint64_t bytes = std::min(strip_bytes, data_bytes - s * strip_bytes);
      short_counts ? put16(bytes) : put32(bytes);
    }
  }
  if (offsets_bytes > 4) {
    for (uint64_t s = 0; s < strips; ++s) put32(8 + s * strip_bytes);
  }
  std::ofstream out(path, std::ios::binary);
  const uint8_t header[8] = {'I',
                             'I',
                             42,
                             0,
                             static_cast<uint8_t>(ifd_offset),
                             static_cast<uint8_t>(ifd_offset >> 8),
                             static_cast<uint8_t>(ifd_offset >> 16),
                             static_cast<uint8_t>(ifd_offset >> 24)};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(data_bytes));
  out.write(reinterpret_cast<const char*>(tail.data()), static_cast<std::streamsize>(tail.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

Rgb8Image DecodeToRgb8(std::span<const uint8_t> bytes, uint64_t max_pixels) {
  static constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() >= 8 && std::equal(kPngSignature, kPngSignature + 8, bytes.begin())) {
    return DecodePng(bytes, max_pixels);
  }
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    return DecodeJpeg(bytes, max_pixels);
  }
  throw std::invalid_argument("image of " + std::to_string(bytes.size()) +
                              " bytes: neither PNG nor JPEG");
}

std::vector<uint8_t> EncodeJpeg(const Rgb8Image& image, int quality) {
  CheckRgb8(image, "JPEG");
  if (quality < 1 || quality > 100) {
    throw std::invalid_argument("JPEG quality " + std::to_string(quality) + " (1..100)");
  }
  jpeg_compress_struct cinfo;
  JpegError error;
  cinfo.err = &error.manager;
  InitJpegError(&error);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const bool ok = EncodeJpegRows(&cinfo, &error, image, quality, &buffer, &size);
  jpeg_destroy_compress(&cinfo);
  std::vector<uint8_t> out;
  if (ok) {
    try {
      out.assign(buffer, buffer + size);
    } catch (...) {
      std::free(buffer);
      throw;
    }
  }
  std::free(buffer);  // jpeg_mem_dest's buffer is the caller's to free
  if (!ok) throw std::runtime_error(std::string("JPEG: ") + error.error.message);
  return out;
}

Rgb8Image DownscaleArea(const Rgb8Image& image, uint32_t width, uint32_t height) {
  CheckRgb8(image, "area downscale");
  if (width < 1 || width > image.width || height < 1 || height > image.height) {
    throw std::invalid_argument("area downscale of " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " to " + std::to_string(width) +
                                " x " + std::to_string(height) + ": not a shrink");
  }
  const std::vector<AreaTap> across = AreaTaps(image.width, width);
  const std::vector<AreaTap> down = AreaTaps(image.height, height);
  Rgb8Image out;
  out.width = width;
  out.height = height;
  out.rgb.resize(static_cast<size_t>(width) * height * 3);
  std::vector<double> row(static_cast<size_t>(width) * 3, 0.0);
  size_t next = 0;
  for (uint32_t y = 0; y < height; ++y) {
    std::fill(row.begin(), row.end(), 0.0);
    for (; next < down.size() && down[next].dst == y; ++next) {
      const uint8_t* src = image.rgb.data() + static_cast<size_t>(down[next].src) * image.width * 3;
      for (const AreaTap& tap : across) {
        const double w = down[next].weight * tap.weight;
        for (int c = 0; c < 3; ++c) row[tap.dst * 3 + c] += w * src[tap.src * 3 + c];
      }
    }
    uint8_t* dst = out.rgb.data() + static_cast<size_t>(y) * width * 3;
    for (size_t i = 0; i < row.size(); ++i) dst[i] = SaturateToU8(row[i]);
  }
  return out;
}

uint8_t SaturateToU8(double value) {
  // std::nearbyint rounds half to even in the default rounding mode, as cvRound does.
  const double rounded = std::nearbyint(value);
  if (!(rounded >= static_cast<double>(std::numeric_limits<int>::min()) &&
        rounded <= static_cast<double>(std::numeric_limits<int>::max()))) {
    return 0;  // cvRound's INT_MIN
  }
  return static_cast<uint8_t>(std::clamp(rounded, 0.0, 255.0));
}

}  // namespace bathyray
