// Input checks shared by every target: ThrowInvalidArgument throws std::invalid_argument
// whose message is the parts streamed together (file or field path, what is wrong, the
// value), numbers with 10 significant digits.
#pragma once

#include <sstream>
#include <stdexcept>

namespace bathyray {

template <typename... Parts>
[[noreturn]] void ThrowInvalidArgument(const Parts&... parts) {
  std::ostringstream os;
  os.precision(10);
  (os << ... << parts);
  throw std::invalid_argument(os.str());
}

}  // namespace bathyray
