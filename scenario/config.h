#pragma once
// The whole configuration of a pipeline run, read once, by one reader per section, into plain
// data (no configuration node inside):
//   model:            the design model (heli_model/model_factory.h ReadModelSpec)
//   plant:            the simulated plant (default: the model), optionally with servos
//   trim: | operating_point:   the design point (trim/trim.h, linearize/linearize.h)
//   linearize:        reductions and outputs (linearize/linearize.h), trim_point
//   mfd:              MFD options, postcompensator T, uncertainty box
//   design:           one design for `heliadapt design` (design/design.h)
//   scenario:, simulation:     the closed-loop scenario (scenario/spec.h)
//   controllers:      the controllers to design and fly (scenario/registry.h)
// Every command reads the same file the same way: the sections its stage needs must be there,
// the sections of later stages are read too (so their keys are checked) and then not used, so
// `heliadapt linearize --config examples/pipeline_helicopter.yaml` linearizes exactly what the
// pipeline flies.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/config.h"
#include "design/design.h"
#include "design/gain_file.h"
#include "design/margins.h"
#include "heli_model/model_factory.h"
#include "linearize/linearize.h"
#include "mfd/mfd.h"
#include "scenario/campaign.h"
#include "scenario/registry.h"
#include "scenario/spec.h"
#include "scenario/time_margins.h"
#include "trim/trim.h"

namespace heliadapt::scenario {

/// The stage a command runs: which sections must be present.
enum class Stage {
  kTrim,       ///< model, trim
  kLinearize,  ///< model, trim or operating_point
  kMfd,        ///< as kLinearize (mfd optional)
  kDesign,     ///< as kLinearize, and design or controllers
  kScenario,   ///< as kLinearize, and scenario and controllers
};

/// `trim:` or `operating_point:`, and `linearize:`.
struct OperatingSpec {
  std::optional<trim::TrimSetup> trim;
  /// operating_point: {state, input} as the plant's full state and input.
  std::optional<std::pair<Eigen::VectorXd, Eigen::VectorXd>> point;
  linearize::LinearizeOptions linearize;
  /// The trim point to linearize at; -1: every point of a trim schedule.
  int trim_point = 0;
  bool periodic_schedule = false;  ///< the trim schedule is a circle (closes on itself)
  ConfigLocation linearize_location;
};

/// `mfd.postcompensator: [OUTPUT | {name, terms: {OUTPUT: weight}}, ...]`: the rows of T.
struct PostcompensatorSpec {
  struct Row {
    std::string name;
    std::vector<std::pair<std::string, double>> terms;
    std::vector<ConfigLocation> where;  ///< one per term
  };
  std::vector<Row> rows;
  bool empty() const { return rows.empty(); }
  std::vector<std::string> Names() const;
  /// T (rows x p) over `outputs`; InputError at the term naming an output that does not exist.
  Eigen::MatrixXd Matrix(const SignalLayout& outputs) const;
};

/// `mfd:`.
struct MfdSection {
  mfd::MfdOptions options;
  PostcompensatorSpec postcompensator;
  /// uncertainty_box: {PARAMETER: relative half-width} (at most 8 parameters).
  std::vector<std::pair<std::string, double>> uncertainty_box;
  ConfigLocation box_location;
  /// Where a postcompensator that does not make z = T y square is reported: mfd.postcompensator,
  /// or the `mfd:` section (or the file) when there is none.
  ConfigLocation postcompensator_location;
};

/// `design:` of `heliadapt design`.
struct DesignSection {
  design::DesignSpec spec;
  std::string gain_file = "gains.json";  ///< relative to --out
  std::string mat_file;                  ///< MATLAB copy (empty: none)
  /// schedule: {variable: point_index | STATE, interpolation: linear | nearest}.
  design::GainSchedule schedule{"point_index", "1", "linear"};
  int schedule_state = -1;  ///< plant state index of the scheduling variable (-1: point index)
};

struct ScenarioConfig {
  std::string file;                                ///< the configuration file
  model::ModelSpec model;                          ///< `model:`: the design model
  std::shared_ptr<const model::Plant> design_plant;
  std::optional<model::ModelSpec> plant;           ///< `plant:` when given
  /// The simulated plant: `plant:` (or the model), its held states applied.
  std::shared_ptr<const model::Plant> sim_plant;
  std::optional<OperatingSpec> operating;          ///< absent only for the trim stage without trim
  MfdSection mfd;
  std::optional<DesignSection> design;
  std::optional<ScenarioSpec> scenario;            ///< `scenario:` with `simulation:`
  std::optional<CampaignSpec> campaign;            ///< `campaign:` (scenario/campaign.h)
  /// `margins:`: the stability margins of every linear design (docs/margins.md), computed
  /// with the design unless `margins: {enabled: false}`.
  std::optional<design::MarginOptions> margins = design::MarginOptions{};
  /// `margins.time_domain:` the time-domain margins compare and pipeline fly (none when absent).
  std::optional<TimeMarginOptions> time_margins;
  std::vector<ControllerEntry> controllers;        ///< in file order
  bool subset = false;  ///< `controllers` holds only the entry ReadOptions::only selected
  /// The configuration as read, defaults filled in (reports and gain files echo it).
  nlohmann::json resolved;

  /// The entry named `name`, or nullptr.
  const ControllerEntry* FindController(const std::string& name) const;
};

struct ReadOptions {
  Stage stage = Stage::kScenario;
  std::string only;  ///< keep just this controller (`simulate --controller NAME`)
  /// Saved gain files to fly instead of designing (`--gains NAME=FILE`).
  std::vector<std::pair<std::string, std::filesystem::path>> gains;
};

/// Reads every section present (InputError naming file, line, key and what was expected).
/// Builds the plants (parameter files are part of the configuration) but solves nothing.
ScenarioConfig ReadScenarioConfig(const ConfigNode& config, const ReadOptions& options = {});

/// The same for a configuration given as text (tests, scripts): `label` names it in errors.
/// Relative paths resolve against the current directory.
ScenarioConfig ReadScenarioConfigText(const std::string& yaml, const std::string& label,
                                      const ReadOptions& options = {});

/// `--gains NAME=FILE` into (NAME, FILE); InputError when the form is wrong.
std::pair<std::string, std::filesystem::path> ParseGainsOption(const std::string& text);

}  // namespace heliadapt::scenario
