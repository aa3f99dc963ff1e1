#include "proto/checks.h"

#include <cmath>

namespace bathyray {

void Require(bool holds, double value, std::string_view field, std::string_view rule,
             CheckWording wording) {
  if (!holds) throw std::invalid_argument(CheckMessage(field, rule, value, wording));
}

double RequireFinite(double value, std::string_view field, CheckWording wording) {
  Require(std::isfinite(value), value, field, "must be finite", wording);
  return value;
}

double RequirePositive(double value, std::string_view field, CheckWording wording) {
  Require(std::isfinite(value) && value > 0.0, value, field, "must be finite and > 0", wording);
  return value;
}

double RequireNonNegative(double value, std::string_view field, CheckWording wording) {
  Require(std::isfinite(value) && value >= 0.0, value, field, "must be finite and >= 0", wording);
  return value;
}

double RequireInRange(double value, double low, double high, std::string_view field,
                      CheckWording wording) {
  if (value >= low && value <= high) return value;
  const auto bound = [wording](double b) {
    return wording == CheckWording::kValueIs ? ExactNumber(b) : MessageNumber(b);
  };
  std::string rule = "must be in [";
  rule += bound(low);
  rule += ", ";
  rule += bound(high);
  rule += ']';
  Require(false, value, field, rule, wording);
  return value;
}

}  // namespace bathyray
