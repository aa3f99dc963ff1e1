// Line and token scanning shared by the text scene readers (.asc, .xyz/.csv, .obj, .off,
// ASCII .ply), so that they split lines, parse numbers and quote bad tokens the same way.
// Everything works on views of the caller's text; nothing here allocates except the token
// vector growing. Thread safety: pure functions; a LineScanner belongs to one thread.
// Nothing here throws.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bathyray {

// Default cap of SplitTokens: more words than any line of our formats needs (an ESRI row
// passes its own ncols).
inline constexpr std::size_t kMaxTokensPerLine = 1u << 16;

// Walks a text line by line. A line ends at '\n'; a trailing '\r' is dropped (CRLF files).
class LineScanner {
 public:
  // first_line_number: the number of the text's first line (a sub-text such as the body
  // of a PLY file keeps the whole file's numbering).
  explicit LineScanner(std::string_view text, int first_line_number = 1)
      : text_(text), line_number_(first_line_number - 1) {}

  // Stores the next line in *line; false at the end of the text.
  bool Next(std::string_view* line);
  // Number of the line Next returned last. At the end of the text it stays on the last
  // line, which is where a "file ends too early" error points.
  int line_number() const { return line_number_; }
  // Byte offset of the line Next returns next.
  std::size_t offset() const { return offset_; }

 private:
  std::string_view text_;
  std::size_t offset_ = 0;
  int line_number_ = 0;
};

// Replaces *tokens with the tokens of line, split at spaces, tabs, vertical whitespace and,
// when split_at_commas, commas. Empty tokens are skipped. At most max_tokens + 1 tokens
// are kept, so a caller that expects max_tokens can tell "too many" without holding a
// token for every word of a hostile line (a one-line file of 10^8 values).
void SplitTokens(std::string_view line, bool split_at_commas, std::vector<std::string_view>* tokens,
                 std::size_t max_tokens = kMaxTokensPerLine);

// line up to its first '#'.
std::string_view StripComment(std::string_view line);

// True when line holds only whitespace.
bool IsBlank(std::string_view line);

// The whole token as a number; nullopt when any character is left over. ParseDouble
// accepts a leading '+' and the nan/inf spellings of std::from_chars: callers reject
// non-finite values with their own message.
std::optional<double> ParseDouble(std::string_view token);
std::optional<int64_t> ParseInteger(std::string_view token);

// token in single quotes for an error message: cut to 40 characters, bytes that are not
// printable ASCII shown as '?' (binary garbage must not reach a status message raw).
std::string Quoted(std::string_view token);

// value with up to 9 significant digits ("30", "-0.125", "1e+08").
std::string FormatNumber(double value);

// ASCII lower-case copy of text.
std::string ToLowerAscii(std::string_view text);

// Lower-case extension of a file name, with its dot: "Reef.OBJ" -> ".obj"; "" when none.
std::string LowercaseExtension(std::string_view file_name);

}  // namespace bathyray
