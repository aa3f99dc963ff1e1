#include "dynamics_client/output/csv_writer.h"

#include <charconv>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace bathyray {

CsvWriter::CsvWriter(const std::string& path, std::string_view header) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  }
  row_.reserve(256);
  std::fwrite(header.data(), 1, header.size(), file_);
  std::fputc('\n', file_);
}

CsvWriter::~CsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvWriter::Separator() {
  if (!row_.empty()) row_.push_back(',');
}

CsvWriter& CsvWriter::Add(double value) {
  Separator();
  if (value == 0.0) value = 0.0;  // no "-0" in the logs
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  row_.append(buffer, result.ptr);
  return *this;
}

CsvWriter& CsvWriter::Add(uint64_t value) {
  Separator();
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  row_.append(buffer, result.ptr);
  return *this;
}

CsvWriter& CsvWriter::Add(std::string_view text) {
  Separator();
  row_.append(text);
  return *this;
}

void CsvWriter::EndRow() {
  row_.push_back('\n');
  std::fwrite(row_.data(), 1, row_.size(), file_);
  row_.clear();
}

void CsvWriter::Close() {
  if (file_ == nullptr) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace bathyray
