// Maneuver construction: the general specification (eqs. 15-16) and the built-in kinds.
#include <cmath>
#include <map>
#include <numbers>

#include "core/error.h"
#include "trim/internal.h"
#include "trim/trim.h"

namespace heliadapt::trim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGravity_m_s2 = 9.80665;  // used only for the coordinated-turn bank guess

int FindAny(const SignalLayout& layout, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const int index = layout.Find(name);
    if (index >= 0) return index;
  }
  return -1;
}

// Unit of the time derivative of a quantity in `unit`.
std::string DerivativeUnit(const std::string& unit) {
  if (unit == "1" || unit.empty()) return "1/s";
  if (unit == "m/s" || unit == "rad/s") return unit.substr(0, unit.size() - 2) + "/s^2";
  return unit + "/s";
}

}  // namespace

namespace internal {

PlantRoles FindRoles(const model::Plant& plant) {
  const SignalLayout& s = plant.states();
  PlantRoles roles;
  const std::vector<std::array<const char*, 4>> quaternion_names = {
      {"e0", "e1", "e2", "e3"}, {"q0", "q1", "q2", "q3"}, {"qw", "qx", "qy", "qz"}};
  for (const auto& names : quaternion_names) {
    if (s.Find(names[0]) < 0) continue;
    for (int k = 0; k < 4; ++k) roles.quaternion[k] = s.Find(names[k]);
    break;
  }
  roles.body_velocity = {FindAny(s, {"u", "u_B"}), FindAny(s, {"v", "v_B"}),
                         FindAny(s, {"w", "w_B"})};
  roles.body_rates = {FindAny(s, {"p", "p_B"}), FindAny(s, {"q", "q_B"}), FindAny(s, {"r", "r_B"})};
  roles.position = {FindAny(s, {"x", "x_N", "n", "north"}), FindAny(s, {"y", "y_E", "e", "east"}),
                    FindAny(s, {"z", "z_D", "d", "down"})};
  roles.rotor_speed = FindAny(s, {"Omega", "Omega_mr"});
  roles.fuel = FindAny(s, {"lambda_f"});
  roles.throttle_input = FindAny(plant.inputs(), {"U_thr", "throttle"});
  if (!roles.rigid_body()) return roles;
  for (int k = 0; k < 3; ++k) {
    if (roles.body_rates[k] < 0) {
      throw InputError("", 0, "model",
                       "trim needs body-rate states p, q, r in the " + plant.kind() + " model");
    }
  }
  return roles;
}

void RequireRigidBody(const PlantRoles& roles, const model::Plant& plant) {
  if (roles.rigid_body()) return;
  throw InputError("", 0, "model",
                   "this maneuver kind needs a unit quaternion state (e0..e3, q0..q3 or qw..qz) in the " +
                       plant.kind() + " model; give kind: general with fixed/free states and inputs");
}

Layout ResolveLayout(const model::Plant& plant, const Maneuver& maneuver) {
  HELIADAPT_CHECK(maneuver.num_plant_states == plant.num_states() &&
                      maneuver.num_plant_inputs == plant.num_inputs(),
                  "maneuver built for a plant of another size");
  Layout layout;
  layout.roles = FindRoles(plant);
  for (std::size_t i = 0; i < maneuver.variables.size(); ++i) {
    const std::string& name = maneuver.variables[i].name;
    if (i < 3) {
      layout.variables.push_back({VariableSlot::kEuler, static_cast<int>(i)});
      continue;
    }
    const int state = plant.states().Find(name);
    if (state >= 0) {
      layout.variables.push_back({VariableSlot::kState, state});
    } else {
      const int input = plant.inputs().Find(name);
      HELIADAPT_CHECK(input >= 0, "maneuver variable " + name + " not in the plant");
      layout.variables.push_back({VariableSlot::kInput, input});
    }
  }
  for (std::size_t i = 0; i < maneuver.rows.size(); ++i) {
    if (i < 3) {
      layout.rows.push_back({VariableSlot::kEuler, static_cast<int>(i)});
      continue;
    }
    const int state = plant.states().Find(maneuver.rows[i].name);
    HELIADAPT_CHECK(state >= 0, "maneuver row " + maneuver.rows[i].name + " not in the plant");
    layout.rows.push_back({VariableSlot::kState, state});
  }
  return layout;
}

}  // namespace internal

TrimVariable* Maneuver::FindVariable(const std::string& name) {
  for (auto& variable : variables) {
    if (variable.name == name) return &variable;
  }
  return nullptr;
}
ResidualRow* Maneuver::FindRow(const std::string& name) {
  for (auto& row : rows) {
    if (row.name == name) return &row;
  }
  return nullptr;
}
TrimVariable& Maneuver::Variable(const std::string& name) {
  TrimVariable* variable = FindVariable(name);
  HELIADAPT_CHECK(variable != nullptr, "no trim variable " + name);
  return *variable;
}
const TrimVariable& Maneuver::Variable(const std::string& name) const {
  return const_cast<Maneuver*>(this)->Variable(name);
}
ResidualRow& Maneuver::Row(const std::string& name) {
  ResidualRow* row = FindRow(name);
  HELIADAPT_CHECK(row != nullptr, "no residual row " + name);
  return *row;
}
const ResidualRow& Maneuver::Row(const std::string& name) const {
  return const_cast<Maneuver*>(this)->Row(name);
}
int Maneuver::NumFree() const {
  int count = 0;
  for (const auto& variable : variables) count += variable.fixed ? 0 : 1;
  return count;
}
int Maneuver::NumConstrainedRows() const {
  int count = 0;
  for (const auto& row : rows) count += row.constrained ? 1 : 0;
  return count;
}

Maneuver MakeGeneralManeuver(const model::Plant& plant) {
  const internal::PlantRoles roles = internal::FindRoles(plant);
  const SignalLayout& states = plant.states();
  const SignalLayout& inputs = plant.inputs();
  const Eigen::VectorXd x0 = plant.NominalState();
  const Eigen::VectorXd u0 = plant.NominalInput();
  const Eigen::VectorXd u_lo = plant.InputLowerBounds();
  const Eigen::VectorXd u_hi = plant.InputUpperBounds();
  HELIADAPT_CHECK(x0.size() == plant.num_states() && u0.size() == plant.num_inputs(),
                  "plant nominal state/input of the wrong size");

  Maneuver m;
  m.kind = "general";
  m.description = "general maneuver";
  m.num_plant_states = plant.num_states();
  m.num_plant_inputs = plant.num_inputs();
  Eigen::Vector3d euler0 = Eigen::Vector3d::Zero();
  if (roles.rigid_body()) {
    double e[4];
    for (int k = 0; k < 4; ++k) e[k] = x0[roles.quaternion[k]];
    model::QuaternionToEuler(e, euler0.data());
  } else {
    m.notes.push_back("no attitude (the plant has no quaternion): phi, theta, psi are not trim unknowns");
  }
  const char* euler_names[3] = {"phi", "theta", "psi"};
  const double euler_bound[3] = {80.0 * kPi / 180.0, 80.0 * kPi / 180.0, kPi};
  for (int k = 0; k < 3; ++k) {
    // Without a rigid body the slots stay (variables 0..2 are the Euler angles throughout the
    // solver), held at zero and out of the residual.
    const bool rigid = roles.rigid_body();
    m.variables.push_back({euler_names[k], "rad", !rigid, rigid, euler0[k], -euler_bound[k],
                           euler_bound[k], "default"});
    m.rows.push_back({euler_names[k], "rad/s", rigid, 0.0, 1.0});
  }
  auto is_in = [](int index, const auto& array) {
    for (int a : array) {
      if (a == index) return true;
    }
    return false;
  };
  for (int i = 0; i < plant.num_states(); ++i) {
    if (is_in(i, roles.quaternion)) continue;
    const SignalInfo& info = states[static_cast<std::size_t>(i)];
    TrimVariable variable{info.name, info.unit, false, false, x0[i], -1e30, 1e30, "default"};
    ResidualRow row{info.name, DerivativeUnit(info.unit), true, 0.0, 1.0};
    if (is_in(i, roles.body_rates)) {
      variable.attitude = true;
      variable.lower = -3.0;
      variable.upper = 3.0;
    } else if (is_in(i, roles.body_velocity)) {
      variable.lower = -40.0;
      variable.upper = 40.0;
    } else if (is_in(i, roles.position)) {
      // Position enters f only through ground effect: held; its rate only when commanded.
      variable.fixed = true;
      row.constrained = false;
    } else if (i == roles.fuel) {
      // A slow parameter: held at its value, its derivative excluded (paper: lambda_f).
      variable.fixed = true;
      row.constrained = false;
    } else if (i == roles.rotor_speed) {
      variable.lower = 0.3 * std::abs(x0[i]);
      variable.upper = 1.5 * std::abs(x0[i]) + 1.0;
    } else if (info.unit == "rad") {
      variable.lower = -0.6;
      variable.upper = 0.6;
    } else {
      const double span = std::max(10.0 * std::abs(x0[i]), 10.0);
      variable.lower = x0[i] - span;
      variable.upper = x0[i] + span;
      if (info.unit == "rad/s" && x0[i] > 0.0) variable.lower = 0.0;  // spinning rotors
    }
    m.variables.push_back(variable);
    m.rows.push_back(row);
  }
  for (int j = 0; j < plant.num_inputs(); ++j) {
    const SignalInfo& info = inputs[static_cast<std::size_t>(j)];
    m.variables.push_back(
        {info.name, info.unit, false, false, u0[j], u_lo[j], u_hi[j], "input limit"});
  }
  return m;
}

namespace {

void Fix(Maneuver& m, const std::string& name, double value) {
  TrimVariable& variable = m.Variable(name);
  variable.fixed = true;
  variable.value = value;
}

const std::string& StateName(const model::Plant& plant, int index) {
  return plant.states()[static_cast<std::size_t>(index)].name;
}

// Rotor speed held (governed) with the throttle free, when the plant has both.
void DefaultRotor(const model::Plant& plant, Maneuver& m, const internal::PlantRoles& roles) {
  if (roles.rotor_speed >= 0 && roles.throttle_input >= 0) {
    TrimVariable& omega = m.Variable(StateName(plant, roles.rotor_speed));
    omega.fixed = true;
  }
}

}  // namespace

Maneuver MakeHoverManeuver(const model::Plant& plant, double psi_rad) {
  const internal::PlantRoles roles = internal::FindRoles(plant);
  internal::RequireRigidBody(roles, plant);
  Maneuver m = MakeGeneralManeuver(plant);
  m.kind = "hover";
  m.description = "hover";
  Fix(m, "psi", psi_rad);
  Fix(m, "phi", 0.0);  // stage-1 value; freed below
  m.Variable("phi").fixed = false;
  m.Variable("theta").value = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (roles.body_velocity[k] >= 0) Fix(m, StateName(plant, roles.body_velocity[k]), 0.0);
    m.Variable(StateName(plant, roles.body_rates[k])).value = 0.0;
  }
  DefaultRotor(plant, m, roles);
  return m;
}

Maneuver MakeStraightManeuver(const model::Plant& plant, double forward_m_s, double right_m_s,
                              double climb_m_s, double psi_rad) {
  const internal::PlantRoles roles = internal::FindRoles(plant);
  internal::RequireRigidBody(roles, plant);
  for (int k = 0; k < 3; ++k) {
    if (roles.position[k] < 0 || roles.body_velocity[k] < 0) {
      throw InputError("", 0, "model",
                       "straight flight needs NED position and body velocity states in the " +
                           plant.kind() + " model");
    }
  }
  Maneuver m = MakeGeneralManeuver(plant);
  m.kind = "straight";
  char text[200];
  std::snprintf(text, sizeof text,
                "straight flight, ground speed %.3g m/s forward, %.3g m/s right, climb %.3g m/s",
                forward_m_s, right_m_s, climb_m_s);
  m.description = text;
  Fix(m, "psi", psi_rad);
  m.Variable("phi").value = 0.0;
  m.Variable("theta").value = 0.0;
  const double c = std::cos(psi_rad), s = std::sin(psi_rad);
  const double ned[3] = {forward_m_s * c - right_m_s * s, forward_m_s * s + right_m_s * c,
                         -climb_m_s};
  for (int k = 0; k < 3; ++k) {
    ResidualRow& row = m.Row(StateName(plant, roles.position[k]));
    row.constrained = true;
    row.commanded = ned[k];
    m.Variable(StateName(plant, roles.body_rates[k])).value = 0.0;
  }
  // Body velocity guess: the ground velocity seen from a level body.
  m.Variable(StateName(plant, roles.body_velocity[0])).value = forward_m_s;
  m.Variable(StateName(plant, roles.body_velocity[1])).value = right_m_s;
  m.Variable(StateName(plant, roles.body_velocity[2])).value = -climb_m_s;
  DefaultRotor(plant, m, roles);
  return m;
}

Maneuver MakeTurnManeuver(const model::Plant& plant, double speed_m_s, double turn_rate_rad_s,
                          double climb_m_s, double psi_rad) {
  const internal::PlantRoles roles = internal::FindRoles(plant);
  internal::RequireRigidBody(roles, plant);
  for (int k = 0; k < 3; ++k) {
    if (roles.body_velocity[k] < 0) {
      throw InputError("", 0, "model",
                       "a turn needs body velocity states in the " + plant.kind() + " model");
    }
  }
  if (roles.position[2] < 0)
    throw InputError("", 0, "model", "a turn needs a NED down position state");
  Maneuver m = MakeGeneralManeuver(plant);
  m.kind = "turn";
  char text[200];
  std::snprintf(text, sizeof text, "coordinated turn %.4g deg/s at %.4g m/s, climb %.3g m/s",
                turn_rate_rad_s * 180.0 / kPi, speed_m_s, climb_m_s);
  m.description = text;
  Fix(m, "psi", psi_rad);
  Fix(m, StateName(plant, roles.body_velocity[0]), speed_m_s);
  Fix(m, StateName(plant, roles.body_velocity[1]), 0.0);
  m.Variable(StateName(plant, roles.body_velocity[2])).value = -climb_m_s;
  ResidualRow& z_row = m.Row(StateName(plant, roles.position[2]));
  z_row.constrained = true;
  z_row.commanded = -climb_m_s;
  m.Row("psi").commanded = turn_rate_rad_s;
  // Stage-1 attitude X_ac: coordinated-turn bank, level pitch, rates from the kinematics.
  const double phi = std::atan(speed_m_s * turn_rate_rad_s / kGravity_m_s2);
  m.Variable("phi").value = phi;
  m.Variable("theta").value = 0.0;
  m.Variable(StateName(plant, roles.body_rates[0])).value = 0.0;
  m.Variable(StateName(plant, roles.body_rates[1])).value = turn_rate_rad_s * std::sin(phi);
  m.Variable(StateName(plant, roles.body_rates[2])).value = turn_rate_rad_s * std::cos(phi);
  m.notes.push_back(
      "exact steady-turn kinematics: p = -psi_dot sin(theta) is solved for, not held at 0");
  DefaultRotor(plant, m, roles);
  return m;
}

std::vector<Maneuver> MakeCircleSchedule(const model::Plant& plant, double center_forward_m_s,
                                         double center_climb_m_s, double radius_m_s, int count) {
  HELIADAPT_CHECK(count >= 1, "circle schedule needs a point");
  std::vector<Maneuver> points;
  for (int i = 0; i < count; ++i) {
    const double angle = 2.0 * kPi * i / count;
    const double forward = center_forward_m_s + radius_m_s * std::cos(angle);
    const double climb = center_climb_m_s + radius_m_s * std::sin(angle);
    points.push_back(MakeStraightManeuver(plant, forward, 0.0, climb));
    points.back().description +=
        " (circle point " + std::to_string(i + 1) + "/" + std::to_string(count) + ")";
  }
  return points;
}

}  // namespace heliadapt::trim
