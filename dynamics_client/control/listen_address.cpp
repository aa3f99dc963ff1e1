#include "dynamics_client/control/listen_address.h"

#include <stdexcept>

namespace bathyray {

std::string ListenAddress(const std::string& value, const std::string& flag) {
  if (value.empty()) throw std::invalid_argument(flag + ": empty value");
  const size_t colon = value.rfind(':');
  const std::string host = colon == std::string::npos ? "127.0.0.1" : value.substr(0, colon);
  const std::string port = colon == std::string::npos ? value : value.substr(colon + 1);
  size_t used = 0;
  long number = -1;
  try {
    number = std::stol(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != port.size() || number < 0 || number > 65535 || host.empty()) {
    throw std::invalid_argument(flag + ": expected PORT or HOST:PORT with PORT in 0..65535, got '" +
                                value + "'");
  }
  return host + ":" + port;
}

}  // namespace bathyray
