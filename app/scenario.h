#pragma once
// A closed-loop scenario (issue 7): the simulated plant, the commands, the timing, the phases
// over which metrics are taken, the plots, and the paper's claims to check. Shared by
// `heliadapt simulate` (one controller), `compare` (all configured controllers) and
// `pipeline` (every stage, then compare).
//
//   plant: {params: xcell60, perturb: {m_e: {scale: 1.2}}, servos: true}  # default: model
//   scenario:
//     name: task3_vertical_steps
//     description: "..."
//     duration: 120                 # s
//     adaptation_stop: 80           # s, every adaptive controller (default: never)
//     commands: {w: {unit: ft/s, initial: -5, steps: [[10, -10], ...]}}  # sim/commands.h
//                                   # tracked outputs without a command are held at trim
//     phases: [{name: adapting, start: 0, end: 80}, ...]   # default: before/after the stop
//     cycles: {period: 30, start: 0}                       # optional per-cycle metrics
//     position_reference: fixed_pp  # optional: horizontal position error of every controller
//                                   # against this controller flown on the design model
//     position_self_reference: false  # also: every controller against itself flown on the
//                                   # design model (what the plant error alone displaces)
//     plots: [{y: w}, {x: y, y: x, unit: ft, window: [0, 30], title: ...}]
//     claims: [{text, metric, output, phase, controller, baseline, paper}]
//   simulation: {plant_step: 0.001, controller_rate: 100, trace_interval: 0.05,
//                hold_states: [v, p, r]   # held at trim (heli_model/held_states_plant.h)
//                measure: outputs | all_states, saturate_inputs: false,
//                max_speed: 100, max_rate: 20, noise: {seed: 1, std: {OUTPUT: value}}}

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/controllers.h"
#include "app/stages.h"
#include "core/config.h"
#include "heli_model/plant.h"
#include "sim/closed_loop.h"
#include "sim/commands.h"

namespace heliadapt::app {

struct Phase {
  std::string name;
  double t0_s = 0.0, t1_s = 0.0;
};

struct PlotRequest {
  std::string x = "t", y;         ///< trace column names (y without suffix: NAME_out or NAME)
  std::string unit;               ///< display unit ("ft", "ft/s", "deg", "deg/s"; empty: SI)
  std::string x_unit;
  std::string title, file;
  double t0_s = -1e300, t1_s = 1e300;
};

/// A claim of the paper to check from the measured metrics: `controller` against `baseline`
/// on `metric` of `output` in `phase` ("reduction" = 1 - controller / baseline).
struct Claim {
  std::string text, metric, output, phase, controller, baseline, paper;
};

struct ScenarioSpec {
  std::string name, description;
  sim::SimulationOptions options;
  std::optional<ConfigNode> commands_node;
  std::vector<Phase> phases;
  double cycle_period_s = 0.0, cycle_start_s = 0.0;
  std::string position_reference;
  bool position_self_reference = false;
  std::vector<PlotRequest> plots;
  std::vector<Claim> claims;
  std::string measure = "outputs";
  std::vector<std::pair<std::string, double>> noise_std;
};

/// Reads `scenario:` and the optional `simulation:` (InputError naming the key).
ScenarioSpec ReadScenario(const ConfigNode& config);

/// Everything simulate/compare/pipeline need, read before any long work.
struct ScenarioSetup {
  std::unique_ptr<model::Plant> design_plant, sim_plant;
  Sections sections;
  std::vector<OperatingModel> operating_points;  ///< one, or every point of a trim schedule
  OperatingModel& operating() { return operating_points.front(); }
  ControllerContext context;
  ScenarioSpec scenario;
  std::vector<ControllerSpec> controllers;
  nlohmann::json trim_report;
  /// Commands given in the configuration (SI); tracked outputs without one are held at trim.
  std::vector<sim::CommandSignal> explicit_signals;
  /// Initial state of the simulated plant: the design trim, added servos at the trim input.
  Eigen::VectorXd sim_x0;
};

/// Reads the whole configuration, trims and linearizes the design point (fast), reads every
/// controller. `only`: keep just this controller (simulate --controller). A trim or
/// linearization failure throws NumericalFailure (after `report` holds the trim).
ScenarioSetup ReadScenarioSetup(const ConfigNode& config, const std::string& only, nlohmann::json& report);

/// Designs every controller, simulates each on the scenario, writes gain files, traces,
/// plots and report.md under `out_dir`, fills `report` (compare.json's fields) and returns
/// the human summary. Throws NumericalFailure (exit 3) when a design failed or a run
/// diverged, after everything else was written.
std::string RunScenario(ScenarioSetup& setup, const std::filesystem::path& out_dir, const nlohmann::json& resolved,
                        nlohmann::json& report);

}  // namespace heliadapt::app
