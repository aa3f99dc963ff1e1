#include "render_server/scene/esri_ascii_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "render_server/scene/scene_error.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

enum HeaderKey { kNcols, kNrows, kXll, kYll, kCellsize, kNodata, kNumKeys };

struct HeaderLine {
  int line = 0;  // 0: key not given
  std::string_view value;
};

struct Header {
  std::array<HeaderLine, kNumKeys> keys;
  bool x_is_corner = false;
  bool y_is_corner = false;
};

struct KeySpelling {
  const char* word;  // lower case
  HeaderKey key;
  bool is_corner;
};

constexpr std::array<KeySpelling, 8> kSpellings = {{{"ncols", kNcols, false},
                                                     {"nrows", kNrows, false},
                                                     {"xllcorner", kXll, true},
                                                     {"xllcenter", kXll, false},
                                                     {"yllcorner", kYll, true},
                                                     {"yllcenter", kYll, false},
                                                     {"cellsize", kCellsize, false},
                                                     {"nodata_value", kNodata, false}}};

const KeySpelling* LookUpKey(const std::string& lower_word) {
  for (const KeySpelling& spelling : kSpellings) {
    if (lower_word == spelling.word) return &spelling;
  }
  return nullptr;
}

constexpr std::array<const char*, kNumKeys> kKeyNames = {"ncols", "nrows", "xllcorner or xllcenter",
                                                         "yllcorner or yllcenter", "cellsize", "NODATA_value"};

int ParseCount(const HeaderLine& entry, const char* name, std::string_view file_name) {
  const std::optional<int64_t> count = ParseInteger(entry.value);
  if (!count || *count <= 0 || *count > std::numeric_limits<int>::max()) {
    throw SceneError(file_name, entry.line,
                     std::string(name) + " must be a positive integer, got " + Quoted(entry.value));
  }
  return static_cast<int>(*count);
}

double ParseFinite(const HeaderLine& entry, const char* name, std::string_view file_name) {
  const std::optional<double> value = ParseDouble(entry.value);
  if (!value || !std::isfinite(*value)) {
    throw SceneError(file_name, entry.line, std::string(name) + " must be a finite number, got " + Quoted(entry.value));
  }
  return *value;
}

}  // namespace

std::optional<GridSize> PeekEsriAsciiGridSize(std::string_view content) {
  LineScanner lines(content);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::optional<int64_t> rows, cols;
  // The header is at most a handful of "key value" lines before the first number.
  for (int header_lines = 0; header_lines < 64 && lines.Next(&line); ++header_lines) {
    SplitTokens(line, /*split_at_commas=*/false, &tokens, 2);
    if (tokens.empty()) continue;
    if (tokens.size() != 2 || ParseDouble(tokens[0])) break;
    const std::string key = ToLowerAscii(tokens[0]);
    if (key == "ncols") cols = ParseInteger(tokens[1]);
    if (key == "nrows") rows = ParseInteger(tokens[1]);
  }
  if (!rows || !cols || *rows <= 0 || *cols <= 0) return std::nullopt;
  return GridSize{*rows, *cols};
}

ElevationGrid ParseEsriAsciiGrid(std::string_view content, std::string_view file_name) {
  if (IsBlank(content)) throw SceneError(file_name, "empty file");

  LineScanner lines(content);
  std::string_view line;
  std::vector<std::string_view> tokens;
  Header header;

  // Header: "key value" lines up to the first line that starts with a number.
  bool have_data_line = false;
  while (lines.Next(&line)) {
    SplitTokens(line, /*split_at_commas=*/false, &tokens);
    if (tokens.empty()) continue;
    if (ParseDouble(tokens[0])) {
      have_data_line = true;
      break;
    }
    const KeySpelling* spelling = LookUpKey(ToLowerAscii(tokens[0]));
    if (spelling == nullptr) {
      throw SceneError(file_name, lines.line_number(),
                       "unknown header key " + Quoted(tokens[0]) +
                           " (expected ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize, "
                           "NODATA_value)");
    }
    HeaderLine& entry = header.keys[spelling->key];
    if (entry.line != 0) {
      throw SceneError(file_name, lines.line_number(),
                       "duplicate header key " + Quoted(tokens[0]) + " (" + kKeyNames[spelling->key] +
                           " already on line " +
                           std::to_string(entry.line) + ")");
    }
    if (tokens.size() != 2) {
      throw SceneError(file_name, lines.line_number(),
                       "header key " + Quoted(tokens[0]) + " needs exactly one value, got " +
                           std::to_string(tokens.size() - 1));
    }
    entry = {lines.line_number(), tokens[1]};
    if (spelling->key == kXll) header.x_is_corner = spelling->is_corner;
    if (spelling->key == kYll) header.y_is_corner = spelling->is_corner;
  }

  for (int key = 0; key < kNumKeys; ++key) {
    if (key != kNodata && header.keys[key].line == 0) {
      throw SceneError(file_name, lines.line_number(),
                       std::string("missing header key ") + kKeyNames[key] + " before the first row of data");
    }
  }
  ElevationGrid grid;
  grid.cols = ParseCount(header.keys[kNcols], "ncols", file_name);
  grid.rows = ParseCount(header.keys[kNrows], "nrows", file_name);
  if (static_cast<int64_t>(grid.rows) * grid.cols > kMaxGridCells) {
    throw SceneError(file_name, std::max(header.keys[kNcols].line, header.keys[kNrows].line),
                     "grid of " + std::to_string(grid.rows) + " x " + std::to_string(grid.cols) +
                         " cells is larger than the limit of " + std::to_string(kMaxGridCells) + " cells");
  }
  grid.cell_size_m = ParseFinite(header.keys[kCellsize], "cellsize", file_name);
  if (grid.cell_size_m <= 0.0) {
    throw SceneError(file_name, header.keys[kCellsize].line,
                     "cellsize must be > 0, got " + Quoted(header.keys[kCellsize].value));
  }
  const double x_ll_m = ParseFinite(header.keys[kXll], header.x_is_corner ? "xllcorner" : "xllcenter", file_name);
  const double y_ll_m = ParseFinite(header.keys[kYll], header.y_is_corner ? "yllcorner" : "yllcenter", file_name);
  const double half_cell_m = 0.5 * grid.cell_size_m;
  grid.east_of_col0_m = x_ll_m + (header.x_is_corner ? half_cell_m : 0.0);
  grid.north_of_row0_m = y_ll_m + (header.y_is_corner ? half_cell_m : 0.0) + (grid.rows - 1) * grid.cell_size_m;
  std::optional<double> nodata;
  if (header.keys[kNodata].line != 0) nodata = ParseFinite(header.keys[kNodata], "NODATA_value", file_name);

  // Rows: one per non-blank line; tokens already holds the first one.
  // Every value takes at least 2 bytes ("0 "), so a short file with a huge header reserves
  // no more than its size warrants; it fails on its missing rows instead.
  grid.elevation_m.reserve(std::min(static_cast<std::size_t>(grid.rows) * grid.cols, content.size() / 2 + 1));
  // Tokens kept per row: enough to say how long a bad row is, never one per word of a
  // hostile line. The header loop split the first row with the default cap.
  const std::size_t max_tokens = 2 * static_cast<std::size_t>(grid.cols) + 16;
  if (have_data_line) SplitTokens(line, /*split_at_commas=*/false, &tokens, max_tokens);
  int row = 0;
  while (have_data_line) {
    if (!tokens.empty()) {
      const int line_number = lines.line_number();
      if (row == grid.rows) {
        throw SceneError(file_name, line_number,
                         "more rows of data than nrows = " + std::to_string(grid.rows) + " (starting with " +
                             Quoted(tokens[0]) + ")");
      }
      if (tokens.size() != static_cast<std::size_t>(grid.cols)) {
        // SplitTokens stops one past max_tokens: a longer row reads "more than".
        const bool cut = tokens.size() > max_tokens;
        throw SceneError(file_name, line_number,
                         "row " + std::to_string(row + 1) + " has " + (cut ? "more than " : "") +
                             std::to_string(cut ? max_tokens : tokens.size()) +
                             " values, expected ncols = " + std::to_string(grid.cols));
      }
      for (int c = 0; c < grid.cols; ++c) {
        const std::optional<double> value = ParseDouble(tokens[c]);
        const auto where = [&] { return " in row " + std::to_string(row + 1) + ", column " + std::to_string(c + 1); };
        if (!value) throw SceneError(file_name, line_number, "non-numeric value " + Quoted(tokens[c]) + where());
        if (!std::isfinite(*value) || std::abs(*value) > std::numeric_limits<float>::max()) {
          throw SceneError(file_name, line_number,
                           "value " + Quoted(tokens[c]) + where() +
                               " is not a finite elevation; cells without data must hold the NODATA_value");
        }
        grid.elevation_m.push_back(nodata && *value == *nodata ? std::numeric_limits<float>::quiet_NaN()
                                                               : static_cast<float>(*value));
      }
      ++row;
    }
    if (!lines.Next(&line)) break;
    SplitTokens(line, /*split_at_commas=*/false, &tokens, max_tokens);
  }
  if (row < grid.rows) {
    throw SceneError(file_name, lines.line_number(),
                     "file ends after " + std::to_string(row) + " of nrows = " + std::to_string(grid.rows) +
                         " rows (truncated?)");
  }
  return grid;
}

}  // namespace bathyray
