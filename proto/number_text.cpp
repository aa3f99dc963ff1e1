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

std::string MessageNumbers(std::initializer_list<double> values) {
  std::string text = "[";
  for (const double value : values) {
    if (text.size() > 1) text += ", ";
    text += MessageNumber(value);
  }
  text += ']';
  return text;
}

}  // namespace bathyray
