#include "proto/seabed_material.h"

#include <array>
#include <string>
#include <utility>

#include "proto/text_scan.h"

namespace bathyray {
namespace {

constexpr std::array<std::pair<SeabedMaterial, std::string_view>, 5> kMaterialNames = {{
    {SeabedMaterial::kMud, "mud"},
    {SeabedMaterial::kSand, "sand"},
    {SeabedMaterial::kGravel, "gravel"},
    {SeabedMaterial::kRock, "rock"},
    {SeabedMaterial::kObject, "object"},
}};

// Names of man-made objects' materials: all scatter as a hard target ("object").
constexpr std::array<std::string_view, 8> kObjectMaterialNames = {
    "steel", "iron", "aluminium", "metal", "concrete", "rubber", "plastic", "wood"};

}  // namespace

std::optional<SeabedMaterial> ParseSeabedMaterial(std::string_view name) {
  if (name.empty()) return SeabedMaterial::kSand;
  const std::string lower = ToLowerAscii(name);
  for (const auto& [material, material_name] : kMaterialNames) {
    if (lower == material_name) return material;
  }
  for (std::string_view object_name : kObjectMaterialNames) {
    if (lower == object_name) return SeabedMaterial::kObject;
  }
  return std::nullopt;
}

std::string KnownMaterialNames() {
  std::string names;
  for (const auto& [material, material_name] : kMaterialNames) {
    names += names.empty() ? "" : ", ";
    names += material_name;
  }
  for (std::string_view object_name : kObjectMaterialNames) {
    names += ", ";
    names += object_name;
  }
  return names;
}

std::string_view MaterialName(SeabedMaterial material) {
  for (const auto& [candidate, name] : kMaterialNames) {
    if (candidate == material) return name;
  }
  return "sand";
}

}  // namespace bathyray
