// Units written into names (house style: depth_m, yaw_rad, u_mps): the unit of a CSV
// column or proto field is the suffix after its last '_' when that suffix is one of
// kNameUnits; otherwise the value has no unit (flags, counts, names).
#pragma once

#include <array>
#include <string_view>

namespace bathyray {

inline constexpr std::array<std::string_view, 14> kNameUnits = {
    "m", "mps", "mps2", "rad", "radps", "s", "pa", "hz", "db", "m2", "kgpm3", "deg", "rpm", "n"};

// "depth_m" -> "m", "nu_B" -> "", "valid" -> "".
std::string_view UnitOfName(std::string_view name);

}  // namespace bathyray
