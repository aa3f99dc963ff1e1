#include "dynamics_client/dataset/npy_file.h"

#include <bit>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>

#include "proto/checks.h"

namespace bathyray {
namespace {

static_assert(std::endian::native == std::endian::little,
              "npy '<f4' I/O assumes a little-endian host");

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicLength = 6;
constexpr size_t kAlign = 64;
// numpy's GROWTH_AXIS_MAX_DIGITS: room to rewrite the first dimension in place.
constexpr size_t kGrowthDigits = 21;

// A strict reader of the header dict written by numpy: keys in any order, any whitespace.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  NpyFloat32Array Parse() {
    bool have_descr = false, have_order = false, have_shape = false;
    NpyFloat32Array array;
    Expect('{');
    while (true) {
      SkipSpace();
      if (Peek() == '}') {
        ++pos_;
        break;
      }
      const std::string key = QuotedString();
      Expect(':');
      if (key == "descr" && !have_descr) {
        const std::string descr = QuotedString();
        if (descr != "<f4") Fail("descr is '" + descr + "', expected '<f4'");
        have_descr = true;
      } else if (key == "fortran_order" && !have_order) {
        SkipSpace();
        if (text_.substr(pos_, 5) != "False") Fail("fortran_order must be False");
        pos_ += 5;
        have_order = true;
      } else if (key == "shape" && !have_shape) {
        Expect('(');
        array.rows = Integer();
        Expect(',');
        array.cols = Integer();
        SkipSpace();
        if (Peek() == ',') ++pos_;
        Expect(')');
        have_shape = true;
      } else {
        Fail("unexpected or repeated key '" + key + "'");
      }
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
      } else if (Peek() != '}') {
        Fail("expected ',' or '}' at offset " + std::to_string(pos_));
      }
    }
    if (!have_descr || !have_order || !have_shape) Fail("needs descr, fortran_order and shape");
    SkipSpace();
    if (pos_ != text_.size()) Fail("text after the dict");
    return array;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    Throw<std::runtime_error>(path_, ": npy header ", what, " in \"", text_, "\"");
  }
  char Peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  void Expect(char c) {
    SkipSpace();
    if (Peek() != c) Fail(std::string("expected '") + c + "' at offset " + std::to_string(pos_));
    ++pos_;
  }
  std::string QuotedString() {
    SkipSpace();
    const char quote = Peek();
    if (quote != '\'' && quote != '"')
      Fail("expected a quoted string at offset " + std::to_string(pos_));
    const size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string_view::npos) Fail("unterminated string");
    std::string value(text_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return value;
  }
  uint64_t Integer() {
    SkipSpace();
    if (!std::isdigit(static_cast<unsigned char>(Peek()))) {
      Fail("shape must be (rows, cols) of non-negative integers");
    }
    uint64_t value = 0;
    while (std::isdigit(static_cast<unsigned char>(Peek()))) {
      const uint64_t digit = static_cast<uint64_t>(Peek() - '0');
      if (value > (UINT64_MAX - digit) / 10) Fail("shape too large");
      value = value * 10 + digit;
      ++pos_;
    }
    return value;
  }

  std::string_view text_;
  const std::string& path_;
  size_t pos_ = 0;
};

}  // namespace

std::string NpyFloat32Header(uint64_t rows, uint64_t cols) {
  const std::string rows_text = std::to_string(rows);
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + rows_text + ", " +
                     std::to_string(cols) + "), }";
  dict.append(kGrowthDigits > rows_text.size() ? kGrowthDigits - rows_text.size() : 0, ' ');
  const size_t prefix = kMagicLength + 2 + 2;
  const size_t unpadded = prefix + dict.size() + 1;  // + '\n'
  dict.append(kAlign - unpadded % kAlign, ' ');      // numpy pads a full 64 when aligned
  dict += '\n';
  const size_t header_length = dict.size();  // < 200: fits v1.0's uint16
  std::string header(kMagic, kMagicLength);
  header += '\x01';
  header += '\x00';
  header += static_cast<char>(header_length & 0xff);
  header += static_cast<char>((header_length >> 8) & 0xff);
  return header + dict;
}

void WriteNpyFloat32(const std::string& path, const float* data, uint64_t rows, uint64_t cols) {
  if (data == nullptr && rows * cols > 0) throw std::invalid_argument(path + ": npy data is null");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const std::string header = NpyFloat32Header(rows, cols);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  if (rows * cols > 0) {
    out.write(reinterpret_cast<const char*>(data),
              static_cast<std::streamsize>(rows * cols * sizeof(float)));
  }
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

NpyFloat32Array ReadNpyFloat32(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open npy file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kMagicLength + 4 ||
      bytes.compare(0, kMagicLength, kMagic, kMagicLength) != 0) {
    throw std::runtime_error(path + ": not an npy file (magic)");
  }
  const auto byte = [&](size_t k) {
    return static_cast<uint64_t>(static_cast<unsigned char>(bytes[k]));
  };
  const uint64_t major = byte(6);
  const uint64_t minor = byte(7);
  uint64_t header_length = 0;
  size_t data_start = 0;
  if (major == 1 && minor == 0) {
    header_length = byte(8) | byte(9) << 8;
    data_start = 10;
  } else if (major == 2 && minor == 0 && bytes.size() >= 12) {
    header_length = byte(8) | byte(9) << 8 | byte(10) << 16 | byte(11) << 24;
    data_start = 12;
  } else {
    throw std::runtime_error(path + ": npy version " + std::to_string(major) + "." +
                             std::to_string(minor) + " not supported (1.0 or 2.0)");
  }
  if (bytes.size() < data_start + header_length)
    throw std::runtime_error(path + ": npy header truncated");
  const std::string_view text(bytes.data() + data_start, header_length);
  if (text.empty() || text.back() != '\n')
    throw std::runtime_error(path + ": npy header does not end in '\\n'");
  NpyFloat32Array array = HeaderParser(text, path).Parse();
  data_start += header_length;
  const uint64_t count = array.rows * array.cols;
  if (array.cols != 0 && count / array.cols != array.rows)
    throw std::runtime_error(path + ": npy shape overflows");
  const uint64_t data_bytes = bytes.size() - data_start;
  if (count > data_bytes / sizeof(float) || data_bytes != count * sizeof(float)) {
    throw std::runtime_error(path + ": npy data is " + std::to_string(data_bytes) +
                             " bytes, shape (" + std::to_string(array.rows) + ", " +
                             std::to_string(array.cols) + ") needs " +
                             std::to_string(count * sizeof(float)));
  }
  array.data.resize(count);
  if (count > 0) std::memcpy(array.data.data(), bytes.data() + data_start, count * sizeof(float));
  return array;
}

}  // namespace bathyray
