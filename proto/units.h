// Angle units. Radians everywhere inside; degrees only where a human types them
// (scenario files, the CLI), converted at that edge with kDegToRad. Pi itself is
// std::numbers::pi. Expressions written as `deg * pi / 180` round differently from
// `deg * kDegToRad`: keep each one as written where its output must stay byte-identical.
#pragma once

#include <numbers>

namespace bathyray {

// Radians per degree, pi / 180 rounded once.
inline constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace bathyray
