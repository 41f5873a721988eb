// Reading the `trim:` section (docs/trim.md). The paper's ft/s and deg/s stop here: every
// value is converted to SI as it is read.
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/units.h"
#include "trim/internal.h"
#include "trim/trim.h"

namespace heliadapt::trim {
namespace {

// A value in `si_unit`: a bare number (already SI) or {value: V, unit: U} with U a unit of the
// table of core/units.h that converts to `si_unit`.
double ReadQuantity(const ConfigNode& node, const std::string& si_unit) {
  if (node.IsScalar()) return node.As<double>();
  if (!node.IsMap())
    throw node.Error("", "expected a number (SI, " + si_unit + ") or {value: V, unit: U}");
  const double value = node.Get<double>("value");
  const std::string unit = node.Get<std::string>("unit");
  const Unit* found = FindUnit(unit);
  if (found == nullptr || found->si_unit != si_unit) {
    std::string expected = UnitNames(si_unit);
    if (expected.empty()) expected = si_unit + " (SI, bare number)";
    throw node.Error("unit", "unit '" + unit + "' is not a unit of " + si_unit +
                                 "; expected one of: " + expected);
  }
  return value * found->to_si;
}

double ReadQuantity(const ConfigNode& parent, const std::string& key, const std::string& si_unit,
                    double default_value) {
  if (!parent.Has(key)) {
    parent.Get<double>(key, default_value);  // records the default in the resolved config
    return default_value;
  }
  return ReadQuantity(parent.Child(key), si_unit);
}

// What a maneuver may ask, in SI. Beyond these no model here means anything, and a solver
// given such a value would only report a numerical failure for what is a typing error.
constexpr double kMaxSpeed_m_s = 200.0;                        // 390 kn; rotorcraft fly below 120 m/s
constexpr double kMaxTurnRate_rad_s = 2.0 * std::numbers::pi;  // a turn per second
constexpr double kMaxHeading_rad = 2.0 * std::numbers::pi;     // one turn either way
constexpr double kMaxAltitude_m = 30000.0;                     // above any rotorcraft's ceiling
constexpr double kMaxRotorSpeed_rad_s = 1e4;                   // 95,000 rpm
constexpr double kMaxMagnitude = 1e6;                          // any fixed, free or commanded value

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A quantity (ReadQuantity) that must lie in [lo, hi] SI; `what` explains the range.
double ReadBoundedQuantity(const ConfigNode& parent, const std::string& key, const std::string& si_unit,
                           std::optional<double> default_value, double lo, double hi, const std::string& what) {
  const double value = default_value ? ReadQuantity(parent, key, si_unit, *default_value)
                                     : ReadQuantity(parent.Child(key), si_unit);
  if (!(value >= lo && value <= hi)) {
    throw parent.Error(key, "value " + Format(value) + " " + si_unit + " is out of range: expected " + Format(lo) +
                                " to " + Format(hi) + " " + si_unit + " (" + what + ")");
  }
  return value;
}

double ReadSpeed(const ConfigNode& parent, const std::string& key, std::optional<double> default_value) {
  return ReadBoundedQuantity(parent, key, "m/s", default_value, -kMaxSpeed_m_s, kMaxSpeed_m_s,
                             "faster than any rotorcraft flies");
}

// Height of the CG above the ground plane z = 0 (m); below it is underground.
double ReadAltitude(const ConfigNode& parent, const std::string& key) {
  const double altitude = ReadQuantity(parent.Child(key), "m");
  if (altitude < 0.0) {
    throw parent.Error(key, "altitude " + Format(altitude) + " m is underground: expected 0 to " +
                                Format(kMaxAltitude_m) + " m above the ground plane");
  }
  if (!(altitude <= kMaxAltitude_m)) {
    throw parent.Error(key, "altitude " + Format(altitude) + " m is out of range: expected 0 to " +
                                Format(kMaxAltitude_m) + " m (above any rotorcraft's ceiling)");
  }
  return altitude;
}

// A fixed, guessed, bounding or commanded value of a trim variable.
double CheckMagnitude(const ConfigNode& parent, const std::string& key, double value, const std::string& unit) {
  if (!(std::abs(value) <= kMaxMagnitude)) {
    throw parent.Error(key, "value " + Format(value) + " " + unit + " has a magnitude above " + Format(kMaxMagnitude) +
                                ": not a value a trim can have");
  }
  return value;
}

// SI unit of a variable name for quantity parsing: angles rad, rates rad/s, others as given.
std::string QuantityUnit(const std::string& unit) { return unit; }

void ApplyGeneralKeys(const ConfigNode& node, const model::Plant& plant, Maneuver& m) {
  if (auto fixed = node.OptionalChild("fixed")) {
    if (!fixed->IsMap()) throw fixed->Error("", "expected a map NAME: value");
    for (const std::string& name : fixed->Keys()) {
      TrimVariable* variable = m.FindVariable(name);
      if (variable == nullptr) {
        throw fixed->Error(
            name, "no state or input '" + name + "' to fix (the " + plant.kind() +
                      " has phi, theta, psi and its states and inputs without the quaternion)");
      }
      variable->fixed = true;
      variable->value =
          CheckMagnitude(*fixed, name, ReadQuantity(fixed->Child(name), QuantityUnit(variable->unit)), variable->unit);
    }
  }
  if (auto free = node.OptionalChild("free")) {
    if (!free->IsMap()) throw free->Error("", "expected a map NAME: {guess, min, max}");
    for (const std::string& name : free->Keys()) {
      TrimVariable* variable = m.FindVariable(name);
      if (variable == nullptr) throw free->Error(name, "no state or input '" + name + "' to free");
      variable->fixed = false;
      const ConfigNode spec = free->Child(name);
      if (spec.IsScalar()) {
        variable->value = CheckMagnitude(*free, name, ReadQuantity(spec, variable->unit), variable->unit);
        continue;
      }
      auto read = [&](const char* key) {
        return CheckMagnitude(spec, key, ReadQuantity(spec.Child(key), variable->unit), variable->unit);
      };
      if (spec.Has("guess")) variable->value = read("guess");
      if (spec.Has("min")) {
        variable->lower = read("min");
        variable->bound_source = "config";
      }
      if (spec.Has("max")) {
        variable->upper = read("max");
        variable->bound_source = "config";
      }
      if (!(variable->lower < variable->upper)) throw spec.Error("", "min must be below max");
    }
  }
  if (auto derivatives = node.OptionalChild("derivatives")) {
    if (!derivatives->IsMap()) throw derivatives->Error("", "expected a map NAME: value");
    for (const std::string& name : derivatives->Keys()) {
      ResidualRow* row = m.FindRow(name);
      if (row == nullptr) {
        throw derivatives->Error(name,
                                 "no state '" + name + "' whose derivative could be commanded");
      }
      row->constrained = true;
      // Rates of angles and of positions are speeds/rates: rad/s, m/s.
      std::string si = row->unit;
      if (si == "rad/s") si = "rad/s";
      if (si == "m/s") si = "m/s";
      const ConfigNode value = derivatives->Child(name);
      row->commanded =
          CheckMagnitude(*derivatives, name, value.IsScalar() ? value.As<double>() : ReadQuantity(value, si), si);
    }
  }
  if (auto excluded = node.OptionalChild("exclude_derivatives")) {
    for (const ConfigNode& element : excluded->Elements()) {
      const std::string name = element.As<std::string>();
      ResidualRow* row = m.FindRow(name);
      if (row == nullptr) throw element.Error("", "no state '" + name + "' to exclude");
      row->constrained = false;
    }
  }
  if (auto weights = node.OptionalChild("weights")) {
    for (const std::string& name : weights->Keys()) {
      ResidualRow* row = m.FindRow(name);
      if (row == nullptr) throw weights->Error(name, "no residual row '" + name + "'");
      row->weight = weights->Child(name).As<double>();
      if (!(row->weight > 0.0)) throw weights->Error(name, "weight must be > 0");
    }
  }
}

}  // namespace

Maneuver ReadManeuver(const ConfigNode& node, const model::Plant& plant) {
  if (!node.IsMap()) throw node.Error("", "a maneuver is a map with a `kind:`");
  const std::string kind =
      node.GetChoice("kind", {"hover", "straight", "turn", "general"}, "general");
  Maneuver m;
  try {
    const double psi =
        ReadBoundedQuantity(node, "psi", "rad", 0.0, -kMaxHeading_rad, kMaxHeading_rad, "a heading, one turn either way");
    if (kind == "hover") {
      m = MakeHoverManeuver(plant, psi);
    } else if (kind == "straight") {
      double forward = 0.0, climb = 0.0;
      if (node.Has("flight_path_angle") || node.Has("speed")) {
        const double speed = ReadSpeed(node, "speed", 0.0);
        const double gamma = ReadBoundedQuantity(node, "flight_path_angle", "rad", 0.0, -std::numbers::pi / 2,
                                                 std::numbers::pi / 2, "straight down to straight up");
        forward = speed * std::cos(gamma);
        climb = speed * std::sin(gamma);
      } else {
        forward = ReadSpeed(node, "forward", 0.0);
        climb = ReadSpeed(node, "climb", 0.0);
      }
      const double right = ReadSpeed(node, "right", 0.0);
      m = MakeStraightManeuver(plant, forward, right, climb, psi);
    } else if (kind == "turn") {
      const double speed = ReadSpeed(node, "speed", std::nullopt);
      const double rate = ReadBoundedQuantity(node, "turn_rate", "rad/s", std::nullopt, -kMaxTurnRate_rad_s,
                                              kMaxTurnRate_rad_s, "at most a turn per second");
      const double climb = ReadSpeed(node, "climb", 0.0);
      m = MakeTurnManeuver(plant, speed, rate, climb, psi);
    } else {
      m = MakeGeneralManeuver(plant);
    }
  } catch (const InputError& error) {
    if (!error.file().empty()) throw;
    throw node.Error("kind", error.problem());
  }
  const internal::PlantRoles roles = internal::FindRoles(plant);
  const std::string rotor = node.GetChoice("rotor", {"governed", "throttle_held"}, "governed");
  if (roles.rotor_speed >= 0 && roles.throttle_input >= 0) {
    TrimVariable& omega =
        m.Variable(plant.states()[static_cast<std::size_t>(roles.rotor_speed)].name);
    TrimVariable& throttle =
        m.Variable(plant.inputs()[static_cast<std::size_t>(roles.throttle_input)].name);
    if (rotor == "throttle_held") {
      // Paper task 3: throttle constant, the rotor speed settles where engine and rotor torques
      // balance.
      omega.fixed = false;
      throttle.fixed = true;
      throttle.value = node.GetInRange("throttle", throttle.value, throttle.lower, throttle.upper,
                                       "throttle within the input limits");
    } else if (kind != "general") {
      omega.fixed = true;
      omega.value = ReadBoundedQuantity(node, "rotor_speed", "rad/s", omega.value, 1e-3, kMaxRotorSpeed_rad_s,
                                        "a rotor turning forward");
    }
  } else if (rotor == "throttle_held") {
    throw node.Error("rotor",
                     "the " + plant.kind() + " has no rotor-speed state and throttle input");
  }
  if (node.Has("altitude")) {
    if (roles.position[2] < 0) throw node.Error("altitude", "the model has no NED down position");
    m.Variable(plant.states()[static_cast<std::size_t>(roles.position[2])].name).value =
        -ReadAltitude(node, "altitude");
  }
  ApplyGeneralKeys(node, plant, m);
  if (node.Has("description")) m.description = node.Get<std::string>("description");
  if (m.NumConstrainedRows() == 0) throw node.Error("", "the maneuver commands no derivative");
  return m;
}

TrimSetup ReadTrimSetup(const ConfigNode& trim_node, const model::Plant& plant) {
  TrimSetup setup;
  if (!trim_node.IsMap())
    throw trim_node.Error("", "expected a map with `maneuver:` or `schedule:`");
  const bool has_maneuver = trim_node.Has("maneuver");
  const bool has_schedule = trim_node.Has("schedule");
  if (has_maneuver == has_schedule) {
    throw trim_node.Error("maneuver",
                          "give exactly one of `maneuver:` (one point) or `schedule:` (a list)");
  }
  if (has_maneuver) {
    setup.points.push_back(ReadManeuver(trim_node.Child("maneuver"), plant));
  } else {
    setup.schedule = true;
    const ConfigNode schedule = trim_node.Child("schedule");
    const bool has_points = schedule.Has("points");
    const bool has_circle = schedule.Has("circle");
    if (has_points == has_circle)
      throw schedule.Error("points", "give exactly one of `points:` or `circle:`");
    if (has_points) {
      for (const ConfigNode& point : schedule.Child("points").Elements()) {
        setup.points.push_back(ReadManeuver(point, plant));
      }
      if (setup.points.empty()) throw schedule.Error("points", "the schedule has no point");
    } else {
      const ConfigNode circle = schedule.Child("circle");
      const double center_forward = ReadSpeed(circle, "center_forward", std::nullopt);
      const double center_climb = ReadSpeed(circle, "center_climb", 0.0);
      const double radius = ReadSpeed(circle, "radius", std::nullopt);
      const int count = circle.Get<int>("count", 12);
      if (count < 1 || count > 1000) throw circle.Error("count", "expected 1..1000 points");
      if (!(radius > 0.0)) throw circle.Error("radius", "expected a radius > 0");
      setup.points = MakeCircleSchedule(plant, center_forward, center_climb, radius, count);
      if (circle.Has("altitude")) {
        const int z = plant.states().Find("z");
        if (z < 0) throw circle.Error("altitude", "the model has no NED down position z");
        const double altitude_m = ReadAltitude(circle, "altitude");
        for (auto& point : setup.points) point.Variable("z").value = -altitude_m;
      }
    }
  }
  if (auto options = trim_node.OptionalChild("options")) {
    TrimOptions& o = setup.options;
    const std::string stages =
        options->GetChoice("stages", {"both", "stage2_only", "stage1_only"}, "both");
    o.stages = stages == "both"          ? StageSelection::kBoth
               : stages == "stage2_only" ? StageSelection::kStage2Only
                                         : StageSelection::kStage1Only;
    o.simplex = options->GetChoice("simplex", {"sbplx", "nelder_mead"}, "sbplx") == "sbplx"
                    ? SimplexAlgorithm::kSbplx
                    : SimplexAlgorithm::kNelderMead;
    o.stage1_max_evaluations =
        options->Get<int>("stage1_max_evaluations", o.stage1_max_evaluations);
    o.stage1_f_tol_rel = options->Get<double>("stage1_f_tol_rel", o.stage1_f_tol_rel);
    o.stage1_f_tol_abs = options->Get<double>("stage1_f_tol_abs", o.stage1_f_tol_abs);
    o.stage1_x_tol_rel = options->Get<double>("stage1_x_tol_rel", o.stage1_x_tol_rel);
    o.stage1_initial_step = options->Get<double>("stage1_initial_step", o.stage1_initial_step);
    o.stage1_max_initial_step =
        options->Get<double>("stage1_max_initial_step", o.stage1_max_initial_step);
    o.stage2_max_iterations = options->Get<int>("stage2_max_iterations", o.stage2_max_iterations);
    o.stage2_function_tolerance =
        options->Get<double>("stage2_function_tolerance", o.stage2_function_tolerance);
    o.stage2_gradient_tolerance =
        options->Get<double>("stage2_gradient_tolerance", o.stage2_gradient_tolerance);
    o.stage2_parameter_tolerance =
        options->Get<double>("stage2_parameter_tolerance", o.stage2_parameter_tolerance);
    o.residual_tolerance = options->Get<double>("residual_tolerance", o.residual_tolerance);
    o.active_bound_fraction =
        options->Get<double>("active_bound_fraction", o.active_bound_fraction);
    const std::string problem = o.Validate();
    if (!problem.empty()) throw options->Error(problem.substr(0, problem.find(' ')), problem);
  }
  if (auto evidence = trim_node.OptionalChild("evidence")) {
    setup.evidence_random_starts = evidence->Get<int>("random_starts");
    if (setup.evidence_random_starts < 1 || setup.evidence_random_starts > 100000) {
      throw evidence->Error("random_starts", "expected 1..100000");
    }
    setup.evidence_seed = static_cast<unsigned>(evidence->Get<int>("seed", 1));
    if (setup.schedule)
      throw evidence->Error("", "random-start evidence runs on a single `maneuver:`");
  }
  return setup;
}

}  // namespace heliadapt::trim
