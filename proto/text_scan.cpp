#include "proto/text_scan.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace bathyray {

bool LineScanner::Next(std::string_view* line) {
  if (offset_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', offset_);
  const std::size_t next = end == std::string_view::npos ? text_.size() : end + 1;
  if (end == std::string_view::npos) end = text_.size();
  std::size_t length = end - offset_;
  if (length > 0 && text_[offset_ + length - 1] == '\r') --length;
  *line = text_.substr(offset_, length);
  offset_ = next;
  ++line_number_;
  return true;
}

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

}  // namespace

void SplitTokens(std::string_view line, bool split_at_commas, std::vector<std::string_view>* tokens,
                 std::size_t max_tokens) {
  tokens->clear();
  std::size_t i = 0;
  const auto is_separator = [split_at_commas](char c) { return IsSpace(c) || (split_at_commas && c == ','); };
  while (i < line.size() && tokens->size() <= max_tokens) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > start) tokens->push_back(line.substr(start, i - start));
  }
}

std::string_view StripComment(std::string_view line) { return line.substr(0, line.find('#')); }

bool IsBlank(std::string_view line) { return std::all_of(line.begin(), line.end(), IsSpace); }

std::optional<double> ParseDouble(std::string_view token) {
  // from_chars rejects '+', which some writers put on positive values.
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (end != token.data() + token.size() || token.empty()) return std::nullopt;
  if (error == std::errc::result_out_of_range) {
    // Overflow becomes +-inf and underflow 0, as strtod does, so callers can say why.
    return std::strtod(std::string(token).c_str(), nullptr);
  }
  if (error != std::errc()) return std::nullopt;
  return value;
}

std::optional<int64_t> ParseInteger(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  int64_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size() || token.empty()) return std::nullopt;
  return value;
}

std::string Quoted(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  std::string quoted = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const char c = token[i];
    quoted += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  if (token.size() > kMaxShown) quoted += "...";
  quoted += '\'';
  return quoted;
}

std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

std::string ToLowerAscii(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return lower;
}

std::string LowercaseExtension(std::string_view file_name) {
  const std::size_t slash = file_name.find_last_of("/\\");
  const std::string_view base = slash == std::string_view::npos ? file_name : file_name.substr(slash + 1);
  const std::size_t dot = base.rfind('.');
  if (dot == std::string_view::npos || dot == 0) return "";
  return ToLowerAscii(base.substr(dot));
}

}  // namespace bathyray
