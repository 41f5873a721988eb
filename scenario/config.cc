#include "scenario/config.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/suggest.h"
#include "core/units.h"
#include "heli_model/held_states_plant.h"
#include "scenario/internal.h"
#include "sim/closed_loop.h"

namespace heliadapt::scenario {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Trace rows a run may hold (each row is a few hundred bytes: 2e6 rows stay well under 1 GB).
constexpr double kMaxTraceRows = 2e6;

PostcompensatorSpec ReadPostcompensator(const ConfigNode& node) {
  PostcompensatorSpec spec;
  for (const ConfigNode& row : node.Elements()) {
    if (row.IsScalar()) {
      const std::string output = row.As<std::string>();
      spec.rows.push_back({output, {{output, 1.0}}, {row.Location()}});
      continue;
    }
    PostcompensatorSpec::Row entry{row.Get<std::string>("name"), {}, {}};
    const ConfigNode terms = row.Child("terms");
    for (const auto& key : terms.Keys()) {
      entry.terms.emplace_back(key, terms.Get<double>(key));
      entry.where.push_back(terms.Location(key));
    }
    if (entry.terms.empty()) throw row.Error("terms", "needs at least one output: weight");
    spec.rows.push_back(std::move(entry));
  }
  return spec;
}

std::vector<std::pair<std::string, double>> ReadUncertaintyBox(const ConfigNode& node) {
  std::vector<std::pair<std::string, double>> box;
  for (const auto& key : node.Keys()) {
    box.emplace_back(key, node.GetInRange(key, 0.0, 0.95, "a relative half-width in [0, 0.95]"));
  }
  if (box.size() > 8) throw node.Error("", "at most 8 parameters (256 corners)");
  return box;
}

MfdSection ReadMfdSection(const ConfigNode& node) {
  MfdSection section;
  mfd::MfdOptions& options = section.options;
  options.balance = node.Get<bool>("balance", options.balance);
  options.construction = node.GetEnum<mfd::MfdConstruction>(
      "construction",
      {{"orthogonal", mfd::MfdConstruction::kOrthogonal}, {"structure_theorem", mfd::MfdConstruction::kStructureTheorem}},
      mfd::MfdConstruction::kOrthogonal);
  options.precompensator_pole_rad_s =
      node.GetInRange("precompensator_pole", options.precompensator_pole_rad_s, 1e-6, 1e6, "a pole in rad/s, > 0");
  options.minimum_phase_margin_rad_s =
      node.GetInRange("minimum_phase_margin", options.minimum_phase_margin_rad_s, 0.0, 1e6, "rad/s, >= 0");
  if (auto tolerances = node.OptionalChild("tolerances")) {
    options.rank_tolerance = tolerances->GetInRange("rank", options.rank_tolerance, 1e-16, 0.1, "relative, (0, 0.1]");
    options.rank_margin_factor =
        tolerances->GetInRange("rank_margin_factor", options.rank_margin_factor, 1.0, 1e6, "a factor >= 1");
    options.markov_zero_tolerance =
        tolerances->GetInRange("markov_zero", options.markov_zero_tolerance, 1e-16, 0.1, "relative, (0, 0.1]");
    options.coprimeness_tolerance =
        tolerances->GetInRange("coprimeness", options.coprimeness_tolerance, 1e-16, 0.1, "relative, (0, 0.1]");
    options.singular_gain_rcond =
        tolerances->GetInRange("singular_gain_rcond", options.singular_gain_rcond, 1e-16, 0.1, "relative, (0, 0.1]");
  }
  if (auto grid = node.OptionalChild("grid")) {
    options.grid_points = grid->Get<int>("points", options.grid_points);
    if (options.grid_points < 2 || options.grid_points > 100000) throw grid->Error("points", "must be in [2, 100000]");
    options.grid_low_factor = grid->GetInRange("low_factor", options.grid_low_factor, 1e-12, 1e12, "> 0");
    options.grid_high_factor = grid->GetInRange("high_factor", options.grid_high_factor, 1e-12, 1e12, "> low_factor");
  }
  if (const std::string problem = options.Validate(); !problem.empty()) throw node.Error("", problem);
  section.postcompensator_location = node.Location("postcompensator");
  if (const auto post = node.OptionalChild("postcompensator")) section.postcompensator = ReadPostcompensator(*post);
  if (const auto box = node.OptionalChild("uncertainty_box")) {
    section.uncertainty_box = ReadUncertaintyBox(*box);
    section.box_location = box->Location();
  }
  return section;
}

// `trim:` or `operating_point:`, and `linearize:`. `allow_schedule`: without
// linearize.trim_point a trim schedule gives every point (trim_point = -1).
OperatingSpec ReadOperatingSpec(const ConfigNode& config, const model::Plant& plant, bool allow_schedule) {
  OperatingSpec spec;
  const auto trim_node = config.OptionalChild("trim");
  const auto point_node = config.OptionalChild("operating_point");
  if (trim_node && point_node) {
    throw config.Error("operating_point", "give either a trim: section or an operating_point:, not both");
  }
  if (!trim_node && !point_node) {
    throw config.Error("", "needs a trim: section (solved first) or an operating_point: {state, input}");
  }
  if (trim_node) {
    spec.trim = trim::ReadTrimSetup(*trim_node, plant);
    spec.periodic_schedule = spec.trim->schedule && trim_node->Has("schedule") && trim_node->Child("schedule").Has("circle");
  } else {
    spec.point = linearize::ReadOperatingPoint(*point_node, plant);
  }
  spec.linearize_location = config.Location("linearize");
  const auto linearize_node = config.OptionalChild("linearize");
  const bool has_point = linearize_node && linearize_node->Has("trim_point");
  if (linearize_node) {
    spec.linearize = linearize::ReadLinearizeOptions(*linearize_node);
    if (spec.trim && has_point) {
      spec.trim_point = linearize_node->Get<int>("trim_point");
      if (spec.trim_point < 0 || spec.trim_point >= static_cast<int>(spec.trim->points.size())) {
        throw linearize_node->Error("trim_point", "a trim point index in [0, " +
                                                      std::to_string(spec.trim->points.size()) + ")");
      }
    }
  }
  if (const std::string problem = spec.linearize.Validate(); !problem.empty()) throw config.Error("linearize", problem);
  if (allow_schedule && spec.trim && spec.trim->schedule && !has_point) spec.trim_point = -1;
  return spec;
}

DesignSection ReadDesignSection(const ConfigNode& node, const model::Plant& plant) {
  DesignSection section;
  section.spec = design::ReadDesignSpec(node);
  section.gain_file = ReadOutputFileName(node, "gain_file", "gains.json");
  section.mat_file = ReadOutputFileName(node, "mat_file", "");
  if (const auto s = node.OptionalChild("schedule")) {
    section.schedule.variable = s->Get<std::string>("variable", "point_index");
    section.schedule.interpolation = s->GetChoice("interpolation", {"linear", "nearest"}, "linear");
    if (section.schedule.variable != "point_index") {
      section.schedule_state = plant.states().Find(section.schedule.variable);
      if (section.schedule_state < 0) throw s->Error("variable", "'point_index' or a state name of the plant");
      section.schedule.unit = plant.states()[static_cast<std::size_t>(section.schedule_state)].unit;
    }
  }
  return section;
}

std::vector<PlotRequest> ReadPlots(const ConfigNode& plots) {
  std::vector<PlotRequest> requests;
  for (const ConfigNode& p : plots.Elements()) {
    PlotRequest request;
    request.location = p.Location();
    request.x = p.Get<std::string>("x", "t");
    request.y = p.Get<std::string>("y");
    request.unit = p.Get<std::string>("unit", "");
    if (!DisplayFactor(request.unit)) {
      throw p.Error("unit", "unknown unit '" + request.unit + "': expected one of " + UnitNames() +
                                " (empty: the signal's SI unit)");
    }
    request.x_unit = request.x == "t" ? "" : request.unit;
    request.title = p.Get<std::string>("title", "");
    request.file = ReadOutputFileName(p, "file", "");
    if (p.Has("window")) {
      const auto window = p.Get<std::vector<double>>("window");
      if (window.size() != 2 || !(window[1] > window[0])) throw p.Error("window", "[start_s, end_s] with end > start");
      request.t0_s = window[0];
      request.t1_s = window[1];
    }
    requests.push_back(request);
  }
  return requests;
}

std::vector<Claim> ReadClaims(const ConfigNode& claims) {
  std::vector<Claim> list;
  for (const ConfigNode& c : claims.Elements()) {
    Claim claim;
    claim.location = c.Location();
    claim.text = c.Get<std::string>("text");
    claim.metric = c.GetEnum<ClaimMetric>("metric", {{"rms_error", ClaimMetric::kRmsError},
                                                     {"max_error", ClaimMetric::kMaxError},
                                                     {"steady_state_error", ClaimMetric::kSteadyStateError},
                                                     {"overshoot", ClaimMetric::kOvershoot},
                                                     {"rise_time", ClaimMetric::kRiseTime},
                                                     {"settling_time", ClaimMetric::kSettlingTime},
                                                     {"rms_model_error", ClaimMetric::kRmsModelError},
                                                     {"position_error", ClaimMetric::kPositionError},
                                                     {"position_error_self", ClaimMetric::kPositionErrorSelf},
                                                     {"recovery_time", ClaimMetric::kRecoveryTime},
                                                     {"input_settling_time", ClaimMetric::kInputSettlingTime},
                                                     {"max_input", ClaimMetric::kMaxInput}});
    const bool on_input = claim.metric == ClaimMetric::kInputSettlingTime || claim.metric == ClaimMetric::kMaxInput;
    if (on_input) {
      claim.input = c.Get<std::string>("input");
    } else {
      claim.output = c.Get<std::string>("output", "");
    }
    if (claim.metric == ClaimMetric::kRecoveryTime || claim.metric == ClaimMetric::kInputSettlingTime) {
      claim.band = c.GetInRange("band", 1e-300, 1e300, "a band > 0 in the signal's SI unit");
    }
    claim.phase = c.Get<std::string>("phase", "");
    claim.controller = c.Get<std::string>("controller");
    claim.baseline = c.Get<std::string>("baseline");
    claim.paper = c.Get<std::string>("paper", "");
    list.push_back(claim);
  }
  return list;
}

// `scenario:` (without its commands, which need the controllers' tracked outputs).
ScenarioSpec ReadScenarioSection(const ConfigNode& node) {
  ScenarioSpec spec;
  spec.name = node.Get<std::string>("name");
  spec.description = node.Get<std::string>("description", "");
  sim::SimulationOptions& o = spec.options;
  o.duration_s = node.GetInRange("duration", 0.0, 1e6, "a duration in s, in (0, 1e6]");
  if (!(o.duration_s > 0.0)) throw node.Error("duration", "a duration in s, in (0, 1e6]");
  o.adaptation_stop_s = node.GetInRange("adaptation_stop", kInfinity, 0.0, kInfinity, "a time in s");
  if (const auto phases = node.OptionalChild("phases")) {
    for (const ConfigNode& p : phases->Elements()) {
      Phase phase{p.Get<std::string>("name"), p.GetInRange("start", 0.0, 1e6, "s"), 0.0};
      phase.t1_s = p.GetInRange("end", o.duration_s, 0.0, 1e6, "s");
      if (!(phase.t1_s > phase.t0_s)) throw p.Error("end", "after start");
      if (!(phase.t0_s < o.duration_s)) throw p.Error("start", "before the scenario's duration ends");
      if (!(phase.t1_s <= o.duration_s)) throw p.Error("end", "at most the scenario's duration");
      spec.phases.push_back(phase);
    }
  } else if (std::isfinite(o.adaptation_stop_s) && o.adaptation_stop_s < o.duration_s) {
    spec.phases = {{"adapting", 0.0, o.adaptation_stop_s}, {"after_stop", o.adaptation_stop_s, o.duration_s}};
  } else {
    spec.phases = {{"whole", 0.0, o.duration_s}};
  }
  if (const auto cycles = node.OptionalChild("cycles")) {
    spec.cycle_period_s = cycles->GetInRange("period", 1e-3, 1e6, "a period in s");
    spec.cycle_start_s = cycles->GetInRange("start", 0.0, 0.0, 1e6, "s");
  }
  spec.position_reference = node.Get<std::string>("position_reference", "");
  spec.position_self_reference = node.Get<bool>("position_self_reference", false);
  if (const auto plots = node.OptionalChild("plots")) spec.plots = ReadPlots(*plots);
  if (const auto claims = node.OptionalChild("claims")) spec.claims = ReadClaims(*claims);
  return spec;
}

// `simulation.turbulence:` (sim/dryden.h): the spectra given (`spectra: explicit`, sigma and
// scale_length per component) or MIL-F-8785C's low-altitude ones (`spectra: low_altitude`,
// altitude and wind_speed_6m), the speed V of the field past the vehicle, and the seed.
void ReadTurbulence(const ConfigNode& node, sim::SimulationOptions* o) {
  const std::string spectra = node.GetChoice("spectra", {"explicit", "low_altitude"});
  const double airspeed_m_s =
      node.GetInRange("airspeed", sim::kMinAirspeed_m_s, 1e3,
                      "the speed of the turbulence past the vehicle in m/s, in [1, 1000] (hover: the mean wind)");
  sim::DrydenOptions d;
  if (spectra == "explicit") {
    const ConfigNode sigma = node.Child("sigma"), length = node.Child("scale_length");
    d.sigma_u_m_s = sigma.GetInRange("u", 0.0, 100.0, "an rms gust in m/s, in [0, 100]");
    d.sigma_v_m_s = sigma.GetInRange("v", 0.0, 100.0, "an rms gust in m/s, in [0, 100]");
    d.sigma_w_m_s = sigma.GetInRange("w", 0.0, 100.0, "an rms gust in m/s, in [0, 100]");
    d.L_u_m = length.GetInRange("u", 0.1, 1e5, "a scale length in m, in [0.1, 1e5]");
    d.L_v_m = length.GetInRange("v", 0.1, 1e5, "a scale length in m, in [0.1, 1e5]");
    d.L_w_m = length.GetInRange("w", 0.1, 1e5, "a scale length in m, in [0.1, 1e5]");
  } else {
    const double altitude_m = node.GetInRange("altitude", 3.048, 304.8,
                                              "a height above ground in m, in [3.048, 304.8] (10 to 1000 ft)");
    const double wind_m_s = node.GetInRange("wind_speed_6m", 0.0, 50.0,
                                            "the wind speed at 6.1 m (20 ft) in m/s, in [0, 50]");
    d = sim::LowAltitudeDryden(altitude_m, wind_m_s, airspeed_m_s);
  }
  d.airspeed_m_s = airspeed_m_s;
  if (const std::string problem = d.Validate(); !problem.empty()) throw node.Error("", problem);
  o->turbulence = d;
  const int seed = node.Get<int>("seed", 1);
  if (seed < 0) throw node.Error("seed", "a seed >= 0");
  o->turbulence_seed = static_cast<std::uint64_t>(seed);
}

// `simulation:` into the spec's options (noise after the measured signals are known).
void ReadSimulationSection(const ConfigNode& config, ScenarioSpec* spec,
                           std::vector<std::pair<std::string, double>>* noise_std) {
  sim::SimulationOptions& o = spec->options;
  if (const auto s = config.OptionalChild("simulation")) {
    o.plant_step_s = s->GetInRange("plant_step", o.plant_step_s, 1e-6, 0.1, "an RK4 step in s, (0, 0.1]");
    o.controller_rate_hz = s->GetInRange("controller_rate", o.controller_rate_hz, 1e-3, 1e6, "Hz");
    o.trace_interval_s = s->GetInRange("trace_interval", o.trace_interval_s, 1e-6, 1e3, "s");
    o.saturate_inputs = s->Get<bool>("saturate_inputs", o.saturate_inputs);
    o.measure_all_states = s->GetEnum<bool>("measure", {{"outputs", false}, {"all_states", true}}, false);
    o.max_speed_m_s = s->GetInRange("max_speed", o.max_speed_m_s, 1e-3, 1e4, "m/s");
    o.max_rate_rad_s = s->GetInRange("max_rate", o.max_rate_rad_s, 1e-3, 1e4, "rad/s");
    if (s->Has("hold_states")) spec->hold_states = s->Get<std::vector<std::string>>("hold_states");
    if (const auto noise = s->OptionalChild("noise")) {
      o.noise_seed = static_cast<unsigned>(noise->Get<int>("seed", 1));
      const ConfigNode std_node = noise->Child("std");
      for (const auto& key : std_node.Keys()) {
        noise_std->emplace_back(key, std_node.GetInRange(key, 0.0, 1e6, "a standard deviation in SI units"));
      }
    }
    if (const auto turbulence = s->OptionalChild("turbulence")) ReadTurbulence(*turbulence, &o);
    if (o.plant_step_s > o.duration_s) throw s->Error("plant_step", "at most the scenario's duration");
    if (1.0 / o.controller_rate_hz > o.duration_s)
      throw s->Error("controller_rate", "a controller period at most the scenario's duration");
  }
  if (const std::string problem = o.Validate(); !problem.empty()) {
    throw config.Error(config.Has("simulation") ? "simulation" : "scenario", problem);
  }
  if (o.duration_s / o.trace_interval_s > kMaxTraceRows) {
    const std::string rows = std::to_string(static_cast<long>(kMaxTraceRows));
    const std::string problem = "duration / trace_interval is " + std::to_string(static_cast<long>(o.duration_s / o.trace_interval_s)) +
                                " trace rows; the traces are held in memory, at most " + rows +
                                " rows: raise simulation.trace_interval (or shorten the run)";
    const auto s = config.OptionalChild("simulation");
    if (s && s->Has("trace_interval")) throw s->Error("trace_interval", problem);
    throw config.Child("scenario").Error("duration", problem);
  }
}

// `scenario.input_events: [{input, start, end, factor, add}]` on the simulated plant's inputs
// (sim::InputEvent): a loss of effectiveness (factor) or a disturbance entering through the
// input (add, in the input's SI unit) over [start, end).
void ReadInputEvents(const ConfigNode& scenario, const model::Plant& plant, sim::SimulationOptions* options) {
  const auto events = scenario.OptionalChild("input_events");
  if (!events) return;
  for (const ConfigNode& e : events->Elements()) {
    sim::InputEvent event;
    const std::string name = e.Get<std::string>("input");
    event.input = plant.inputs().Find(name);
    if (event.input < 0) {
      throw e.Error("input", "an input of the simulated plant, not '" + name + "'" + DidYouMean(name, plant.inputs().Names()) +
                                 " (inputs: " + JoinNames(plant.inputs().Names()) + ")");
    }
    event.start_s = e.GetInRange("start", 0.0, options->duration_s, "a time in s within the scenario's duration");
    event.end_s = e.GetInRange("end", kInfinity, 0.0, kInfinity, "a time in s after start (default: never ends)");
    if (!(event.end_s > event.start_s)) throw e.Error("end", "a time after start (" + std::to_string(event.start_s) + " s)");
    if (!e.Has("factor") && !e.Has("add")) throw e.Error("factor", "an event needs factor (effectiveness) or add (disturbance)");
    event.factor = e.GetInRange("factor", 1.0, -1e6, 1e6, "the fraction of the demand the plant receives, finite");
    event.add = e.GetInRange("add", 0.0, -1e12, 1e12, "a finite disturbance in the input's SI unit");
    options->input_events.push_back(event);
  }
}

// `scenario.initial_state: {NAME: value}` on the simulated plant's states (SI).
void ReadInitialState(const ConfigNode& scenario, const model::Plant& plant, ScenarioSpec* spec) {
  const auto node = scenario.OptionalChild("initial_state");
  if (!node) return;
  if (!node->IsMap()) throw scenario.Error("initial_state", "a map of state names to values (SI units)");
  for (const std::string& name : node->Keys()) {
    const int index = plant.states().Find(name);
    if (index < 0) {
      throw node->Error(name, "a state of the simulated plant" + DidYouMean(name, plant.states().Names()) + " (states: " +
                                  JoinNames(plant.states().Names()) + ")");
    }
    spec->initial_state.emplace_back(index, node->GetInRange(name, -1e9, 1e9, "a finite value in the state's SI unit"));
  }
}

// The simulated plant: `plant:` (or the model) with its held states; the plant must be the
// model, optionally with servos added (the paper's tasks 3-4 fly "the complete model with
// actuator dynamics"): the model's states first, the extra ones servo states of an input.
std::shared_ptr<const model::Plant> MakeSimulatedPlant(const ConfigNode& config, const ScenarioConfig& read,
                                                       const std::vector<std::string>& hold_states) {
  std::unique_ptr<model::Plant> plant = model::MakePlant(read.plant ? *read.plant : read.model);
  for (const auto& name : hold_states) {
    if (plant->states().Find(name) < 0)
      throw config.Child("simulation").Error("hold_states", "no state named '" + name + "'" +
                                                                DidYouMean(name, plant->states().Names()) +
                                                                " (states: " + JoinNames(plant->states().Names()) + ")");
  }
  if (!hold_states.empty()) plant = std::make_unique<model::HeldStatesPlant>(std::move(plant), hold_states);
  const model::Plant& design = *read.design_plant;
  const auto sim_names = plant->states().Names(), design_names = design.states().Names();
  bool ok = plant->inputs().Names() == design.inputs().Names() && sim_names.size() >= design_names.size() &&
            std::equal(design_names.begin(), design_names.end(), sim_names.begin());
  for (std::size_t i = design_names.size(); ok && i < sim_names.size(); ++i) {
    const std::string& name = sim_names[i];
    const auto cut = name.rfind("_servo");
    ok = cut != std::string::npos && plant->inputs().Find(name.substr(0, cut)) >= 0 &&
         (name.substr(cut) == "_servo" || name.substr(cut) == "_servo_rate");
  }
  if (!ok) throw config.Error("plant", "must be the model of `model:` (same states and inputs), optionally with servos added");
  return plant;
}

// Checks every plot's columns against what the traces will hold; plant states a plot asks for
// that are not outputs are added to the traces.
void CheckPlots(const std::vector<std::string>& tracked, ScenarioConfig* read) {
  ScenarioSpec& spec = *read->scenario;
  const model::Plant& plant = *read->sim_plant;
  std::vector<std::string> known = {"t", "theta_norm", "adapting"};
  for (const auto& name : plant.outputs().Names()) known.push_back(name);
  for (const auto& name : plant.inputs().Names()) known.push_back(name);
  if (plant.states().Find("e0") >= 0) known.insert(known.end(), {"phi", "theta", "psi"});
  if (spec.options.turbulence) known.insert(known.end(), {"u_gust", "v_gust", "w_gust"});
  for (const auto& name : tracked) {
    known.insert(known.end(), {name, name + "_cmd", name + "_out", name + "_ref"});
  }
  for (const PlotRequest& request : spec.plots) {
    for (const std::string* column : {&request.x, &request.y}) {
      if (std::find(known.begin(), known.end(), *column) != known.end()) continue;
      const int state = plant.states().Find(*column);
      if (state >= 0) {
        if (std::find(spec.options.trace_states.begin(), spec.options.trace_states.end(), state) ==
            spec.options.trace_states.end()) {
          spec.options.trace_states.push_back(state);
        }
        continue;
      }
      std::vector<std::string> all = known;
      for (const auto& name : plant.states().Names()) all.push_back(name);
      throw request.location.Error("no trace column '" + *column + "'" + DidYouMean(*column, all) +
                                   " to plot (outputs, states, inputs, phi/theta/psi, the tracked outputs and "
                                   "NAME_cmd, NAME_ref, theta_norm)");
    }
  }
}

void ReadNoise(const ConfigNode& config, const std::vector<std::pair<std::string, double>>& noise_std,
               const SignalLayout& measured, sim::SimulationOptions* options) {
  if (noise_std.empty()) return;
  options->output_noise_std.assign(measured.size(), 0.0);
  for (const auto& [name, sigma] : noise_std) {
    const int index = measured.Find(name);
    if (index < 0) {
      throw config.Child("simulation").Child("noise").Child("std").Error(
          name, "not a measured signal" + DidYouMean(name, measured.Names()) + " (measured: " +
                    JoinNames(measured.Names()) + ")");
    }
    options->output_noise_std[static_cast<std::size_t>(index)] = sigma;
  }
}

// Every entry of `controllers:` (all are checked); `read->controllers` keeps those selected.
std::vector<ControllerEntry> ReadControllers(const ConfigNode& config, const ReadOptions& options,
                                             const ReadContext& context, ScenarioConfig* read) {
  const ConfigNode controllers = config.Child("controllers");
  std::vector<std::string> files;
  std::vector<ControllerEntry> all;
  for (const auto& name : controllers.Keys()) {
    ControllerEntry entry = ReadControllerEntry(name, controllers.Child(name), context);
    for (const std::string& file : {entry.gain_file, entry.mat_file}) {
      if (file.empty()) continue;
      if (std::find(files.begin(), files.end(), file) != files.end())
        throw controllers.Child(name).Error("", "its gain file '" + file + "' is already written by another controller");
      files.push_back(file);
    }
    if (options.only.empty() || name == options.only) read->controllers.push_back(entry);
    all.push_back(std::move(entry));
  }
  if (!options.only.empty() && read->controllers.empty()) {
    throw controllers.Error("", "no controller named '" + options.only + "'" + DidYouMean(options.only, controllers.Keys()) +
                                    " (--controller; the file has " + JoinNames(controllers.Keys()) + ")");
  }
  if (read->controllers.empty()) throw controllers.Error("", "needs at least one controller");
  read->subset = !options.only.empty();
  for (const auto& [name, file] : options.gains) {
    auto it = std::find_if(read->controllers.begin(), read->controllers.end(),
                           [&](const ControllerEntry& e) { return e.name == name; });
    if (it == read->controllers.end())
      throw InputError("--gains", 0, name, "no controller named '" + name + "' in " + config.file() +
                                               DidYouMean(name, controllers.Keys()));
    it->fly_gain_file = file;
  }
  return all;
}

// Explicit commands for the outputs any controller of the file tracks, and the scenario's
// references to controllers.
void ReadCommandsAndReferences(const ConfigNode& config, const ReadContext& context,
                               const std::vector<ControllerEntry>& all, ScenarioConfig* read) {
  ScenarioSpec& spec = *read->scenario;
  const ConfigNode node = config.Child("scenario");
  std::vector<std::string> tracked;
  for (const ControllerEntry& entry : all) {
    for (const auto& name : entry.type->TrackedOutputs(entry, context)) {
      if (std::find(tracked.begin(), tracked.end(), name) == tracked.end()) tracked.push_back(name);
    }
  }
  CheckPlots(tracked, read);
  if (const auto commands = node.OptionalChild("commands")) {
    std::vector<SignalInfo> layout;
    for (const auto& key : commands->Keys()) {
      if (std::find(tracked.begin(), tracked.end(), key) == tracked.end()) {
        throw commands->Error(key, "not an output any controller tracks" + DidYouMean(key, tracked) + " (tracked: " +
                                       JoinNames(tracked) + ")");
      }
      layout.push_back({key, SignalUnit(*read->design_plant, key), ""});
    }
    const sim::CommandSet set = sim::ReadCommands(*commands, SignalLayout(layout));
    for (int i = 0; i < set.size(); ++i) spec.commands.push_back(set.signal(i));
  }
  auto known = [&](const std::string& name) {
    return name.empty() || config.Child("controllers").Has(name);
  };
  if (!known(spec.position_reference)) {
    throw node.Error("position_reference", "no controller named '" + spec.position_reference + "'" +
                                               DidYouMean(spec.position_reference, config.Child("controllers").Keys()));
  }
  for (const Claim& claim : spec.claims) {
    const auto inputs = context.sim_plant->inputs().Names();
    if (!claim.input.empty() && context.sim_plant->inputs().Find(claim.input) < 0) {
      throw claim.location.Error("no plant input named '" + claim.input + "'" + DidYouMean(claim.input, inputs) +
                                 " (inputs: " + JoinNames(inputs) + ")");
    }
    for (const std::string* name : {&claim.controller, &claim.baseline}) {
      if (!known(*name)) {
        throw claim.location.Error("no controller named '" + *name + "'" +
                                   DidYouMean(*name, config.Child("controllers").Keys()) + " (controllers: " +
                                   JoinNames(config.Child("controllers").Keys()) + ")");
      }
    }
  }
}

}  // namespace

std::vector<std::string> PostcompensatorSpec::Names() const {
  std::vector<std::string> names;
  for (const Row& row : rows) names.push_back(row.name);
  return names;
}

Eigen::MatrixXd PostcompensatorSpec::Matrix(const SignalLayout& outputs) const {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(outputs.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < rows[i].terms.size(); ++k) {
      const auto& [output, weight] = rows[i].terms[k];
      const int index = outputs.Find(output);
      if (index < 0) {
        throw rows[i].where[k].Error("no output named '" + output + "'" + DidYouMean(output, outputs.Names()) +
                                     " (outputs: " + JoinNames(outputs.Names()) + ")");
      }
      T(static_cast<Eigen::Index>(i), index) += weight;
    }
  }
  return T;
}

const ControllerEntry* ScenarioConfig::FindController(const std::string& name) const {
  for (const ControllerEntry& entry : controllers) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

ScenarioConfig ReadScenarioConfig(const ConfigNode& config, const ReadOptions& options) {
  ScenarioConfig read;
  read.file = config.file();
  read.model = model::ReadModelSpec(config.Child("model"));
  read.design_plant = model::MakePlant(read.model);
  if (const auto plant = config.OptionalChild("plant")) read.plant = model::ReadModelSpec(*plant);
  const bool scenario_stage = options.stage == Stage::kScenario;
  const bool has_scenario = config.Has("scenario") || scenario_stage;
  if (options.stage == Stage::kTrim) {
    if (!config.Has("trim")) throw config.Error("trim", "the trim stage needs a trim: section");
  }
  if (options.stage != Stage::kTrim || config.Has("linearize") || config.Has("operating_point")) {
    read.operating = ReadOperatingSpec(config, *read.design_plant, options.stage >= Stage::kDesign || has_scenario);
  } else {
    OperatingSpec operating;
    operating.trim = trim::ReadTrimSetup(config.Child("trim"), *read.design_plant);
    read.operating = operating;
  }
  read.mfd.postcompensator_location = {config.file(), 0, "mfd.postcompensator"};
  if (const auto mfd = config.OptionalChild("mfd")) read.mfd = ReadMfdSection(*mfd);
  if (const auto design = config.OptionalChild("design")) read.design = ReadDesignSection(*design, *read.design_plant);
  if (const auto margins = config.OptionalChild("margins")) {
    read.margins.reset();
    if (margins->Get<bool>("enabled", true)) read.margins = design::ReadMarginOptions(*margins);
    if (const auto time_domain = margins->OptionalChild("time_domain")) {
      read.time_margins = ReadTimeMarginOptions(*time_domain);
    }
  }

  std::vector<std::pair<std::string, double>> noise_std;
  if (has_scenario) {
    read.scenario = ReadScenarioSection(config.Child("scenario"));
    ReadSimulationSection(config, &*read.scenario, &noise_std);
  } else if (config.Has("simulation")) {
    throw config.Error("simulation", "belongs to a scenario: (give scenario: too, or remove it)");
  }
  const std::vector<std::string> held = read.scenario ? read.scenario->hold_states : std::vector<std::string>{};
  read.sim_plant = read.plant || !held.empty() ? MakeSimulatedPlant(config, read, held) : read.design_plant;
  if (read.scenario) {
    ReadInputEvents(config.Child("scenario"), *read.sim_plant, &read.scenario->options);
    ReadInitialState(config.Child("scenario"), *read.sim_plant, &*read.scenario);
  }
  if (read.scenario && read.scenario->options.turbulence && !read.sim_plant->FeelsWind()) {
    throw config.Child("simulation").Error("turbulence", "the " + read.sim_plant->kind() +
                                                             " plant has no aerodynamics to feel a wind (turbulence "
                                                             "needs the helicopter or the quadrotor)");
  }

  const bool has_controllers = config.Has("controllers");
  if (options.stage == Stage::kDesign && !read.design && !has_controllers) {
    throw config.Error("design", "the design stage needs a design: section (or controllers:)");
  }
  if (has_controllers || has_scenario) {
    ReadContext context;
    context.design_plant = read.design_plant.get();
    context.sim_plant = read.sim_plant.get();
    context.postcompensator_names = read.mfd.postcompensator.Names();
    if (read.operating) {
      for (const auto& output : read.operating->linearize.outputs) context.linear_output_names.push_back(output.name);
    }
    if (context.linear_output_names.empty()) context.linear_output_names = read.design_plant->outputs().Names();
    context.controller_rate_hz = read.scenario ? read.scenario->options.controller_rate_hz : 100.0;
    const std::vector<ControllerEntry> all = ReadControllers(config, options, context, &read);
    if (read.scenario) {
      ReadCommandsAndReferences(config, context, all, &read);
      ReadNoise(config, noise_std, sim::MeasuredLayout(*read.sim_plant, read.scenario->options),
                &read.scenario->options);
    }
  } else if (!options.gains.empty()) {
    throw InputError("--gains", 0, "", config.file() + " has no controllers: section");
  }
  if (const auto campaign = config.OptionalChild("campaign")) {
    if (!read.scenario) throw config.Error("campaign", "a campaign flies a scenario: give scenario: and controllers:");
    read.campaign = ReadCampaignSpec(*campaign, *read.sim_plant);
    if (read.campaign->turbulence_scale && !read.scenario->options.turbulence) {
      throw campaign->Error("turbulence_scale", "scales the intensities of simulation.turbulence: give that section");
    }
  }
  config.CheckAllKeysUsed();
  read.resolved = config.Resolved();
  return read;
}

ScenarioConfig ReadScenarioConfigText(const std::string& yaml, const std::string& label, const ReadOptions& options) {
  return ReadScenarioConfig(ConfigNode::Parse(yaml, label), options);
}

std::pair<std::string, std::filesystem::path> ParseGainsOption(const std::string& text) {
  const auto cut = text.find('=');
  if (cut == std::string::npos || cut == 0 || cut + 1 == text.size()) {
    throw InputError("--gains", 0, text, "expected NAME=FILE (a controller of the configuration and its gain file)");
  }
  return {text.substr(0, cut), std::filesystem::path(text.substr(cut + 1))};
}

}  // namespace heliadapt::scenario
