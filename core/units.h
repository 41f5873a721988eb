#pragma once
// The units a configuration may name (trim quantities {value: V, unit: U}, command signals,
// plot axes) and their conversion to SI. One table for the whole program, so that a unit
// accepted in one section is accepted, with the same factor, in every other.
//
// Conversion: value_SI = to_si * value_in_unit. The quantity a unit measures is named by its SI
// unit: m (length), m/s (speed), rad (angle), rad/s (angular rate), s (time), 1 (dimensionless).
// Factors: ft = 0.3048 m and kn = 1852 m / 3600 s exactly, by definition; km/h = 1 / 3.6 m/s;
// deg = pi / 180 rad; rpm = 2 pi / 60 rad/s.

#include <numbers>
#include <string>
#include <string_view>

namespace heliadapt {

inline constexpr double kFoot_m = 0.3048;
inline constexpr double kDegree_rad = std::numbers::pi / 180.0;

/// One unit a configuration may name.
struct Unit {
  std::string_view name;     ///< as written: "ft/s"
  std::string_view si_unit;  ///< the SI unit of its quantity: "m/s"
  double to_si;              ///< value_SI = to_si * value
};

/// The unit written `name` ("ft/s", "deg", "m", ...), or nullptr for a name not in the table.
const Unit* FindUnit(std::string_view name);

/// The names of the units whose SI unit is `si_unit` (every unit's when `si_unit` is empty), in
/// table order (the SI unit first), joined by ", " and the last by `last_separator`: "m/s,
/// ft/s, kn, km/h". Empty when no unit converts to `si_unit`.
std::string UnitNames(std::string_view si_unit = {}, std::string_view last_separator = ", ");

}  // namespace heliadapt
