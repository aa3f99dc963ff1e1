// Input checks shared by the guidance files: each throws std::invalid_argument
// "FIELD must be ..., got VALUE" naming the field path and the offending value.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace bathyray::guidance_checks {

[[noreturn]] inline void FailValue(std::string_view field, std::string_view what, double value) {
  std::ostringstream message;
  message << field << what << value;
  throw std::invalid_argument(message.str());
}

inline void RequireFinite(double value, std::string_view field) {
  if (!std::isfinite(value)) FailValue(field, " must be finite, got ", value);
}

inline void RequireNonNegative(double value, std::string_view field) {
  if (!std::isfinite(value) || value < 0.0) {
    FailValue(field, " must be finite and >= 0, got ", value);
  }
}

inline void RequirePositive(double value, std::string_view field) {
  if (!std::isfinite(value) || value <= 0.0) FailValue(field, " must be finite and > 0, got ", value);
}

}  // namespace bathyray::guidance_checks
