#include "proto/number_text.h"

#include <charconv>
#include <cstdio>

namespace bathyray {
namespace {

template <typename Float>
std::string ShortestText(Float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::string ExactNumber(double value) { return ShortestText(value); }

std::string ExactNumber(float value) { return ShortestText(value); }

std::string MessageNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

}  // namespace bathyray
