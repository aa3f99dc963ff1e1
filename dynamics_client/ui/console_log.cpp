#include "dynamics_client/ui/console_log.h"

#include <cstdio>
#include <stdexcept>

namespace bathyray {
namespace {

std::string CsvQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  out += '"';
  return out;
}

}  // namespace

std::string ConsoleLogCsvRow(const v1::LogEntry& entry) {
  char head[96];
  std::snprintf(head, sizeof(head), "%.3f,%.3f,%u,", entry.t_s(), entry.wall_unix_s(), entry.id());
  std::string row = head;
  row += entry.kind();
  row += ',';
  row += std::to_string(entry.comment_on());
  row += ',';
  row += CsvQuoted(entry.message());
  row += '\n';
  return row;
}

ConsoleLogFile::ConsoleLogFile(const std::string& path) : file_(path) {
  if (!file_) throw std::runtime_error(path + ": cannot write");
  file_ << kConsoleLogCsvHeader;
}

void ConsoleLogFile::Append(const v1::LogEntry& entry) {
  if (!file_.is_open()) return;
  file_ << ConsoleLogCsvRow(entry);
  file_.flush();
}

}  // namespace bathyray
