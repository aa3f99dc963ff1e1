// What an import carried over and what it could not: every value of a NEPTUNE or
// SubSim file that has no Bathyray counterpart, or that needed an assumption, is
// recorded here with its file, line and field, printed by `dynamics_client import` and
// written to DIR/import_report.txt. Nothing is dropped without a note.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "proto/checks.h"

namespace bathyray {

struct ImportNote {
  enum class Kind {
    // A value with no Bathyray counterpart: it does not reach the converted files.
    kNotMapped,
    // A value Bathyray needs that the source does not give, or a reading of an
    // ambiguous source value: the converted files hold the stated choice.
    kAssumption,
  };
  Kind kind = Kind::kNotMapped;
  std::string file;
  int line = 0;  // 1-based; 0 when the note concerns the whole file
  std::string field;
  std::string message;
};

class ImportReport {
 public:
  void NotMapped(const std::string& file, int line, const std::string& field,
                 const std::string& message);
  void Assume(const std::string& file, int line, const std::string& field,
              const std::string& message);
  // "FILE:LINE: FIELD: MESSAGE" per note, grouped as "not mapped" then "assumptions".
  std::string Format() const;
  const std::vector<ImportNote>& notes() const { return notes_; }
  // True when some note's field equals `field` (tests and callers use it to check
  // that a value was reported).
  bool Mentions(const std::string& field) const;

 private:
  std::vector<ImportNote> notes_;
};

// "file:line" (or "file" when line is 0), the prefix of import errors and notes.
std::string SourceLocation(const std::string& file, int line);

// Throws std::runtime_error "FILE:LINE: " and the parts (streamed as Throw in
// proto/checks.h streams them), the form of every import error.
template <typename... Parts>
[[noreturn]] void ThrowImportError(const std::string& file, int line, const Parts&... parts) {
  Throw<std::runtime_error>(SourceLocation(file, line), ": ", parts...);
}

// 's' in single quotes, for messages.
std::string Quoted(const std::string& s);

}  // namespace bathyray
