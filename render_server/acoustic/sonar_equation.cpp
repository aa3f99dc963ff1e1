#include "render_server/acoustic/sonar_equation.h"

#include <array>
#include <string>
#include <utility>

#include "proto/text_scan.h"

namespace bathyray {

std::optional<TvgMode> ParseTvgMode(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, TvgMode>, 4> kNames = {{
      {"off", TvgMode::kOff},
      {"20log", TvgMode::k20LogR},
      {"30log", TvgMode::k30LogR},
      {"40log", TvgMode::k40LogRPlusAlpha},
  }};
  const std::string lower = ToLowerAscii(name);
  for (const auto& [mode_name, mode] : kNames) {
    if (lower == mode_name) return mode;
  }
  return std::nullopt;
}

}  // namespace bathyray
