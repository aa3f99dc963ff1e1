#include "dynamics_client/ui/name_units.h"

#include <algorithm>

namespace bathyray {

std::string_view UnitOfName(std::string_view name) {
  const size_t underscore = name.rfind('_');
  if (underscore == std::string_view::npos || underscore + 1 >= name.size()) return {};
  const std::string_view suffix = name.substr(underscore + 1);
  const auto it = std::find(kNameUnits.begin(), kNameUnits.end(), suffix);
  return it == kNameUnits.end() ? std::string_view() : *it;
}

}  // namespace bathyray
