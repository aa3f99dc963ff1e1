// image_codec against OpenCV 4.6, which wrote these files before (issue 18): PNG and TIFF
// bytes identical for every format and compression the client uses, decoding equal to
// imdecode's IMREAD_COLOR, the area downscale within one grey level of INTER_AREA.
#include "dynamics_client/output/image_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "proto/message_file.h"
#include "proto/random.h"

namespace bathyray {
namespace {

enum class Pattern { kNoise, kSmooth, kFlat };

// Pixels of width x height x channels samples (8-bit, or 16-bit when wide).
std::vector<uint16_t> Samples(uint32_t width, uint32_t height, int channels, Pattern pattern,
                              bool wide, uint64_t seed) {
  SplitMix64 rng(seed);
  const uint32_t top = wide ? 65535 : 255;
  std::vector<uint16_t> v(static_cast<size_t>(width) * height * channels);
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        double s = 0.0;
        if (pattern == Pattern::kNoise) s = rng.NextUniform();
        if (pattern == Pattern::kSmooth) {
          s = 0.5 + 0.4 * std::sin(0.05 * x + 0.3 * c) * std::cos(0.07 * y) +
              0.02 * rng.NextUniform();
        }
        if (pattern == Pattern::kFlat) s = 0.3;
        v[(static_cast<size_t>(y) * width + x) * channels + c] =
            static_cast<uint16_t>(std::lround(std::clamp(s, 0.0, 1.0) * top));
      }
    }
  }
  return v;
}

struct TestImage {
  PixelFormat format;
  uint32_t width, height;
  std::vector<uint8_t> bytes;  // our memory layout: R, G, B(, A); 16-bit host order

  ImageView View() const { return {bytes.data(), width, height, format}; }

  // The same pixels as OpenCV holds them: B, G, R(, A).
  cv::Mat AsOpenCv() const {
    const int channels = static_cast<int>(BytesPerPixel(format) / (format == PixelFormat::kGray16 ? 2 : 1));
    const int type = format == PixelFormat::kGray16 ? CV_16UC1 : CV_8UC(channels);
    cv::Mat mat(static_cast<int>(height), static_cast<int>(width), type);
    std::memcpy(mat.data, bytes.data(), bytes.size());
    if (channels == 3) cv::cvtColor(mat, mat, cv::COLOR_RGB2BGR);
    if (channels == 4) cv::cvtColor(mat, mat, cv::COLOR_RGBA2BGRA);
    return mat;
  }
};

TestImage MakeImage(PixelFormat format, uint32_t width, uint32_t height, Pattern pattern,
                    uint64_t seed) {
  const bool wide = format == PixelFormat::kGray16;
  const int channels = format == PixelFormat::kRgb8 ? 3 : format == PixelFormat::kRgba8 ? 4 : 1;
  const std::vector<uint16_t> samples = Samples(width, height, channels, pattern, wide, seed);
  TestImage image{format, width, height, {}};
  if (wide) {
    image.bytes.resize(samples.size() * 2);
    std::memcpy(image.bytes.data(), samples.data(), image.bytes.size());
  } else {
    image.bytes.assign(samples.begin(), samples.end());
  }
  return image;
}

std::string FormatName(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGray8:
      return "gray8";
    case PixelFormat::kGray16:
      return "gray16";
    case PixelFormat::kRgb8:
      return "rgb8";
    case PixelFormat::kRgba8:
      return "rgba8";
  }
  return "?";
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "image_codec_test_" + name;
}

constexpr PixelFormat kFormats[] = {PixelFormat::kGray8, PixelFormat::kGray16, PixelFormat::kRgb8,
                                    PixelFormat::kRgba8};

// Each of our PNG compressions with the imwrite parameters it stands for.
struct Compression {
  PngCompression ours;
  std::vector<int> opencv;
};
const std::vector<Compression>& Compressions() {
  static const std::vector<Compression> all = {
      {PngCompression{}, {}},  // run outputs, camera depth and masks, the console map
      {PngCompression{6},      // datasets
       {cv::IMWRITE_PNG_COMPRESSION, 6, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_DEFAULT}},
      {PngCompression{0}, {cv::IMWRITE_PNG_COMPRESSION, 0}},
      {PngCompression{9}, {cv::IMWRITE_PNG_COMPRESSION, 9}},
  };
  return all;
}

TEST(ImageCodecTest, PngBytesEqualOpenCvImencode) {
  struct Size {
    uint32_t width, height;
  };
  // 1 x 1; odd sizes; a camera frame; one whose IDAT spans several 8 KiB chunks.
  const Size sizes[] = {{1, 1}, {7, 5}, {160, 120}, {641, 97}};
  const Pattern patterns[] = {Pattern::kNoise, Pattern::kSmooth, Pattern::kFlat};
  uint64_t seed = 1;
  int compared = 0;
  for (PixelFormat format : kFormats) {
    for (const Size& size : sizes) {
      for (Pattern pattern : patterns) {
        const TestImage image = MakeImage(format, size.width, size.height, pattern, ++seed);
        const cv::Mat mat = image.AsOpenCv();
        for (const Compression& compression : Compressions()) {
          std::vector<uchar> expected;
          ASSERT_TRUE(cv::imencode(".png", mat, expected, compression.opencv));
          const std::vector<uint8_t> png = EncodePng(image.View(), compression.ours);
          ASSERT_EQ(png, std::vector<uint8_t>(expected.begin(), expected.end()))
              << FormatName(format) << " " << size.width << " x " << size.height << " pattern "
              << static_cast<int>(pattern) << " seed " << seed << " zlib level "
              << compression.ours.zlib_level;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 4 * 4 * 3 * 4);
}

TEST(ImageCodecTest, PngFilesEqualOpenCvImwrite) {
  for (PixelFormat format : kFormats) {
    const TestImage image = MakeImage(format, 301, 203, Pattern::kSmooth, 77);
    for (const Compression& compression : Compressions()) {
      const std::string theirs = TempPath("opencv.png"), ours = TempPath("ours.png");
      ASSERT_TRUE(cv::imwrite(theirs, image.AsOpenCv(), compression.opencv));
      WritePngFile(ours, image.View(), compression.ours);
      EXPECT_EQ(ReadFileBytes(ours), ReadFileBytes(theirs))
          << FormatName(format) << " zlib level " << compression.ours.zlib_level;
    }
  }
}

TEST(ImageCodecTest, CompressionChoicesGiveDifferentFiles) {
  // The comparisons above would be blind if every choice wrote the same bytes.
  const TestImage image = MakeImage(PixelFormat::kRgb8, 160, 120, Pattern::kSmooth, 5);
  const std::vector<uint8_t> fast = EncodePng(image.View());
  const std::vector<uint8_t> six = EncodePng(image.View(), PngCompression{6});
  const std::vector<uint8_t> stored = EncodePng(image.View(), PngCompression{0});
  EXPECT_NE(fast, six);
  EXPECT_NE(six, stored);
  EXPECT_GT(stored.size(), 160u * 120u * 3u);
}

TEST(ImageCodecTest, PngRejectsBadInput) {
  const uint8_t pixel = 0;
  EXPECT_THROW(EncodePng({nullptr, 1, 1, PixelFormat::kGray8}), std::invalid_argument);
  EXPECT_THROW(EncodePng({&pixel, 0, 1, PixelFormat::kGray8}), std::invalid_argument);
  EXPECT_THROW(EncodePng({&pixel, 1, 1, PixelFormat::kGray8}, PngCompression{10}),
               std::invalid_argument);
  EXPECT_THROW(WritePngFile(TempPath("no_such_folder/x.png"), {&pixel, 1, 1, PixelFormat::kGray8}),
               std::runtime_error);
}

TEST(ImageCodecTest, Float32TiffEqualsOpenCvImwrite) {
  struct Size {
    uint32_t width, height;
  };
  // One strip; two strips (counts in the entry); many strips (SHORT counts after the
  // directory); 64 KiB strips (LONG counts); a width that needs a LONG; a short last strip.
  const Size sizes[] = {{1, 1},     {5, 3},      {3, 1},     {100, 21},    {1000, 7},
                        {2, 4096},  {3, 2731},   {1, 5000},  {16383, 2},   {16384, 2},
                        {16383, 1}, {70000, 2}};
  SplitMix64 rng(9);
  for (const Size& size : sizes) {
    cv::Mat mat(static_cast<int>(size.height), static_cast<int>(size.width), CV_32F);
    std::vector<float> values(static_cast<size_t>(size.width) * size.height);
    for (float& v : values) v = static_cast<float>(30.0 * rng.NextUniform());
    values[0] = 0.0f;
    std::memcpy(mat.data, values.data(), values.size() * sizeof(float));
    const std::string theirs = TempPath("opencv.tiff"), ours = TempPath("ours.tiff");
    ASSERT_TRUE(cv::imwrite(theirs, mat));
    WriteFloat32Tiff(ours, values, size.width, size.height);
    ASSERT_EQ(ReadFileBytes(ours), ReadFileBytes(theirs)) << size.width << " x " << size.height;
    const cv::Mat back = cv::imread(ours, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), CV_32FC1);
    EXPECT_EQ(std::memcmp(back.data, values.data(), values.size() * sizeof(float)), 0);
  }
  const std::vector<float> two(2, 1.0f);
  EXPECT_THROW(WriteFloat32Tiff(TempPath("bad.tiff"), two, 3, 1), std::invalid_argument);
  EXPECT_THROW(WriteFloat32Tiff(TempPath("bad.tiff"), {}, 0, 0), std::invalid_argument);
}

// imdecode(IMREAD_COLOR) in our channel order.
Rgb8Image OpenCvDecode(const std::vector<uint8_t>& bytes) {
  const cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  Rgb8Image image;
  image.width = static_cast<uint32_t>(rgb.cols);
  image.height = static_cast<uint32_t>(rgb.rows);
  image.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return image;
}

TEST(ImageCodecTest, DecodesPngLikeOpenCv) {
  for (PixelFormat format : kFormats) {
    const TestImage image = MakeImage(format, 37, 23, Pattern::kNoise, 11);
    std::vector<uchar> png;
    ASSERT_TRUE(cv::imencode(".png", image.AsOpenCv(), png));
    const std::vector<uint8_t> bytes(png.begin(), png.end());
    const Rgb8Image ours = DecodeToRgb8(bytes, 37 * 23);
    const Rgb8Image theirs = OpenCvDecode(bytes);
    EXPECT_EQ(ours.width, 37u);
    EXPECT_EQ(ours.height, 23u);
    EXPECT_EQ(ours.rgb, theirs.rgb) << FormatName(format);
  }
  // An RGB PNG reads back as its pixels.
  const TestImage rgb = MakeImage(PixelFormat::kRgb8, 9, 4, Pattern::kNoise, 12);
  EXPECT_EQ(DecodeToRgb8(EncodePng(rgb.View()), 36).rgb, rgb.bytes);
}

TEST(ImageCodecTest, DecodesJpegLikeOpenCv) {
  for (PixelFormat format : {PixelFormat::kGray8, PixelFormat::kRgb8}) {
    const TestImage image = MakeImage(format, 160, 120, Pattern::kSmooth, 13);
    std::vector<uchar> jpeg;
    ASSERT_TRUE(cv::imencode(".jpg", image.AsOpenCv(), jpeg, {cv::IMWRITE_JPEG_QUALITY, 75}));
    const std::vector<uint8_t> bytes(jpeg.begin(), jpeg.end());
    EXPECT_EQ(DecodeToRgb8(bytes, 160 * 120).rgb, OpenCvDecode(bytes).rgb) << FormatName(format);
  }
}

TEST(ImageCodecTest, DecodeRefusesWhatItCannotOrMayNotRead) {
  const TestImage image = MakeImage(PixelFormat::kRgb8, 40, 30, Pattern::kSmooth, 14);
  const std::vector<uint8_t> png = EncodePng(image.View());
  Rgb8Image rgb{image.width, image.height, image.bytes};
  const std::vector<uint8_t> jpeg = EncodeJpeg(rgb, 75);
  EXPECT_NO_THROW(DecodeToRgb8(png, 1200));
  EXPECT_NO_THROW(DecodeToRgb8(jpeg, 1200));
  // Too many pixels for the caller: refused from the header.
  EXPECT_THROW(DecodeToRgb8(png, 1199), std::invalid_argument);
  EXPECT_THROW(DecodeToRgb8(jpeg, 1199), std::invalid_argument);
  // Neither format; a PNG cut short; a PNG whose data are corrupt.
  const std::vector<uint8_t> text = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_THROW(DecodeToRgb8(text, 1200), std::invalid_argument);
  EXPECT_THROW(DecodeToRgb8({}, 1200), std::invalid_argument);
  const std::vector<uint8_t> cut(png.begin(), png.begin() + static_cast<long>(png.size() / 2));
  EXPECT_THROW(DecodeToRgb8(cut, 1200), std::invalid_argument);
  std::vector<uint8_t> corrupt = png;
  for (size_t i = 60; i < corrupt.size() - 20; i += 7) corrupt[i] ^= 0x5A;
  EXPECT_THROW(DecodeToRgb8(corrupt, 1200), std::invalid_argument);
}

TEST(ImageCodecTest, JpegRoundTripsCloselyAndOpenCvReadsIt) {
  const TestImage image = MakeImage(PixelFormat::kRgb8, 160, 120, Pattern::kSmooth, 15);
  const Rgb8Image rgb{image.width, image.height, image.bytes};
  const std::vector<uint8_t> q75 = EncodeJpeg(rgb, 75);
  const std::vector<uint8_t> q95 = EncodeJpeg(rgb, 95);
  EXPECT_LT(q75.size(), q95.size());
  const Rgb8Image back = DecodeToRgb8(q75, 160 * 120);
  ASSERT_EQ(back.rgb.size(), rgb.rgb.size());
  double error = 0.0;
  for (size_t i = 0; i < rgb.rgb.size(); ++i) error += std::abs(back.rgb[i] - rgb.rgb[i]);
  EXPECT_LT(error / static_cast<double>(rgb.rgb.size()), 3.0);
  EXPECT_EQ(OpenCvDecode(q75).rgb, back.rgb);
  EXPECT_THROW(EncodeJpeg(rgb, 0), std::invalid_argument);
  EXPECT_THROW(EncodeJpeg(rgb, 101), std::invalid_argument);
  EXPECT_THROW(EncodeJpeg(Rgb8Image{2, 2, std::vector<uint8_t>(11)}, 75), std::invalid_argument);
}

TEST(ImageCodecTest, AreaDownscaleAveragesCoveredPixels) {
  // 4 x 2 -> 2 x 1: each output pixel is the mean of a 2 x 2 block.
  Rgb8Image blocks{4, 2, {}};
  const uint8_t grey[2][4] = {{10, 20, 100, 200}, {30, 40, 0, 100}};
  for (const auto& row : grey) {
    for (uint8_t g : row) blocks.rgb.insert(blocks.rgb.end(), {g, g, g});
  }
  const Rgb8Image half = DownscaleArea(blocks, 2, 1);
  EXPECT_EQ(half.rgb, (std::vector<uint8_t>{25, 25, 25, 100, 100, 100}));
  // 3 -> 2 across: output 0 covers [0, 1.5), output 1 [1.5, 3).
  const Rgb8Image three{3, 1, {0, 0, 0, 30, 30, 30, 60, 60, 60}};
  EXPECT_EQ(DownscaleArea(three, 2, 1).rgb, (std::vector<uint8_t>{10, 10, 10, 50, 50, 50}));
  EXPECT_EQ(DownscaleArea(three, 3, 1).rgb, three.rgb);
  EXPECT_THROW(DownscaleArea(three, 4, 1), std::invalid_argument);
  EXPECT_THROW(DownscaleArea(three, 0, 1), std::invalid_argument);
}

TEST(ImageCodecTest, AreaDownscaleIsWithinOneLevelOfOpenCvInterArea) {
  struct Case {
    uint32_t width, height, to_width, to_height;
  };
  // The console's 480-pixel rule: an integer factor and a fractional one.
  const Case cases[] = {{1920, 1080, 480, 270}, {640, 480, 480, 360}, {1000, 333, 480, 160}};
  for (const Case& c : cases) {
    const TestImage image = MakeImage(PixelFormat::kRgb8, c.width, c.height, Pattern::kSmooth, 16);
    const Rgb8Image ours = DownscaleArea({c.width, c.height, image.bytes}, c.to_width, c.to_height);
    cv::Mat theirs;
    cv::resize(image.AsOpenCv(), theirs, cv::Size(static_cast<int>(c.to_width), static_cast<int>(c.to_height)),
               0, 0, cv::INTER_AREA);
    cv::cvtColor(theirs, theirs, cv::COLOR_BGR2RGB);
    ASSERT_EQ(ours.rgb.size(), theirs.total() * 3);
    int worst = 0;
    for (size_t i = 0; i < ours.rgb.size(); ++i) worst = std::max(worst, std::abs(ours.rgb[i] - theirs.data[i]));
    EXPECT_LE(worst, 1) << c.width << " x " << c.height << " -> " << c.to_width << " x " << c.to_height;
  }
}

TEST(ImageCodecTest, SaturateToU8IsOpenCvsSaturateCast) {
  const double values[] = {-1e10, -256.0, -0.6, -0.5, -0.4, 0.0, 0.49, 0.5, 1.5, 2.5, 127.5,
                           128.5, 254.5, 255.0, 255.4, 255.5, 256.0, 1e9, 2147483647.4,
                           2147483647.6, 3e9, -2147483648.4, -2147483649.0,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()};
  for (double v : values) EXPECT_EQ(SaturateToU8(v), cv::saturate_cast<uchar>(v)) << v;
}

}  // namespace
}  // namespace bathyray
