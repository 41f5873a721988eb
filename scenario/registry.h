#pragma once
// The controller registry: how a `controllers:` entry becomes a flown controller.
//
//   controllers:
//     NAME:                      # free name, the controller's name in every report
//       type: adaptive           # a registered type (default: NAME, so `adaptive: {...}` works)
//       design: {...}            # the linear design of its (initial) gains, for types that have one
//       adaptation: {...}        # the adaptive law's options, for adaptive types
//       servo_compensation: {pole: 400}   # optional servo lead (sim/servo_compensation.h)
//
// Each type registers four things: how to read its entry (once, before any long work), which
// outputs it tracks, how to design it (a gain file, or nothing for laws that need no linear
// design), and how to build the adapt::Controller that flies. Built-in types (docs/cli.md):
//   adaptive, fixed_pp         Bezout pole placement (eq. 43), adaptive (eqs. 34-42) or fixed
//   full_state_adaptive, lq    the LQ design, adaptive (eqs. 44-47) or fixed
//   di                         dynamic inversion with integral action
//   cascade, mit_mrac, spr_mrac, modified_mrac   seed 000's quadrotor altitude laws
//   mrac, cmrac, vs_mrac, uv_mrac, smooth_sliding, b_mrac, uvc   the MRAC family of seeds 002-004
// A new law is one new ControllerType registered with RegisterControllerType; nothing else in
// the scenario library names a type.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "adapt/controller.h"
#include "core/config.h"
#include "core/signals.h"
#include "design/design.h"
#include "design/gain_file.h"
#include "design/margins.h"
#include "heli_model/plant.h"
#include "linearize/linearize.h"
#include "mfd/mfd.h"
#include "sim/servo_compensation.h"

namespace heliadapt::scenario {

class ControllerType;

/// A type's options as its reader produced them (each type derives its own).
class ControllerOptions {
 public:
  virtual ~ControllerOptions() = default;
};

/// One entry of `controllers:`, read.
struct ControllerEntry {
  std::string name;                     ///< the key: the controller's name in the reports
  const ControllerType* type = nullptr;  ///< registered type (never null once read)
  std::shared_ptr<const ControllerOptions> options;
  std::string gain_file;                ///< written under --out (empty: the type writes none)
  std::string mat_file;                 ///< MATLAB copy of the gain file (empty: none)
  /// A saved gain file to fly instead of designing (`--gains NAME=FILE`).
  std::filesystem::path fly_gain_file;
  ConfigLocation location;
};

/// What a type needs to read its entry: the models and the names known before any trim.
struct ReadContext {
  const model::Plant* design_plant = nullptr;
  const model::Plant* sim_plant = nullptr;
  std::vector<std::string> postcompensator_names;  ///< rows of T of `mfd:` (empty: none)
  /// The linear model's outputs as far as they are known before linearizing (linearize.outputs,
  /// else the plant's measured outputs).
  std::vector<std::string> linear_output_names;
  double controller_rate_hz = 100.0;
};

/// One linearized design point.
struct OperatingModel {
  bool ok = false;
  std::string failure;  ///< "trim_not_converged" or the linearize termination
  std::string message;
  linearize::LinearizeResult linear;
  Eigen::VectorXd x0, u0;                ///< plant state and input (full, as the plant defines them)
  std::optional<double> schedule_value;  ///< set for the points of a schedule
};

/// What the controllers are designed and built with, once the design points exist.
struct DesignContext {
  const model::Plant* design_plant = nullptr;
  /// Every design point: one, or a trim schedule's points (then each controller is a
  /// gain-scheduled blend, adapt/scheduled.h). Never empty.
  std::vector<const OperatingModel*> points;
  bool schedule_periodic = false;               ///< the schedule closes on itself (a circle)
  std::vector<std::string> scheduling_outputs;  ///< commanded outputs that define the schedule
  std::vector<std::string> postcompensator_names;  ///< names of the rows of T
  Eigen::MatrixXd postcompensator;              ///< T over the linear model's outputs (may be empty)
  mfd::MfdOptions mfd_options;
  /// The margins every linear design reports (null: none are computed).
  const design::MarginOptions* margins = nullptr;
  SignalLayout measured;                        ///< what the simulated plant measures
  double controller_rate_hz = 100.0;
  /// Design provenance written into gain files (the resolved linearize: and mfd: sections).
  nlohmann::json linearize_section = nlohmann::json::object();
  nlohmann::json mfd_section = nlohmann::json::object();
  const OperatingModel& operating() const { return *points.front(); }
};

/// A designed (or loaded) controller, or why it could not be designed.
struct ControllerDesign {
  std::string name;
  bool ok = false;
  std::string failure, message;          ///< numerical failure of the design
  std::optional<design::GainFile> gains;  ///< the gains (none for laws without a linear design)
  std::vector<design::PointDesign> points;  ///< the design at each point (empty when loaded)
  std::filesystem::path loaded_from;     ///< the gain file flown instead of a design (else empty)
  std::string summary;
  /// The stability margins of the designed loop at each point (docs/margins.md), when the
  /// scenario computes them; empty for laws without a linear design and loaded gain files.
  std::vector<design::MarginAnalysis> margins;
};

/// Facts about a built controller for the reports (what the adapt::Controller interface does
/// not say on its own).
struct ControllerFacts {
  std::optional<int> num_trim_parameters, realized_filter_states;
  std::optional<std::vector<std::string>> unmeasured_design_states;
  std::optional<sim::ServoCompensationOptions> servo_compensation;
};

struct BuiltController {
  std::unique_ptr<adapt::Controller> controller;
  ControllerFacts facts;
};

class ControllerType {
 public:
  virtual ~ControllerType() = default;
  /// The name of `type:`.
  virtual std::string name() const = 0;
  /// One line for `--help` style listings.
  virtual std::string description() const = 0;
  /// Reads the entry's keys other than `type:` (InputError for bad options or a model the
  /// type's assumptions do not hold for). Also fills entry->gain_file / mat_file.
  virtual std::shared_ptr<const ControllerOptions> ReadOptions(const ConfigNode& node, const ReadContext& context,
                                                               ControllerEntry* entry) const = 0;
  /// The commanded outputs in command order (names known before any trim).
  virtual std::vector<std::string> TrackedOutputs(const ControllerEntry& entry, const ReadContext& context) const = 0;
  /// Checks the entry against the linear design points (names the design refers to, the
  /// plant's shape) and returns the outputs it tracks there, in command order. InputError at
  /// the entry's keys. The default checks nothing and returns the TrackedOutputs it was read with.
  virtual std::vector<std::string> Check(const ControllerEntry& entry, const DesignContext& context) const;
  /// Designs at every point of `context`. Numerical failures come back in the result.
  virtual ControllerDesign Design(const ControllerEntry& entry, const DesignContext& context) const = 0;
  /// Checks that a saved gain file fits this entry and the scenario's design point (kind,
  /// model, inputs, outputs, operating point); InputError naming the mismatch.
  virtual void CheckGainFile(const ControllerEntry& entry, const design::GainFile& file, const DesignContext& context,
                             const std::string& file_label) const = 0;
  /// A fresh controller from a successful design (call once per flight).
  virtual BuiltController Build(const ControllerEntry& entry, const ControllerDesign& design,
                                const DesignContext& context) const = 0;
};

/// The registered type named `name`, or nullptr.
const ControllerType* FindControllerType(const std::string& name);
/// Every registered type's name, in registration order (built-ins first).
std::vector<std::string> ControllerTypeNames();
/// Adds a type; throws std::invalid_argument when the name is taken.
void RegisterControllerType(std::shared_ptr<const ControllerType> type);

/// Reads `controllers.NAME` into an entry (the type from `type:`, default NAME). InputError for
/// an unknown type (the message lists the registered ones) or bad options.
ControllerEntry ReadControllerEntry(const std::string& name, const ConfigNode& node, const ReadContext& context);

}  // namespace heliadapt::scenario
