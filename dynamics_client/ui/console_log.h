// The console's black box: its log entries as CSV (t_s,wall_unix_s,id,kind,comment_on,
// message), written to console_log.csv as they happen (ConsoleLogFile) and rebuilt from
// the kept entries for /api/log.csv (ConsoleModel::LogCsv). Both use ConsoleLogCsvRow, so
// the file and the download are the same bytes.
//
// Thread safety: none; ConsoleModel calls it under its mutex.
#pragma once

#include <fstream>
#include <string>

#include "bathyray/v1/console.pb.h"

namespace bathyray {

// The header line, newline included.
inline constexpr const char* kConsoleLogCsvHeader = "t_s,wall_unix_s,id,kind,comment_on,message\n";

// One entry's line, newline included: times with 3 decimals, the message quoted with inner
// quotes doubled and line breaks as spaces.
std::string ConsoleLogCsvRow(const v1::LogEntry& entry);

class ConsoleLogFile {
 public:
  ConsoleLogFile() = default;  // writes nothing
  // Creates `path` with the header. Throws std::runtime_error "PATH: cannot write".
  explicit ConsoleLogFile(const std::string& path);

  // Appends the entry's line and flushes (the black box survives a crash).
  void Append(const v1::LogEntry& entry);

 private:
  std::ofstream file_;
};

}  // namespace bathyray
