// One of the two translation units that include CGAL (with xyz_soundings.cpp): CGAL stays
// out of every header so that the rest of the server compiles fast.
//
// CGAL's readers return false without saying where a file is broken, and some of them
// trust their input (a PLY list length, an OFF face size), so each format is first
// scanned here: the scan throws a SceneError with the line, and only text that passed it
// reaches CGAL.
#include "render_server/scene/object_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Projection_traits_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "render_server/scene/scene_error.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

struct PolygonSoup {
  std::vector<Point3> points;
  std::vector<Polygon> polygons;
};

// What a scan found, so CGAL's result can be checked against it.
struct SoupSize {
  int64_t points = 0;
  int64_t polygons = 0;
  int64_t indices = 0;  // polygon corners, summed (an upper bound for PLY lists)
};

// Appends to a string, or nowhere (a scan that only counts).
struct TextSink {
  std::string* text = nullptr;
  TextSink& operator+=(std::string_view part) {
    if (text != nullptr) text->append(part);
    return *this;
  }
  TextSink& operator+=(char c) {
    if (text != nullptr) text->push_back(c);
    return *this;
  }
};

// SplitTokens keeps one token past its cap: a line that long is refused, not truncated.
void CheckTokenCount(const std::vector<std::string_view>& tokens, std::string_view file_name, int line_number) {
  if (tokens.size() > kMaxTokensPerLine) {
    throw SceneError(file_name, line_number,
                     "more than " + std::to_string(kMaxTokensPerLine) + " values on one line");
  }
}

bool IsFiniteFloat(double value) {
  return std::isfinite(value) && std::abs(value) <= std::numeric_limits<float>::max();
}

// OBJ statements that carry no triangle surface; they are dropped before CGAL reads the text.
bool IsIgnoredObjStatement(std::string_view keyword) {
  static constexpr std::array<std::string_view, 40> kIgnored = {
      "vt",       "vn",     "vp",   "o",     "g",     "s",          "mg",         "usemtl", "mtllib", "usemap",
      "maplib",   "l",      "p",    "curv",  "curv2", "surf",       "cstype",     "deg",    "bmat",   "step",
      "parm",     "trim",   "hole", "scrv",  "sp",    "end",        "con",        "lod",    "bevel",  "c_interp",
      "d_interp", "ctech",  "stech", "shadow_obj", "trace_obj", "res", "bsp", "bzp", "cdc", "cdp"};
  for (std::string_view ignored : kIgnored) {
    if (keyword == ignored) return true;
  }
  return false;
}

// Scans an OBJ file and returns the text CGAL is given: its "v" and "f" statements only,
// rewritten from the checked tokens with single spaces and bare vertex indices (CGAL's
// reader skips to the next ' ' after each face index, so a tab would hide the next one).
// With out_text null it only counts.
SoupSize ScanObj(std::string_view content, std::string_view file_name, std::string* out_text) {
  if (out_text != nullptr) out_text->reserve(content.size());
  TextSink text{out_text};
  int64_t index_count = 0;
  LineScanner lines(content);
  std::string_view line;
  std::vector<std::string_view> tokens;
  int64_t vertex_count = 0;
  int64_t face_count = 0;
  int64_t max_index = 0;  // largest positive (1-based) face index, checked at the end
  int max_index_line = 0;
  while (lines.Next(&line)) {
    SplitTokens(StripComment(line), /*split_at_commas=*/false, &tokens);
    if (tokens.empty()) continue;
    const int line_number = lines.line_number();
    CheckTokenCount(tokens, file_name, line_number);
    const std::string_view keyword = tokens[0];
    if (keyword == "v") {
      if (tokens.size() < 4) {
        throw SceneError(file_name, line_number, "vertex needs 3 coordinates, got " + std::to_string(tokens.size() - 1));
      }
      text += 'v';
      for (std::size_t i = 1; i <= 3; ++i) {
        const std::optional<double> coordinate = ParseDouble(tokens[i]);
        if (!coordinate || !IsFiniteFloat(*coordinate)) {
          throw SceneError(file_name, line_number, "vertex coordinate " + Quoted(tokens[i]) + " is not a finite number");
        }
        (text += ' ') += tokens[i];
      }
      text += '\n';
      ++vertex_count;
    } else if (keyword == "f") {
      if (tokens.size() < 4) {
        throw SceneError(file_name, line_number, "face needs at least 3 vertices, got " + std::to_string(tokens.size() - 1));
      }
      text += 'f';
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        // "v", "v/vt", "v//vn" or "v/vt/vn": only the vertex index matters here.
        const std::string_view reference = tokens[i].substr(0, tokens[i].find('/'));
        (text += ' ') += reference;
        const std::optional<int64_t> index = ParseInteger(reference);
        if (!index || *index == 0) {
          throw SceneError(file_name, line_number,
                           "face vertex " + Quoted(tokens[i]) + " is not a vertex index (OBJ indices start at 1)");
        }
        if (*index < 0 && -*index > vertex_count) {
          throw SceneError(file_name, line_number,
                           "face index " + Quoted(reference) + " is out of range: only " +
                               std::to_string(vertex_count) + " vertices precede it");
        }
        if (*index > max_index) {
          max_index = *index;
          max_index_line = line_number;
        }
      }
      text += '\n';
      ++face_count;
      index_count += static_cast<int64_t>(tokens.size()) - 1;
    } else if (!IsIgnoredObjStatement(keyword)) {
      throw SceneError(file_name, line_number, "unknown OBJ statement " + Quoted(keyword));
    }
  }
  if (max_index > vertex_count) {
    throw SceneError(file_name, max_index_line,
                     "face index " + std::to_string(max_index) + " is out of range: the file has " +
                         std::to_string(vertex_count) + " vertices");
  }
  if (face_count == 0) throw SceneError(file_name, "no faces ('f' lines): nothing to render");
  return {vertex_count, face_count, index_count};
}

// Scans an ASCII OFF file (one vertex or face per line, as CGAL's reader also expects).
SoupSize ScanOff(std::string_view content, std::string_view file_name) {
  LineScanner lines(content);
  std::string_view line;
  std::vector<std::string_view> tokens;
  // Next line with tokens, comments removed; false at the end of the file.
  const auto next_tokens = [&]() {
    while (lines.Next(&line)) {
      SplitTokens(StripComment(line), /*split_at_commas=*/false, &tokens);
      CheckTokenCount(tokens, file_name, lines.line_number());
      if (!tokens.empty()) return true;
    }
    return false;
  };

  if (!next_tokens()) throw SceneError(file_name, "no OFF header");
  // [C][N]OFF. The texture (ST), homogeneous (4), n-dimensional (n) and binary variants are
  // refused: CGAL's scanner indexes their extra values without checking them.
  std::string_view keyword = tokens[0];
  const bool has_colours = !keyword.empty() && keyword[0] == 'C';
  if (has_colours) keyword.remove_prefix(1);
  const bool has_normals = !keyword.empty() && keyword[0] == 'N';
  if (has_normals) keyword.remove_prefix(1);
  if (keyword != "OFF") {
    throw SceneError(file_name, lines.line_number(),
                     "expected the OFF header keyword OFF, COFF, NOFF or CNOFF, got " + Quoted(tokens[0]));
  }
  std::size_t first_count = 1;
  if (tokens.size() == 1) {
    if (!next_tokens()) throw SceneError(file_name, lines.line_number(), "file ends before the OFF vertex/face counts");
    first_count = 0;
  }
  const int counts_line = lines.line_number();
  if (tokens.size() > first_count && tokens[first_count] == "BINARY") {
    throw SceneError(file_name, counts_line, "binary OFF is not supported; write ASCII OFF");
  }
  if (tokens.size() != first_count + 3) {
    throw SceneError(file_name, counts_line, "OFF counts must be 'vertices faces edges', got " +
                                                 std::to_string(tokens.size() - first_count) + " values");
  }
  std::array<int64_t, 3> counts{};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::optional<int64_t> count = ParseInteger(tokens[first_count + i]);
    if (!count || *count < 0 || *count > std::numeric_limits<uint32_t>::max()) {
      throw SceneError(file_name, counts_line, "OFF count " + Quoted(tokens[first_count + i]) +
                                                   " is not a non-negative integer");
    }
    counts[i] = *count;
  }
  const int64_t vertex_count = counts[0];
  const int64_t face_count = counts[1];
  if (face_count == 0) throw SceneError(file_name, counts_line, "OFF header declares 0 faces: nothing to render");

  // With colours, CGAL reads every vertex (and face) like the first one that has colours,
  // so their number must be 3 or 4 (RGB[A]; a colour-map index is refused) on every line.
  const std::size_t values_per_vertex = 3 + (has_normals ? 3 : 0);
  std::optional<std::size_t> vertex_colour_values;
  std::optional<std::size_t> face_colour_values;
  const auto check_colours = [&](std::size_t values, bool optional, std::optional<std::size_t>* first) {
    if (!has_colours) return;
    if (!(values == 3 || values == 4 || (optional && values == 0)) || (*first && **first != values)) {
      throw SceneError(file_name, lines.line_number(),
                       std::to_string(values) + " colour values; COFF needs the same number, 3 or 4, on every " +
                           (optional ? "face" : "vertex") + " line");
    }
    *first = values;
  };
  // CGAL casts the colour to unsigned char, as integers when all three are whole numbers,
  // else as value * 255: anything outside [0, 255] (or [0, 1]) is undefined behaviour there.
  const auto check_colour_range = [&](std::size_t first_value) {
    if (!has_colours || tokens.size() < first_value + 3) return;
    std::array<double, 3> rgb{};
    for (std::size_t i = 0; i < 3; ++i) rgb[i] = ParseDouble(tokens[first_value + i]).value_or(-1.0);
    const bool whole = std::all_of(rgb.begin(), rgb.end(), [](double v) { return std::floor(v) == v; });
    const double high = whole ? 255.0 : 1.0;
    if (!std::all_of(rgb.begin(), rgb.end(), [high](double v) { return v >= 0.0 && v <= high; })) {
      throw SceneError(file_name, lines.line_number(),
                       "colour " + Quoted(tokens[first_value]) + " " + Quoted(tokens[first_value + 1]) + " " +
                           Quoted(tokens[first_value + 2]) + " is out of range: integers 0 to 255 or fractions 0 to 1");
    }
  };
  for (int64_t v = 0; v < vertex_count; ++v) {
    if (!next_tokens()) {
      throw SceneError(file_name, lines.line_number(),
                       "file ends after " + std::to_string(v) + " of the " + std::to_string(vertex_count) +
                           " vertices declared on line " + std::to_string(counts_line) + " (truncated?)");
    }
    if (tokens.size() < values_per_vertex) {
      throw SceneError(file_name, lines.line_number(),
                       "vertex needs " + std::to_string(values_per_vertex) + " values, got " +
                           std::to_string(tokens.size()));
    }
    for (std::string_view token : tokens) {
      const std::optional<double> value = ParseDouble(token);
      if (!value || !IsFiniteFloat(*value)) {
        throw SceneError(file_name, lines.line_number(), "vertex value " + Quoted(token) + " is not a finite number");
      }
    }
    check_colours(tokens.size() - values_per_vertex, /*optional=*/false, &vertex_colour_values);
    check_colour_range(values_per_vertex);
  }
  int64_t index_count = 0;
  for (int64_t f = 0; f < face_count; ++f) {
    if (!next_tokens()) {
      throw SceneError(file_name, lines.line_number(),
                       "file ends after " + std::to_string(f) + " of the " + std::to_string(face_count) +
                           " faces declared on line " + std::to_string(counts_line) + " (truncated?)");
    }
    const std::optional<int64_t> size = ParseInteger(tokens[0]);
    if (!size || *size < 3 || static_cast<std::size_t>(*size) > tokens.size() - 1) {
      throw SceneError(file_name, lines.line_number(),
                       "face must start with its vertex count (>= 3) followed by that many indices, got " +
                           Quoted(tokens[0]) + " and " + std::to_string(tokens.size() - 1) + " more values");
    }
    index_count += *size;
    for (int64_t i = 1; i <= *size; ++i) {
      const std::optional<int64_t> index = ParseInteger(tokens[i]);
      if (!index || *index < 0 || *index >= vertex_count) {
        throw SceneError(file_name, lines.line_number(),
                         "face index " + Quoted(tokens[i]) + " is out of range: the file has " +
                             std::to_string(vertex_count) + " vertices (indices start at 0)");
      }
    }
    for (std::size_t i = static_cast<std::size_t>(*size) + 1; i < tokens.size(); ++i) {
      if (!ParseDouble(tokens[i])) {
        throw SceneError(file_name, lines.line_number(), "face value " + Quoted(tokens[i]) + " is not a number");
      }
    }
    check_colours(tokens.size() - 1 - static_cast<std::size_t>(*size), /*optional=*/true, &face_colour_values);
    check_colour_range(1 + static_cast<std::size_t>(*size));
  }
  return {vertex_count, face_count, index_count};
}

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
enum class PlyKind { kSigned, kUnsigned, kFloat };

struct PlyScalar {
  PlyKind kind = PlyKind::kFloat;
  int bytes = 4;
};

struct PlyProperty {
  std::string name;
  PlyScalar value;
  std::optional<PlyScalar> list_count;  // set for "property list <count> <value> <name>"
  int line = 0;
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
  int line = 0;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t vertex_element = 0;  // indices into elements, set by CheckPlyElements
  std::size_t face_element = 0;
  std::size_t body_offset = 0;
  int body_first_line = 0;
};

// The PLY scalar types CGAL's reader knows, in both spellings.
std::optional<PlyScalar> LookUpPlyScalar(std::string_view name) {
  struct Spelling {
    std::string_view old_name, sized_name;
    PlyScalar scalar;
  };
  static constexpr std::array<Spelling, 8> kSpellings = {{{"char", "int8", {PlyKind::kSigned, 1}},
                                                          {"uchar", "uint8", {PlyKind::kUnsigned, 1}},
                                                          {"short", "int16", {PlyKind::kSigned, 2}},
                                                          {"ushort", "uint16", {PlyKind::kUnsigned, 2}},
                                                          {"int", "int32", {PlyKind::kSigned, 4}},
                                                          {"uint", "uint32", {PlyKind::kUnsigned, 4}},
                                                          {"float", "float32", {PlyKind::kFloat, 4}},
                                                          {"double", "float64", {PlyKind::kFloat, 8}}}};
  for (const Spelling& spelling : kSpellings) {
    if (name == spelling.old_name || name == spelling.sized_name) return spelling.scalar;
  }
  return std::nullopt;
}

const PlyProperty* FindProperty(const PlyElement& element, std::string_view name) {
  for (const PlyProperty& property : element.properties) {
    if (property.name == name) return &property;
  }
  return nullptr;
}

// Checks that the header describes what CGAL's reader needs (it dereferences null for
// integer coordinates and silently misreads unknown types).
void CheckPlyElements(PlyHeader* header, std::string_view file_name) {
  std::optional<std::size_t> vertex_element;
  std::optional<std::size_t> face_element;
  for (std::size_t e = 0; e < header->elements.size(); ++e) {
    const PlyElement& element = header->elements[e];
    if (element.count > 0 && element.properties.empty()) {
      throw SceneError(file_name, element.line, "element " + Quoted(element.name) + " has items but no properties");
    }
    const bool is_vertex = element.name == "vertex" || element.name == "vertices";
    const bool is_face = element.name == "face" || element.name == "faces";
    if (!is_vertex && !is_face) continue;
    std::optional<std::size_t>& slot = is_vertex ? vertex_element : face_element;
    if (slot) {
      throw SceneError(file_name, element.line,
                       "second " + Quoted(element.name) + " element (the first is on line " +
                           std::to_string(header->elements[*slot].line) + ")");
    }
    slot = e;
  }
  if (!vertex_element) throw SceneError(file_name, "PLY header declares no vertex element");
  if (!face_element) {
    throw SceneError(file_name, "PLY header declares no face element: a point cloud is not a surface");
  }
  header->vertex_element = *vertex_element;
  header->face_element = *face_element;
  const PlyElement& vertex = header->elements[*vertex_element];
  const PlyElement& face = header->elements[*face_element];
  for (const char* axis : {"x", "y", "z"}) {
    const PlyProperty* coordinate = FindProperty(vertex, axis);
    if (coordinate == nullptr) {
      throw SceneError(file_name, vertex.line, std::string("vertex element has no property '") + axis + "'");
    }
    if (coordinate->list_count || coordinate->value.kind != PlyKind::kFloat) {
      throw SceneError(file_name, coordinate->line,
                       std::string("vertex property '") + axis + "' must be a float or double");
    }
  }
  const PlyProperty* indices = FindProperty(face, "vertex_indices");
  if (indices == nullptr) indices = FindProperty(face, "vertex_index");
  if (indices == nullptr) {
    throw SceneError(file_name, face.line, "face element has no list property 'vertex_indices'");
  }
  if (!indices->list_count || indices->value.kind == PlyKind::kFloat || indices->value.bytes != 4) {
    throw SceneError(file_name, indices->line,
                     "face property " + Quoted(indices->name) + " must be a list of int or uint indices");
  }
}

PlyHeader ParsePlyHeader(std::string_view content, std::string_view file_name) {
  LineScanner lines(content);
  std::string_view line;
  std::vector<std::string_view> tokens;
  PlyHeader header;
  // Tokens of the next header line; none at the end of the file.
  const auto next_line = [&]() {
    tokens.clear();
    if (lines.Next(&line)) SplitTokens(line, false, &tokens);
  };
  next_line();
  if (tokens.size() != 1 || tokens[0] != "ply") {
    throw SceneError(file_name, 1, "not a PLY file: the first line must be 'ply'");
  }
  next_line();
  if (tokens.size() != 3 || tokens[0] != "format") {
    throw SceneError(file_name, 2, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
  }
  if (tokens[1] == "ascii") {
    header.format = PlyFormat::kAscii;
  } else if (tokens[1] == "binary_little_endian") {
    header.format = PlyFormat::kBinaryLittleEndian;
  } else if (tokens[1] == "binary_big_endian") {
    header.format = PlyFormat::kBinaryBigEndian;
  } else {
    throw SceneError(file_name, 2, "unknown PLY format " + Quoted(tokens[1]));
  }

  while (lines.Next(&line)) {
    SplitTokens(line, false, &tokens);
    const int line_number = lines.line_number();
    if (tokens.empty()) throw SceneError(file_name, line_number, "blank line in the PLY header");
    const std::string_view keyword = tokens[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      header.body_offset = lines.offset();
      header.body_first_line = line_number + 1;
      CheckPlyElements(&header, file_name);
      return header;
    }
    if (keyword == "element") {
      const std::optional<int64_t> count = tokens.size() == 3 ? ParseInteger(tokens[2]) : std::nullopt;
      if (!count || *count < 0 || *count > std::numeric_limits<uint32_t>::max()) {
        throw SceneError(file_name, line_number, "expected 'element <name> <count>' with a count of 0 to 2^32 - 1");
      }
      header.elements.push_back({std::string(tokens[1]), *count, {}, line_number});
      continue;
    }
    if (keyword != "property") throw SceneError(file_name, line_number, "unknown PLY header keyword " + Quoted(keyword));
    if (header.elements.empty()) throw SceneError(file_name, line_number, "property before any element");
    PlyProperty property;
    property.line = line_number;
    const bool is_list = tokens.size() >= 2 && tokens[1] == "list";
    if (tokens.size() != (is_list ? 5u : 3u)) {
      throw SceneError(file_name, line_number,
                       "expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
    }
    const std::string_view type_name = tokens[is_list ? 3 : 1];
    const std::optional<PlyScalar> value = LookUpPlyScalar(type_name);
    if (!value) throw SceneError(file_name, line_number, "unknown PLY property type " + Quoted(type_name));
    property.value = *value;
    if (is_list) {
      property.list_count = LookUpPlyScalar(tokens[2]);
      if (!property.list_count || property.list_count->kind == PlyKind::kFloat) {
        throw SceneError(file_name, line_number, "list count type " + Quoted(tokens[2]) + " is not an integer type");
      }
    }
    property.name = std::string(tokens.back());
    header.elements.back().properties.push_back(std::move(property));
  }
  throw SceneError(file_name, lines.line_number(), "file ends before the PLY header's end_header line");
}

// Checks that the binary body holds every item the header declares, with list lengths
// that fit in the file, so CGAL never sizes a list from garbage.
// Returns the sum of the face element's list lengths.
uint64_t WalkBinaryPlyBody(const PlyHeader& header, std::string_view content, std::string_view file_name) {
  uint64_t face_list_items = 0;
  const bool big_endian = header.format == PlyFormat::kBinaryBigEndian;
  std::size_t offset = header.body_offset;
  const auto truncated = [&](const PlyElement& element, int64_t item) {
    return SceneError(file_name, "binary data ends in element " + Quoted(element.name) + " (item " +
                                     std::to_string(item + 1) + " of " + std::to_string(element.count) +
                                     "): the file is truncated");
  };
  for (const PlyElement& element : header.elements) {
    if (element.count == 0) continue;
    const bool is_face = &element == &header.elements[header.face_element];
    std::size_t fixed_bytes = 0;
    bool has_lists = false;
    for (const PlyProperty& property : element.properties) {
      has_lists = has_lists || property.list_count.has_value();
      fixed_bytes += static_cast<std::size_t>(property.value.bytes);
    }
    if (!has_lists) {
      const std::size_t available = content.size() - offset;
      if (static_cast<uint64_t>(element.count) > available / fixed_bytes) {
        throw truncated(element, static_cast<int64_t>(available / fixed_bytes));
      }
      offset += static_cast<std::size_t>(element.count) * fixed_bytes;
      continue;
    }
    for (int64_t item = 0; item < element.count; ++item) {
      for (const PlyProperty& property : element.properties) {
        uint64_t length = 1;
        if (property.list_count) {
          const std::size_t count_bytes = static_cast<std::size_t>(property.list_count->bytes);
          if (content.size() - offset < count_bytes) throw truncated(element, item);
          uint64_t raw = 0;
          for (std::size_t i = 0; i < count_bytes; ++i) {
            const std::size_t byte = big_endian ? i : count_bytes - 1 - i;
            raw = (raw << 8) | static_cast<unsigned char>(content[offset + byte]);
          }
          offset += count_bytes;
          const bool negative = property.list_count->kind == PlyKind::kSigned && (raw >> (8 * count_bytes - 1)) != 0;
          if (negative) {
            throw SceneError(file_name, "negative list length in element " + Quoted(element.name) + " (item " +
                                            std::to_string(item + 1) + ")");
          }
          length = raw;
          if (is_face) face_list_items += length;
        }
        const uint64_t bytes = length * static_cast<uint64_t>(property.value.bytes);
        if (content.size() - offset < bytes) throw truncated(element, item);
        offset += static_cast<std::size_t>(bytes);
      }
    }
  }
  return face_list_items;
}

// Reads whitespace-separated tokens across lines, keeping the line number. Tokens are
// cut from the line one at a time, so a body written on one huge line holds no list.
class TokenCursor {
 public:
  TokenCursor(std::string_view text, int first_line_number) : lines_(text, first_line_number) {}
  bool Next(std::string_view* token) {
    const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
    for (;;) {
      while (!rest_.empty() && is_space(rest_.front())) rest_.remove_prefix(1);
      if (!rest_.empty()) break;
      if (!lines_.Next(&rest_)) return false;
    }
    std::size_t end = 0;
    while (end < rest_.size() && !is_space(rest_[end])) ++end;
    *token = rest_.substr(0, end);
    rest_.remove_prefix(end);
    return true;
  }
  int line_number() const { return lines_.line_number(); }

 private:
  LineScanner lines_;
  std::string_view rest_;  // what is left of the current line
};

// Token of a PLY scalar as CGAL will read it; nullopt when it is not one.
std::optional<double> ParsePlyToken(std::string_view token, PlyScalar type) {
  if (type.kind == PlyKind::kFloat) {
    const std::optional<double> value = ParseDouble(token);
    if (!value || !IsFiniteFloat(*value)) return std::nullopt;
    return value;
  }
  const std::optional<int64_t> value = ParseInteger(token);
  if (!value) return std::nullopt;
  const int bits = 8 * type.bytes;
  const int64_t low = type.kind == PlyKind::kSigned ? -(int64_t{1} << (bits - 1)) : 0;
  const int64_t high = type.kind == PlyKind::kSigned ? (int64_t{1} << (bits - 1)) - 1 : (int64_t{1} << bits) - 1;
  if (*value < low || *value > high) return std::nullopt;
  return static_cast<double>(*value);
}

// Checks every token of an ASCII body against the header's types, with line numbers.
// Returns the sum of the face element's list lengths.
uint64_t WalkAsciiPlyBody(const PlyHeader& header, std::string_view content, std::string_view file_name) {
  TokenCursor cursor(content.substr(header.body_offset), header.body_first_line);
  std::string_view token;
  uint64_t face_list_items = 0;
  for (const PlyElement& element : header.elements) {
    const bool is_face = &element == &header.elements[header.face_element];
    for (int64_t item = 0; item < element.count; ++item) {
      const auto where = [&](const PlyProperty& property) {
        return " (element " + Quoted(element.name) + ", item " + std::to_string(item + 1) + " of " +
               std::to_string(element.count) + ", property " + Quoted(property.name) + ")";
      };
      const auto next = [&](const PlyProperty& property, PlyScalar type) {
        if (!cursor.Next(&token)) {
          throw SceneError(file_name, cursor.line_number(), "file ends too early" + where(property) + ": truncated?");
        }
        const std::optional<double> value = ParsePlyToken(token, type);
        if (!value) throw SceneError(file_name, cursor.line_number(), "bad value " + Quoted(token) + where(property));
        return *value;
      };
      for (const PlyProperty& property : element.properties) {
        const double length = property.list_count ? next(property, *property.list_count) : 1.0;
        if (length < 0) {
          throw SceneError(file_name, cursor.line_number(), "negative list length " + Quoted(token) + where(property));
        }
        if (is_face && property.list_count) face_list_items += static_cast<uint64_t>(length);
        for (int64_t i = 0; i < static_cast<int64_t>(length); ++i) next(property, property.value);
      }
    }
  }
  return face_list_items;
}

std::istringstream StreamOf(std::string text) {
  return std::istringstream(std::move(text), std::ios::in | std::ios::binary);
}

SoupSize ScanPly(std::string_view content, std::string_view file_name) {
  const PlyHeader header = ParsePlyHeader(content, file_name);
  const uint64_t indices = header.format == PlyFormat::kAscii ? WalkAsciiPlyBody(header, content, file_name)
                                                              : WalkBinaryPlyBody(header, content, file_name);
  return {header.elements[header.vertex_element].count, header.elements[header.face_element].count,
          static_cast<int64_t>(std::min<uint64_t>(indices, std::numeric_limits<int64_t>::max()))};
}

// The scan of each format, which checks the file before CGAL reads it.
SoupSize ScanObjectMesh(std::string_view extension, std::string_view content, std::string_view file_name) {
  if (extension == ".obj") return ScanObj(content, file_name, nullptr);
  if (extension == ".off") return ScanOff(content, file_name);
  return ScanPly(content, file_name);
}

PolygonSoup ReadWithCgal(std::string_view extension, std::string_view content, std::string_view file_name) {
  PolygonSoup soup;
  const auto quiet = CGAL::parameters::verbose(false);
  bool ok = false;
  SoupSize expected;
  if (extension == ".obj") {
    std::string text;
    expected = ScanObj(content, file_name, &text);
    std::istringstream stream = StreamOf(std::move(text));
    ok = CGAL::IO::read_OBJ(stream, soup.points, soup.polygons, quiet);
  } else if (extension == ".off") {
    expected = ScanOff(content, file_name);
    std::istringstream stream = StreamOf(std::string(content));
    ok = CGAL::IO::read_OFF(stream, soup.points, soup.polygons, quiet);
  } else {
    expected = ScanPly(content, file_name);
    std::istringstream stream = StreamOf(std::string(content));
    ok = CGAL::IO::read_PLY(stream, soup.points, soup.polygons, quiet);
  }
  if (!ok || static_cast<int64_t>(soup.points.size()) != expected.points ||
      static_cast<int64_t>(soup.polygons.size()) != expected.polygons) {
    throw SceneError(file_name, "CGAL's reader could not read the file");
  }
  return soup;
}

// What every format must satisfy; the scans above give line numbers for most of it, this
// catches the rest (binary PLY values) and is the invariant the triangulation relies on.
void CheckSoup(const PolygonSoup& soup, std::string_view file_name) {
  if (soup.points.size() > std::numeric_limits<uint32_t>::max()) {
    throw SceneError(file_name, std::to_string(soup.points.size()) + " vertices; at most 2^32 - 1 are supported");
  }
  if (soup.polygons.empty()) throw SceneError(file_name, "no faces: nothing to render");
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Point3& p = soup.points[i];
    if (!IsFiniteFloat(p.x()) || !IsFiniteFloat(p.y()) || !IsFiniteFloat(p.z())) {
      throw SceneError(file_name, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const Polygon& polygon = soup.polygons[f];
    if (polygon.size() < 3) {
      throw SceneError(file_name, "face " + std::to_string(f) + " has " + std::to_string(polygon.size()) +
                                      " vertices; at least 3 are needed");
    }
    for (std::size_t index : polygon) {
      if (index >= soup.points.size()) {
        throw SceneError(file_name, "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) +
                                        "; the file has " + std::to_string(soup.points.size()) + " vertices");
      }
    }
  }
}

// Newell's normal of a polygon: along its right-hand winding, twice its area long when planar.
Kernel::Vector_3 NewellNormal(const std::vector<Point3>& points, const Polygon& polygon) {
  double nx = 0.0, ny = 0.0, nz = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point3& a = points[polygon[i]];
    const Point3& b = points[polygon[(i + 1) % polygon.size()]];
    nx += (a.y() - b.y()) * (a.z() + b.z());
    ny += (a.z() - b.z()) * (a.x() + b.x());
    nz += (a.x() - b.x()) * (a.y() + b.y());
  }
  return {nx, ny, nz};
}

Kernel::Vector_3 TriangleNormal(const std::vector<Point3>& points, std::size_t a, std::size_t b, std::size_t c) {
  return CGAL::cross_product(points[b] - points[a], points[c] - points[a]);
}

// Splits a quad along the diagonal whose two triangles agree best (a concave quad has only
// one diagonal inside it; CGAL's triangulate_faces uses the same rule).
void TriangulateQuad(const std::vector<Point3>& points, const Polygon& quad, std::vector<std::array<uint32_t, 3>>* out) {
  const auto index = [&quad](std::size_t i) { return static_cast<uint32_t>(quad[i]); };
  const double along_02 = TriangleNormal(points, quad[0], quad[1], quad[2]) * TriangleNormal(points, quad[0], quad[2], quad[3]);
  const double along_13 = TriangleNormal(points, quad[1], quad[2], quad[3]) * TriangleNormal(points, quad[1], quad[3], quad[0]);
  if (along_02 >= along_13) {
    out->push_back({index(0), index(1), index(2)});
    out->push_back({index(0), index(2), index(3)});
  } else {
    out->push_back({index(1), index(2), index(3)});
    out->push_back({index(1), index(3), index(0)});
  }
}

// A 2-D constrained Delaunay triangulation in the polygon's own plane. The
// No_constraint_intersection_tag makes a self-crossing outline throw: CGAL 5.5's
// triangulate_faces uses Exact_intersections_tag, which with an inexact kernel can cascade
// intersection constructions without end (a fuzzed OBJ face hung it).
using ProjectionTraits = CGAL::Projection_traits_3<Kernel>;
using CdtVertexBase = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, ProjectionTraits>;
using CdtInsideInfo = CGAL::Triangulation_face_base_with_info_2<bool, ProjectionTraits>;  // true: inside
using CdtFaceBase = CGAL::Constrained_triangulation_face_base_2<ProjectionTraits, CdtInsideInfo>;
using CdtDataStructure = CGAL::Triangulation_data_structure_2<CdtVertexBase, CdtFaceBase>;
using PolygonCdt =
    CGAL::Constrained_Delaunay_triangulation_2<ProjectionTraits, CdtDataStructure, CGAL::No_constraint_intersection_tag>;

// Appends the triangles of a simple polygon, wound like it. False, with nothing appended,
// when the polygon has no plane (repeated or collinear corners) or is not simple.
bool TriangulatePolygon(const std::vector<Point3>& points, const Polygon& polygon,
                        std::vector<std::array<uint32_t, 3>>* out) {
  const Kernel::Vector_3 normal = NewellNormal(points, polygon);
  if (normal == CGAL::NULL_VECTOR) return false;
  if (polygon.size() == 4) {
    TriangulateQuad(points, polygon, out);
    return true;
  }
  PolygonCdt cdt{ProjectionTraits(normal)};
  try {
    PolygonCdt::Vertex_handle first;
    PolygonCdt::Vertex_handle previous;
    for (std::size_t index : polygon) {
      const PolygonCdt::Vertex_handle v = cdt.insert(points[index]);
      v->info() = static_cast<uint32_t>(index);
      if (first == nullptr) first = v;
      if (previous != nullptr && previous != v) cdt.insert_constraint(previous, v);
      previous = v;
    }
    if (previous != first) cdt.insert_constraint(previous, first);
  } catch (const PolygonCdt::Intersection_of_constraints_exception&) {
    return false;
  }
  if (cdt.dimension() != 2 || cdt.number_of_vertices() != polygon.size()) return false;

  // Faces reachable from the infinite face without crossing the outline are outside.
  for (const PolygonCdt::Face_handle face : cdt.all_face_handles()) face->info() = true;
  std::vector<PolygonCdt::Face_handle> stack = {cdt.infinite_face()};
  while (!stack.empty()) {
    const PolygonCdt::Face_handle face = stack.back();
    stack.pop_back();
    if (!face->info()) continue;
    face->info() = false;
    for (int i = 0; i < 3; ++i) {
      if (!cdt.is_constrained(PolygonCdt::Edge(face, i))) stack.push_back(face->neighbor(i));
    }
  }
  std::size_t inside = 0;
  for (const PolygonCdt::Face_handle face : cdt.finite_face_handles()) inside += face->info() ? 1 : 0;
  // A simple polygon of n corners has n - 2 triangles; anything else touched itself.
  if (inside != polygon.size() - 2) return false;
  for (const PolygonCdt::Face_handle face : cdt.finite_face_handles()) {
    if (!face->info()) continue;
    std::array<uint32_t, 3> t = {face->vertex(0)->info(), face->vertex(1)->info(), face->vertex(2)->info()};
    if (TriangleNormal(points, t[0], t[1], t[2]) * normal < 0.0) std::swap(t[1], t[2]);
    out->push_back(t);
  }
  return true;
}

// Triangles of each polygon, wound like the polygon; polygons are triangulated one by one,
// so a soup that is not a manifold (common in exported models) needs no repair and no
// polygon is re-oriented.
TriangleMesh MeshFromSoup(const PolygonSoup& soup) {
  TriangleMesh mesh;
  mesh.vertices_m.reserve(soup.points.size());
  for (const Point3& p : soup.points) {
    mesh.vertices_m.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  std::size_t triangle_count = 0;
  for (const Polygon& polygon : soup.polygons) triangle_count += polygon.size() - 2;
  mesh.triangles.reserve(triangle_count);

  for (const Polygon& polygon : soup.polygons) {
    const auto corner = [&polygon](std::size_t i) { return static_cast<uint32_t>(polygon[i]); };
    if (polygon.size() == 3) {
      mesh.triangles.push_back({corner(0), corner(1), corner(2)});
      continue;
    }
    // A degenerate or self-touching polygon has no proper triangulation; it is fanned, and
    // its zero-area or overlapping triangles keep the file's geometry as it was.
    if (!TriangulatePolygon(soup.points, polygon, &mesh.triangles)) {
      for (std::size_t i = 1; i + 1 < polygon.size(); ++i) mesh.triangles.push_back({corner(0), corner(i), corner(i + 1)});
    }
  }
  return mesh;
}

}  // namespace

namespace {

std::string CheckedMeshExtension(std::string_view content, std::string_view file_name) {
  std::string extension = LowercaseExtension(file_name);
  if (extension != ".obj" && extension != ".ply" && extension != ".off") {
    throw SceneError(file_name, "unsupported object mesh extension " + Quoted(extension) +
                                    "; supported: .obj, .ply, .off");
  }
  if (IsBlank(content)) throw SceneError(file_name, "empty file");
  return extension;
}

}  // namespace

ObjectMeshSize MeasureObjectMesh(std::string_view content, std::string_view file_name) {
  const std::string extension = CheckedMeshExtension(content, file_name);
  const SoupSize size = ScanObjectMesh(extension, content, file_name);
  ObjectMeshSize out;
  out.points = static_cast<uint64_t>(size.points);
  out.polygons = static_cast<uint64_t>(size.polygons);
  out.corners = static_cast<uint64_t>(size.indices);
  return out;
}

TriangleMesh ParseObjectMesh(std::string_view content, std::string_view file_name) {
  const std::string extension = CheckedMeshExtension(content, file_name);
  try {
    const PolygonSoup soup = ReadWithCgal(extension, content, file_name);
    CheckSoup(soup, file_name);
    return MeshFromSoup(soup);
  } catch (const SceneError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // CGAL reports failed preconditions with exceptions; they mean the file is unusable.
    throw SceneError(file_name, std::string("could not be read: ") + e.what());
  }
}

}  // namespace bathyray
