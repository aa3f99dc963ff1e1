// Input checks shared by every target.
//
// Throw<E>(parts...) throws E (std::invalid_argument unless named; any exception made from
// a std::string) whose message is the parts streamed together: the file or field path,
// what is wrong, the value; numbers with 10 significant digits (MessageNumber).
// ThrowInvalidArgument is Throw<std::invalid_argument>. Each caller keeps its exception
// type: bad input is std::invalid_argument, a file that cannot be read or a run that cannot
// start std::runtime_error, and callers catch them apart.
//
// The Require checks throw std::invalid_argument naming the field and the value refused,
// in the wording its callers have always used (CheckWording):
//   kGotValue  "FIELD must be finite and > 0, got VALUE"   VALUE with 10 significant digits
//   kValueIs   "FIELD = VALUE: must be finite and > 0"     VALUE as ExactNumber
// RequireFinite: finite. RequirePositive: finite and > 0. RequireNonNegative: finite and
// >= 0. RequireInRange: in [low, high] (NaN is not). Each returns the value it passed.
// Require: the caller's condition and rule. CheckMessage is the message alone, for
// validators that return it (in a status).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "proto/number_text.h"

namespace bathyray {

template <typename... Parts>
std::string MessageText(const Parts&... parts) {
  std::ostringstream os;
  os.precision(10);
  (os << ... << parts);
  return os.str();
}

template <typename Exception = std::invalid_argument, typename... Parts>
[[noreturn]] void Throw(const Parts&... parts) {
  throw Exception(MessageText(parts...));
}

template <typename... Parts>
[[noreturn]] void ThrowInvalidArgument(const Parts&... parts) {
  Throw<std::invalid_argument>(parts...);
}

enum class CheckWording { kGotValue, kValueIs };

// rule is what the value must be: "must be finite", "must be in (0, pi/2)".
template <typename T>
std::string CheckMessage(std::string_view field, std::string_view rule, const T& value,
                         CheckWording wording = CheckWording::kGotValue) {
  if (wording == CheckWording::kValueIs) {
    return MessageText(field, " = ", ExactNumber(static_cast<double>(value)), ": ", rule);
  }
  return MessageText(field, " ", rule, ", got ", value);
}

void Require(bool holds, double value, std::string_view field, std::string_view rule,
             CheckWording wording = CheckWording::kGotValue);
double RequireFinite(double value, std::string_view field,
                     CheckWording wording = CheckWording::kGotValue);
double RequirePositive(double value, std::string_view field,
                       CheckWording wording = CheckWording::kGotValue);
double RequireNonNegative(double value, std::string_view field,
                          CheckWording wording = CheckWording::kGotValue);
// Rule "must be in [LOW, HIGH]", the bounds written as the wording writes VALUE.
double RequireInRange(double value, double low, double high, std::string_view field,
                      CheckWording wording = CheckWording::kGotValue);

}  // namespace bathyray
