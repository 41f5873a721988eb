// The built-in controller types (scenario/registry.h lists them): the linear designs of the
// paper (Bezout pole placement, LQ, dynamic inversion), each flown as designed or adapted, and
// seed 000's quadrotor altitude laws.
#include <algorithm>
#include <cmath>

#include "adapt/gains.h"
#include "adapt/mrac.h"
#include "adapt/options_config.h"
#include "adapt/scheduled.h"
#include "core/error.h"
#include "core/version.h"
#include "design/gain_schedule.h"
#include "scenario/builtin_types.h"
#include "scenario/internal.h"
#include "sim/markdown.h"
#include "sim/measurement.h"

namespace heliadapt::scenario {
namespace {

using design::DesignKind;

/// The options every linearly designed type reads.
struct LinearDesignOptions : ControllerOptions {
  design::DesignSpec design;
  std::optional<sim::ServoCompensationOptions> servo_compensation;
  nlohmann::json design_section;  ///< the resolved `design:` of the entry (gain-file provenance)
  adapt::PolePlacementOptions pole_placement;  ///< adaptive, fixed_pp
  adapt::FullStateOptions full_state;          ///< full_state_adaptive, lq
};

const LinearDesignOptions& LinearOptions(const ControllerEntry& entry) {
  return static_cast<const LinearDesignOptions&>(*entry.options);
}

/// Re-raises an InputError of a gain file or a controller at the controller's entry.
template <typename Make>
auto AtEntry(const ControllerEntry& entry, Make make) {
  try {
    return make();
  } catch (const InputError& error) {
    throw entry.location.Error(error.key() + ": " + error.problem());
  }
}

/// Designs from a `design:` section at every point of a (possibly scheduled) context, writes a
/// gain file per the design, and flies it through the design coordinates (sim/measurement.h).
class LinearDesignType : public ControllerType {
 public:
  LinearDesignType(std::string name, std::string description, std::vector<DesignKind> kinds, bool adaptive)
      : name_(std::move(name)), description_(std::move(description)), kinds_(std::move(kinds)), adaptive_(adaptive) {}

  std::string name() const override { return name_; }
  std::string description() const override { return description_; }

  std::shared_ptr<const ControllerOptions> ReadOptions(const ConfigNode& node, const ReadContext& context,
                                                       ControllerEntry* entry) const override {
    auto options = std::make_shared<LinearDesignOptions>();
    const ConfigNode design_node = node.Child("design");
    options->design = design::ReadDesignSpec(design_node);
    if (std::find(kinds_.begin(), kinds_.end(), options->design.kind) == kinds_.end()) {
      std::vector<std::string> names;
      for (const auto kind : kinds_) names.push_back(design::DesignKindName(kind));
      throw design_node.Error("kind", "controller type '" + name_ + "' needs a design of kind " + JoinNames(names));
    }
    entry->gain_file = ReadOutputFileName(design_node, "gain_file", "gains_" + entry->name + ".json");
    entry->mat_file = ReadOutputFileName(design_node, "mat_file", "");
    if (const auto servo = node.OptionalChild("servo_compensation")) {
      options->servo_compensation = sim::ReadServoCompensation(*servo, *context.design_plant, context.controller_rate_hz);
    }
    const auto adaptation = node.OptionalChild("adaptation");
    if (adaptation && !adaptive_) throw node.Error("adaptation", "'" + name_ + "' is a fixed controller");
    ReadLaw(adaptation ? &*adaptation : nullptr, context, options.get());
    if (IsFullState() && options->design.tracked_outputs().empty()) {
      throw design_node.Error(design::DesignKindName(options->design.kind),
                              "simulations need tracked_outputs (the commanded outputs)");
    }
    options->design_section = design_node.ResolvedHere();
    return options;
  }

  std::vector<std::string> TrackedOutputs(const ControllerEntry& entry, const ReadContext& context) const override {
    if (IsFullState()) return LinearOptions(entry).design.tracked_outputs();
    if (!context.postcompensator_names.empty()) return context.postcompensator_names;
    return context.linear_output_names;
  }

  std::vector<std::string> Check(const ControllerEntry& entry, const DesignContext& context) const override {
    const linearize::LinearModel& model = context.operating().linear.model;
    design::ResolveDesignOptions(LinearOptions(entry).design, model);
    if (!IsFullState() && context.postcompensator.size() == 0 && model.num_outputs() != model.num_inputs()) {
      throw entry.location.Error("pole placement needs a square plant (the model has " +
                                 std::to_string(model.num_outputs()) + " outputs and " +
                                 std::to_string(model.num_inputs()) + " inputs): give mfd.postcompensator");
    }
    return ExpectedTracked(entry, context.operating(), context);
  }

  ControllerDesign Design(const ControllerEntry& entry, const DesignContext& context) const override {
    const LinearDesignOptions& options = LinearOptions(entry);
    ControllerDesign result;
    result.name = entry.name;
    const bool scheduled = context.points.size() > 1;
    for (std::size_t k = 0; k < context.points.size(); ++k) {
      const linearize::LinearModel& model = context.points[k]->linear.model;
      design::DesignOptions design = design::ResolveDesignOptions(options.design, model);
      design.bezout.mfd = context.mfd_options;
      design.bezout.postcompensator = context.postcompensator;
      design::PointDesign& d = result.points.emplace_back(design::DesignPoint(model, design));
      if (scheduled) d.point.schedule_value = static_cast<double>(k), d.report["schedule_value"] = static_cast<double>(k);
      if (d.ok && context.margins) result.margins.push_back(AddMargins(model, options.design.kind, *context.margins, &d));
      if (k == 0) result.summary = d.summary;
      if (!d.ok) {
        result.failure = d.failure;
        result.message = (scheduled ? "point " + std::to_string(k) + ": " : std::string()) + d.message;
        return result;
      }
    }
    design::GainFileProvenance provenance;
    provenance.model = {{"kind", context.design_plant->kind()}, {"provenance", context.design_plant->ProvenanceJson()}};
    provenance.design_options = {{"controller", entry.name},
                                 {"design", options.design_section},
                                 {"linearize", context.linearize_section},
                                 {"mfd", context.mfd_section}};
    // A gain file flown without its servo lead diverges (docs/scenarios.md): it says so.
    if (options.servo_compensation) provenance.design_options["servo_compensation"] = options.servo_compensation->ToJson();
    std::optional<design::GainSchedule> schedule;
    if (scheduled) schedule = design::GainSchedule{"point_index", "1", "linear"};
    result.gains = design::AssembleGainFile(design::DesignKindName(options.design.kind), result.points, schedule,
                                            provenance, kVersion);
    if (options.servo_compensation) {
      const std::string pole = sim::FormatSignificant(options.servo_compensation->pole_rad_s, 4);
      result.summary += "\nservo compensation: the servos look like " + pole + "^2 / (s + " + pole + ")^2";
    }
    result.ok = true;
    return result;
  }

  void CheckGainFile(const ControllerEntry& entry, const design::GainFile& file, const DesignContext& context,
                     const std::string& label) const override {
    std::vector<std::string> kinds;
    for (const auto kind : kinds_) kinds.push_back(design::DesignKindName(kind));
    if (std::find(kinds.begin(), kinds.end(), file.kind) == kinds.end()) {
      throw InputError(label, 0, "kind", "is '" + file.kind + "': controller '" + entry.name + "' (type " + name_ +
                                             ") flies " + JoinNames(kinds));
    }
    CheckGainFileAgainstScenario(file, context, label);
    for (std::size_t k = 0; k < file.points.size(); ++k) {
      const std::string base = "points[" + std::to_string(k) + "].matrices.";
      const linearize::LinearModel& model = context.points[k]->linear.model;
      if (IsFullState()) {
        const design::GainMatrix* C_t = file.points[k].Find("C_t");
        if (C_t == nullptr) throw InputError(label, 0, base + "C_t", "missing");
        const std::vector<std::string> want = ExpectedTracked(entry, *context.points[k], context);
        if (C_t->rows.Names() != want) {
          throw InputError(label, 0, base + "C_t.rows",
                           "the gains track " + JoinNames(C_t->rows.Names()) + ", the scenario's " + entry.name +
                               " tracks " + JoinNames(want));
        }
        continue;
      }
      // Output feedback: the gains hold T over the model's outputs; it must be the scenario's.
      const design::GainMatrix* T = file.points[k].Find("T");
      if (T == nullptr) throw InputError(label, 0, base + "T", "missing");
      const Eigen::MatrixXd want = context.postcompensator.size()
                                       ? context.postcompensator
                                       : Eigen::MatrixXd::Identity(model.num_outputs(), model.num_outputs());
      if (T->cols.Names() != model.outputs.Names() || T->values.rows() != want.rows() ||
          !T->values.isApprox(want, 1e-12)) {
        throw InputError(label, 0, base + "T",
                         "the gains were designed for another postcompensator (the tracked outputs z = T y differ "
                         "from the scenario's mfd.postcompensator over " + JoinNames(model.outputs.Names()) + ")");
      }
    }
  }

  BuiltController Build(const ControllerEntry& entry, const ControllerDesign& design,
                        const DesignContext& context) const override {
    HELIADAPT_CHECK(design.ok && design.gains, "Build needs a successful design");
    const design::GainFile& file = *design.gains;
    const std::string label = design.loaded_from.empty() ? entry.gain_file : design.loaded_from.string();
    BuiltController built;
    if (context.points.size() == 1) {
      built.controller = MakePoint(entry, context, *context.points.front(), file, file.points.front(), label, &built.facts);
    } else {
      std::vector<std::unique_ptr<adapt::Controller>> points;
      std::vector<Eigen::VectorXd> anchors;
      for (std::size_t k = 0; k < context.points.size(); ++k) {
        points.push_back(MakePoint(entry, context, *context.points[k], file, file.points[k], label, &built.facts));
        anchors.push_back(points.back()->TrackedOutputs());
      }
      const SignalLayout& tracked = points.front()->commanded_outputs();
      std::vector<bool> entries;
      for (std::size_t i = 0; i < tracked.size(); ++i) {
        const auto& by = context.scheduling_outputs;
        entries.push_back(std::find(by.begin(), by.end(), tracked[i].name) != by.end());
      }
      if (std::find(entries.begin(), entries.end(), true) == entries.end()) entries.assign(entries.size(), true);
      built.controller = std::make_unique<adapt::ScheduledController>(std::move(points), std::move(anchors), entries,
                                                                      context.schedule_periodic);
    }
    if (const auto& servo = LinearOptions(entry).servo_compensation) {
      built.controller = std::make_unique<sim::ServoCompensatedController>(std::move(built.controller), *servo,
                                                                           context.design_plant->num_inputs());
      built.facts.servo_compensation = *servo;
    }
    return built;
  }

 protected:
  virtual bool IsFullState() const = 0;
  virtual void ReadLaw(const ConfigNode* adaptation, const ReadContext& context, LinearDesignOptions* options) const = 0;
  /// The point controller in the design's coordinates (without the design-coordinates wrapper).
  virtual std::unique_ptr<adapt::Controller> MakeInner(const ControllerEntry& entry, const DesignContext& context,
                                                       const OperatingModel& at, const design::GainFile& file,
                                                       const design::GainPoint& point, const std::string& label,
                                                       sim::DesignMeasurementSpec* measurement,
                                                       ControllerFacts* facts) const = 0;

  /// The tracked output names at a point: the rows of T (or the model's outputs) for output
  /// feedback, the design's tracked outputs for full-state designs.
  std::vector<std::string> ExpectedTracked(const ControllerEntry& entry, const OperatingModel& at,
                                           const DesignContext& context) const {
    if (IsFullState()) return LinearOptions(entry).design.tracked_outputs();
    if (!context.postcompensator_names.empty()) return context.postcompensator_names;
    return at.linear.model.outputs.Names();
  }

  bool adaptive() const { return adaptive_; }

 private:
  std::unique_ptr<adapt::Controller> MakePoint(const ControllerEntry& entry, const DesignContext& context,
                                               const OperatingModel& at, const design::GainFile& file,
                                               const design::GainPoint& point, const std::string& label,
                                               ControllerFacts* facts) const {
    const linearize::LinearModel& model = at.linear.model;
    sim::DesignMeasurementSpec measurement;
    measurement.plant_outputs = context.measured;
    measurement.design_states = model.states;
    measurement.xi0 = model.x0;
    std::unique_ptr<adapt::Controller> inner =
        MakeInner(entry, context, at, file, point, label, &measurement, facts);
    auto wrapped = AtEntry(entry, [&] {
      return std::make_unique<sim::DesignCoordinatesController>(std::move(inner), measurement);
    });
    facts->unmeasured_design_states = wrapped->unmeasured_states();
    return wrapped;
  }

  std::string name_, description_;
  std::vector<DesignKind> kinds_;
  bool adaptive_;
};

class PolePlacementType final : public LinearDesignType {
 public:
  explicit PolePlacementType(bool adaptive)
      : LinearDesignType(adaptive ? "adaptive" : "fixed_pp",
                         adaptive ? "augmented adaptive pole placement (eqs. 34-42), initial gains by eq. 43"
                                  : "fixed pole placement (eq. 22), the adaptive controller frozen at eq. 43",
                         {DesignKind::kBezout, DesignKind::kFixedPp}, adaptive) {}

 protected:
  bool IsFullState() const override { return false; }
  void ReadLaw(const ConfigNode* adaptation, const ReadContext& context, LinearDesignOptions* options) const override {
    options->pole_placement = adapt::ReadPolePlacementOptions(adaptation, adaptive(), context.controller_rate_hz);
  }
  std::unique_ptr<adapt::Controller> MakeInner(const ControllerEntry& entry, const DesignContext& context,
                                               const OperatingModel& at, const design::GainFile& file,
                                               const design::GainPoint& point, const std::string& label,
                                               sim::DesignMeasurementSpec* measurement,
                                               ControllerFacts* facts) const override {
    const model::Plant& plant = *context.design_plant;
    const linearize::LinearModel& model = at.linear.model;
    adapt::PolePlacementGains gains = AtEntry(
        entry, [&] { return adapt::PolePlacementGainsFromGainPoint(file, point, label, plant.inputs(), at.u0); });
    gains.y0 = model.C * model.x0;
    const Eigen::MatrixXd T = context.postcompensator.size()
                                  ? context.postcompensator
                                  : Eigen::MatrixXd::Identity(model.num_outputs(), model.num_outputs());
    std::vector<SignalInfo> tracked;
    const std::vector<std::string> names = ExpectedTracked(entry, at, context);
    for (const std::string& name : names) {
      const int single = model.outputs.Find(name);
      tracked.push_back({name, single >= 0 ? model.outputs[static_cast<std::size_t>(single)].unit : "mixed",
                         "tracked output z (eq. 32)"});
    }
    auto controller = AtEntry(entry, [&] {
      return std::make_unique<adapt::PolePlacementController>(gains, LinearOptions(entry).pole_placement,
                                                              SignalLayout(tracked), model.num_outputs(),
                                                              plant.num_inputs());
    });
    facts->num_trim_parameters = controller->num_trim_parameters();
    facts->realized_filter_states = controller->realized_filter_states();
    measurement->C_d = model.C;
    measurement->tracked = SignalLayout(tracked);
    measurement->M_t = T;
    return controller;
  }
};

class FullStateType final : public LinearDesignType {
 public:
  explicit FullStateType(bool adaptive)
      : LinearDesignType(adaptive ? "full_state_adaptive" : "lq",
                         adaptive ? "full-state adaptive law (eqs. 44-47) from the LQ gains"
                                  : "LQ baseline, full state (eq. 44 with fixed gains)",
                         {DesignKind::kLq}, adaptive) {}

 protected:
  bool IsFullState() const override { return true; }
  void ReadLaw(const ConfigNode* adaptation, const ReadContext& context, LinearDesignOptions* options) const override {
    options->full_state = adapt::ReadFullStateOptions(adaptation, adaptive(), context.controller_rate_hz);
  }
  std::unique_ptr<adapt::Controller> MakeInner(const ControllerEntry& entry, const DesignContext& context,
                                               const OperatingModel& at, const design::GainFile& /*file*/,
                                               const design::GainPoint& point, const std::string& label,
                                               sim::DesignMeasurementSpec* measurement,
                                               ControllerFacts* /*facts*/) const override {
    const model::Plant& plant = *context.design_plant;
    const linearize::LinearModel& model = at.linear.model;
    if (point.Find("N_r") == nullptr) {
      throw LinearOptions(entry).design.lq.location.Error(
          "no command prefilter N_r for the tracked outputs (their DC gain is singular: e.g. a rate such as r with "
          "its angle psi in the state); track other outputs");
    }
    const adapt::FullStateGains gains =
        AtEntry(entry, [&] { return adapt::FullStateGainsFromGainPoint(point, label, plant.inputs(), at.u0); });
    const SignalLayout tracked = TrackedLayout(entry, model);
    auto controller = AtEntry(entry, [&] {
      return std::make_unique<adapt::FullStateController>(gains, LinearOptions(entry).full_state, tracked,
                                                          model.num_states(), plant.num_inputs());
    });
    measurement->C_d = Eigen::MatrixXd::Identity(model.num_states(), model.num_states());
    measurement->tracked = tracked;
    measurement->M_t = gains.C_t;
    return controller;
  }

 private:
  SignalLayout TrackedLayout(const ControllerEntry& entry, const linearize::LinearModel& model) const {
    std::vector<int> rows;
    for (const auto& name : LinearOptions(entry).design.tracked_outputs()) rows.push_back(model.outputs.IndexOf(name));
    return model.outputs.Subset(rows);
  }
};

class DynamicInversionType final : public LinearDesignType {
 public:
  DynamicInversionType()
      : LinearDesignType("di", "dynamic inversion with integral action", {DesignKind::kDynamicInversion}, false) {}

 protected:
  bool IsFullState() const override { return true; }
  void ReadLaw(const ConfigNode* /*adaptation*/, const ReadContext& /*context*/,
               LinearDesignOptions* /*options*/) const override {}
  std::unique_ptr<adapt::Controller> MakeInner(const ControllerEntry& entry, const DesignContext& context,
                                               const OperatingModel& at, const design::GainFile& /*file*/,
                                               const design::GainPoint& point, const std::string& label,
                                               sim::DesignMeasurementSpec* measurement,
                                               ControllerFacts* /*facts*/) const override {
    const model::Plant& plant = *context.design_plant;
    const linearize::LinearModel& model = at.linear.model;
    std::vector<int> rows;
    for (const auto& name : LinearOptions(entry).design.tracked_outputs()) rows.push_back(model.outputs.IndexOf(name));
    const SignalLayout tracked = model.outputs.Subset(rows);
    const adapt::DynamicInversionGains gains = AtEntry(
        entry, [&] { return adapt::DynamicInversionGainsFromGainPoint(point, label, plant.inputs(), at.u0); });
    auto controller = AtEntry(entry, [&] {
      return std::make_unique<adapt::DynamicInversionController>(gains, 1.0 / context.controller_rate_hz, tracked,
                                                                 model.num_states(), plant.num_inputs());
    });
    measurement->C_d = Eigen::MatrixXd::Identity(model.num_states(), model.num_states());
    measurement->tracked = tracked;
    measurement->M_t = gains.C_t;
    return controller;
  }
};

/// Seed 000's altitude laws: built from their options around the nominal hover; no linear design.
class QuadAltitudeType final : public ControllerType {
 public:
  QuadAltitudeType(std::string name, std::string description)
      : name_(std::move(name)), description_(std::move(description)) {}
  std::string name() const override { return name_; }
  std::string description() const override { return description_; }

  struct Options : ControllerOptions {
    adapt::QuadAltitudeOptions law;
  };

  std::shared_ptr<const ControllerOptions> ReadOptions(const ConfigNode& node, const ReadContext& context,
                                                       ControllerEntry* /*entry*/) const override {
    if (context.design_plant->kind() != "quadrotor") {
      throw node.Error("", "'" + name_ + "' is a quadrotor altitude law (the model is a " +
                               context.design_plant->kind() + ")");
    }
    auto options = std::make_shared<Options>();
    options->law = adapt::ReadQuadAltitudeOptions(name_, &node, context.controller_rate_hz);
    return options;
  }
  std::vector<std::string> TrackedOutputs(const ControllerEntry& /*entry*/, const ReadContext& /*context*/) const override {
    return {"z"};
  }
  ControllerDesign Design(const ControllerEntry& entry, const DesignContext& /*context*/) const override {
    ControllerDesign design;
    design.name = entry.name;
    design.ok = true;
    design.summary = entry.name + ": seed 000 altitude law around the nominal hover";
    return design;
  }
  void CheckGainFile(const ControllerEntry& entry, const design::GainFile& /*file*/, const DesignContext& /*context*/,
                     const std::string& label) const override {
    throw InputError(label, 0, "", "controller '" + entry.name + "' (type " + name_ +
                                       ") has no gain file: its gains are its options");
  }
  BuiltController Build(const ControllerEntry& entry, const ControllerDesign& /*design*/,
                        const DesignContext& context) const override {
    const auto& options = static_cast<const Options&>(*entry.options);
    BuiltController built;
    built.controller = AtEntry(entry, [&]() -> std::unique_ptr<adapt::Controller> {
      return std::make_unique<adapt::QuadAltitudeController>(options.law, *context.design_plant,
                                                             context.operating().x0, context.operating().u0);
    });
    return built;
  }

 private:
  std::string name_, description_;
};

}  // namespace

void CheckGainFileAgainstScenario(const design::GainFile& file, const DesignContext& context, const std::string& label) {
  const model::Plant& plant = *context.design_plant;
  design::GainFileExpectation expected;
  expected.model_kind = plant.kind();
  const nlohmann::json provenance = plant.ProvenanceJson();
  expected.parameter_sha256 = provenance.value("sha256", std::string());
  design::CheckGainFileMatches(file, expected, label);
  const nlohmann::json theirs = file.model.value("provenance", nlohmann::json::object());
  for (const char* key : {"perturbations", "options"}) {
    if (theirs.value(key, nlohmann::json()) != provenance.value(key, nlohmann::json())) {
      throw InputError(label, 0, std::string("model.provenance.") + key,
                       "the gains were designed for a model with " + std::string(key) + " " +
                           theirs.value(key, nlohmann::json()).dump() + ", the scenario's design model has " +
                           provenance.value(key, nlohmann::json()).dump());
    }
  }
  if (file.points.size() != context.points.size()) {
    throw InputError(label, 0, "points", "has " + std::to_string(file.points.size()) + " operating points, the scenario " +
                                             std::to_string(context.points.size()));
  }
  for (std::size_t k = 0; k < file.points.size(); ++k) {
    const design::GainPoint& point = file.points[k];
    const linearize::LinearModel& model = context.points[k]->linear.model;
    const std::string base = "points[" + std::to_string(k) + "].trim.";
    if (point.states.Names() != model.states.Names())
      throw InputError(label, 0, base + "states", "are " + JoinNames(point.states.Names()) + ", the scenario's design model has " +
                                                      JoinNames(model.states.Names()));
    if (point.inputs.Names() != model.inputs.Names())
      throw InputError(label, 0, base + "inputs", "are " + JoinNames(point.inputs.Names()) + ", the scenario's design model has " +
                                                      JoinNames(model.inputs.Names()));
    auto differs = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      if (a.size() != b.size()) return true;
      for (Eigen::Index i = 0; i < a.size(); ++i) {
        if (std::abs(a[i] - b[i]) > 1e-6 * (1.0 + std::abs(b[i]))) return true;
      }
      return false;
    };
    if (differs(point.x0, model.x0) || differs(point.u0, model.u0)) {
      throw InputError(label, 0, base + "x0",
                       "the gains were designed at another operating point than the scenario's trim (the trim state "
                       "or input differs by more than 1e-6 relative)");
    }
  }
}

void RegisterBuiltinControllerTypes(const std::function<void(std::shared_ptr<const ControllerType>)>& add) {
  add(std::make_shared<PolePlacementType>(true));
  add(std::make_shared<FullStateType>(true));
  add(std::make_shared<FullStateType>(false));
  add(std::make_shared<DynamicInversionType>());
  add(std::make_shared<PolePlacementType>(false));
  add(std::make_shared<QuadAltitudeType>("cascade", "seed 000: altitude P, vertical-speed PI, level attitude"));
  add(std::make_shared<QuadAltitudeType>("mit_mrac", "seed 000: MIT-rule MRAC on the throttle"));
  add(std::make_shared<QuadAltitudeType>("spr_mrac", "seed 000: Lyapunov (SPR) MRAC on the throttle"));
  add(std::make_shared<QuadAltitudeType>("modified_mrac", "seed 000: MIT MRAC plus a PID on the model error"));
  RegisterMracFamilyControllerTypes(add);
}

}  // namespace heliadapt::scenario
