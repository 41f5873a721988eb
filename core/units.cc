#include "core/units.h"

#include <array>
#include <vector>

namespace heliadapt {
namespace {

// Each quantity's SI unit first.
constexpr std::array<Unit, 13> kUnits = {{
    {"m", "m", 1.0},
    {"ft", "m", kFoot_m},
    {"m/s", "m/s", 1.0},
    {"ft/s", "m/s", kFoot_m},
    {"kn", "m/s", 1852.0 / 3600.0},
    {"km/h", "m/s", 1.0 / 3.6},
    {"rad", "rad", 1.0},
    {"deg", "rad", kDegree_rad},
    {"rad/s", "rad/s", 1.0},
    {"deg/s", "rad/s", kDegree_rad},
    {"rpm", "rad/s", 2.0 * std::numbers::pi / 60.0},
    {"s", "s", 1.0},
    {"1", "1", 1.0},
}};

}  // namespace

const Unit* FindUnit(std::string_view name) {
  for (const Unit& unit : kUnits) {
    if (unit.name == name) return &unit;
  }
  return nullptr;
}

std::string UnitNames(std::string_view si_unit, std::string_view last_separator) {
  std::vector<std::string_view> names;
  for (const Unit& unit : kUnits) {
    if (si_unit.empty() || unit.si_unit == si_unit) names.push_back(unit.name);
  }
  std::string joined;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) joined += i + 1 == names.size() ? last_separator : std::string_view(", ");
    joined += names[i];
  }
  return joined;
}

}  // namespace heliadapt
