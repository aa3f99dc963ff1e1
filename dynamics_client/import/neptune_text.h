// NEPTUNE's own file language (seed 001, Figs. 5-7: URIS.UUV, URIS.DYN, URIS.MON):
//   key <v1 v2 ...>              a value group closes on the line it opens
//   key <name><  ...  >          a named block: values, then statements up to '>'
//   key<  <file.wrl> ... >       a block whose first item is an anonymous value
//   Mf <r1 ...> r2 ... r6>       a 6x6 matrix printed with its first row closed early:
//                                numbers after a value continue it up to a lone '>'
// Several statements may share a line (CTf <..> CTb <..>). A '<' opened after '<' before
// any '>' starts a block, otherwise a value group.
// Thread safety: pure functions.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace bathyray {

struct NeptuneValue {
  int line = 0;
  std::vector<std::string> words;
};

struct NeptuneEntry {
  std::string key;  // "" for an anonymous value inside a block
  int line = 0;
  std::vector<NeptuneValue> values;
  bool has_block = false;
  int block_end_line = 0;
  std::vector<NeptuneEntry> block;
};

// Throws std::runtime_error "FILE:LINE: ..." for a '<' never closed ("missing '>'"), a
// stray '>', text where a key is expected, or a block not closed by the end of the file.
std::vector<NeptuneEntry> ParseNeptuneText(const std::string& text, const std::string& file);

// Typed reads of an entry's values; throw std::runtime_error "FILE:LINE: KEY: ..." for a
// wrong count of values/words or a word that is not a finite number.
double NeptuneNumber(const NeptuneEntry& entry, const std::string& file);
std::vector<double> NeptuneNumbers(const NeptuneEntry& entry, size_t count,
                                   const std::string& file);
// The single word of the entry's first value (file names, sensor and motor names).
std::string NeptuneWord(const NeptuneEntry& entry, const std::string& file);

// Throws "FILE:LINE: unknown key 'K' in CONTEXT (known: ...)" unless key is in known.
void CheckNeptuneKey(const NeptuneEntry& entry, const std::vector<std::string>& known,
                     const std::string& context, const std::string& file);

}  // namespace bathyray
