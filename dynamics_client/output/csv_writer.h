// Plain CSV output with shortest round-trip number formatting, so files are exact
// and identical whichever render server produced them.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace bathyray {

class CsvWriter {
 public:
  // Opens (truncates) path and writes the header line. Throws std::runtime_error.
  CsvWriter(const std::string& path, std::string_view header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  CsvWriter& Add(double value);
  CsvWriter& Add(uint64_t value);
  CsvWriter& Add(std::string_view text);
  void EndRow();
  // Flushes and closes; throws std::runtime_error if any write failed.
  void Close();

 private:
  void Separator();
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string row_;
};

}  // namespace bathyray
