#include "dynamics_client/import/import_report.h"

#include <sstream>

namespace bathyray {

std::string SourceLocation(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

std::string Quoted(const std::string& s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  out.append(s);
  out.push_back('\'');
  return out;
}

void ImportReport::NotMapped(const std::string& file, int line, const std::string& field,
                             const std::string& message) {
  notes_.push_back({ImportNote::Kind::kNotMapped, file, line, field, message});
}

void ImportReport::Assume(const std::string& file, int line, const std::string& field,
                          const std::string& message) {
  notes_.push_back({ImportNote::Kind::kAssumption, file, line, field, message});
}

bool ImportReport::Mentions(const std::string& field) const {
  for (const ImportNote& n : notes_) {
    if (n.field == field) return true;
  }
  return false;
}

std::string ImportReport::Format() const {
  std::ostringstream os;
  for (const auto kind : {ImportNote::Kind::kNotMapped, ImportNote::Kind::kAssumption}) {
    int count = 0;
    for (const ImportNote& n : notes_) count += n.kind == kind ? 1 : 0;
    os << (kind == ImportNote::Kind::kNotMapped ? "Not mapped" : "Assumptions") << " (" << count
       << "):\n";
    for (const ImportNote& n : notes_) {
      if (n.kind != kind) continue;
      os << "  " << SourceLocation(n.file, n.line) << ": " << n.field << ": " << n.message << "\n";
    }
  }
  return os.str();
}

}  // namespace bathyray
