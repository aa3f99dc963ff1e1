// The address a dynamics client's own server listens on (--control-port, --ui-port):
// "PORT" means 127.0.0.1:PORT (loopback only); "HOST:PORT" as given; port 0 picks a
// free port.
#pragma once

#include <string>

namespace bathyray {

// "5000" -> "127.0.0.1:5000"; "0.0.0.0:5000" unchanged. Throws std::invalid_argument
// naming `flag` for an empty value, an empty host or a port outside 0..65535.
std::string ListenAddress(const std::string& value, const std::string& flag);

}  // namespace bathyray
