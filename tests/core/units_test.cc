// The unit table (core/units.h): the factors by their definitions, the SI unit of each name, and
// the lists the error messages name.
#include "core/units.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>

namespace heliadapt {
namespace {

TEST(UnitsTest, FactorsByDefinition) {
  const struct {
    const char* name;
    const char* si_unit;
    double to_si;
  } cases[] = {{"m", "m", 1.0},
               {"ft", "m", 0.3048},  // the international foot
               {"m/s", "m/s", 1.0},
               {"ft/s", "m/s", 0.3048},
               {"kn", "m/s", 1852.0 / 3600.0},  // a nautical mile (1852 m) per hour
               {"km/h", "m/s", 1000.0 / 3600.0},
               {"rad", "rad", 1.0},
               {"deg", "rad", std::numbers::pi / 180.0},
               {"rad/s", "rad/s", 1.0},
               {"deg/s", "rad/s", std::numbers::pi / 180.0},
               {"rpm", "rad/s", 2.0 * std::numbers::pi / 60.0},
               {"s", "s", 1.0},
               {"1", "1", 1.0}};
  for (const auto& c : cases) {
    const Unit* unit = FindUnit(c.name);
    ASSERT_NE(unit, nullptr) << c.name;
    EXPECT_EQ(unit->name, c.name);
    EXPECT_EQ(unit->si_unit, c.si_unit) << c.name;
    EXPECT_NEAR(unit->to_si, c.to_si, 1e-15 * c.to_si) << c.name;
  }
  // Worked conversions: 40 ft/s is 12.192 m/s; 90 deg is pi/2 rad; 60 rpm is one turn a second.
  EXPECT_NEAR(40.0 * FindUnit("ft/s")->to_si, 12.192, 1e-12);
  EXPECT_NEAR(90.0 * FindUnit("deg")->to_si, std::numbers::pi / 2.0, 1e-15);
  EXPECT_NEAR(60.0 * FindUnit("rpm")->to_si, 2.0 * std::numbers::pi, 1e-14);
  EXPECT_EQ(kFoot_m, 0.3048);
  EXPECT_EQ(kDegree_rad, std::numbers::pi / 180.0);
}

TEST(UnitsTest, UnknownNamesAreNotFound) {
  for (const char* name : {"", "furlong/fortnight", "FT", "ft/s ", "deg/s^2", "m/s^2", "N"}) {
    EXPECT_EQ(FindUnit(name), nullptr) << "'" << name << "'";
  }
}

TEST(UnitsTest, NamesOfAQuantityListTheSiUnitFirst) {
  EXPECT_EQ(UnitNames("m/s"), "m/s, ft/s, kn, km/h");
  EXPECT_EQ(UnitNames("rad"), "rad, deg");
  EXPECT_EQ(UnitNames("rad/s", " or "), "rad/s, deg/s or rpm");
  EXPECT_EQ(UnitNames("m"), "m, ft");
  EXPECT_EQ(UnitNames("N"), "");
  EXPECT_EQ(UnitNames({}, " or "), "m, ft, m/s, ft/s, kn, km/h, rad, deg, rad/s, deg/s, rpm, s or 1");
  // Every listed name is in the table with that SI unit.
  for (const char* si : {"m", "m/s", "rad", "rad/s", "s", "1"}) {
    const std::string names = UnitNames(si);
    std::size_t start = 0;
    while (start < names.size()) {
      const std::size_t end = std::min(names.find(", ", start), names.size());
      const Unit* unit = FindUnit(names.substr(start, end - start));
      ASSERT_NE(unit, nullptr) << names;
      EXPECT_EQ(unit->si_unit, si);
      start = end + 2;
    }
  }
}

}  // namespace
}  // namespace heliadapt
