#pragma once
// The `controllers:` section of simulate / compare / pipeline: for each named controller, the
// design that gives its initial (or fixed) gains, the gain file it writes, and the adaptive
// law's options; then the controller itself, wrapped so that it sees the simulated plant's
// measurements in its design coordinates (sim/measurement.h).
//
//   controllers:
//     lq:                  {design: {kind: lq, lq: {...}}}
//     full_state_adaptive: {design: {kind: lq, ...}, adaptation: {gamma_K: 1, gamma_d: 5, ...}}
//     di:                  {design: {kind: dynamic_inversion, dynamic_inversion: {...}}}
//     adaptive:            {design: {kind: bezout, bezout: {...}}, adaptation: {gain: 1, ...}}
//     fixed_pp:            {design: {kind: bezout, bezout: {...}}}
//     cascade | mit_mrac | spr_mrac | modified_mrac: {...}   (quadrotor altitude, docs/mrac.md)
//   Any designed controller may add  servo_compensation: {pole: 400}  (rad/s; see below).
// The key is the controller's name in the reports; it fixes the controller class (table in
// docs/cli.md). `design:` has the keys of `heliadapt design`'s section (docs/design.md); the
// postcompensator comes from the configuration's `mfd:` section.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "adapt/controller.h"
#include "adapt/full_state.h"
#include "adapt/pole_placement.h"
#include "app/stages.h"
#include "core/config.h"
#include "design/design.h"
#include "heli_model/plant.h"
#include "sim/servo_compensation.h"

namespace heliadapt::app {

/// The controller names simulate/compare accept, in report order.
const std::vector<std::string>& KnownControllerNames();

/// The tracked outputs of a full-state design (lq: lq.tracked_outputs; dynamic_inversion: its
/// tracked_outputs).
const std::vector<std::string>& TrackedOutputNames(const design::DesignOptions& design);

/// One controller's configuration, read (and key-checked) before any long work.
struct ControllerSpec {
  std::string name;
  ConfigNode node;
  std::optional<design::DesignOptions> design;   ///< empty for the quadrotor altitude laws
  adapt::PolePlacementOptions pole_placement;    ///< adaptive, fixed_pp
  adapt::FullStateOptions full_state;            ///< full_state_adaptive, lq
  std::string gain_file;                         ///< relative to --out
  std::string mat_file;                          ///< MATLAB copy of the gain file (empty: none)
  /// `servo_compensation: {pole: WF}` (rad/s; wn and zeta from the design model's servo_omega_n,
  /// servo_zeta unless given): a lead per input that makes the plant's servos look like
  /// WF^2 / (s + WF)^2 (sim/servo_compensation.h).
  std::optional<sim::ServoCompensationOptions> servo_compensation;
};

/// What the controllers are designed and run with.
struct ControllerContext {
  const model::Plant* design_plant = nullptr;  ///< the design model (trim, linearize)
  const OperatingModel* operating = nullptr;   ///< the design point (the first of a schedule)
  /// Every design point: one, or a trim schedule's points (then each controller is a
  /// gain-scheduled blend, adapt/scheduled.h).
  std::vector<const OperatingModel*> points;
  bool schedule_periodic = false;              ///< the schedule closes on itself (a circle)
  std::vector<std::string> scheduling_outputs; ///< commanded outputs that define the schedule
  std::vector<std::string> postcompensator_names;  ///< names of the rows of T (mfd section)
  Eigen::MatrixXd postcompensator;             ///< T over the linear model's outputs (may be empty)
  mfd::MfdOptions mfd_options;
  SignalLayout measured;                       ///< what the simulated plant measures
  double controller_rate_hz = 100.0;
};

/// Reads `controllers.NAME` (InputError for an unknown name, a kind that does not fit the
/// name, or bad options).
ControllerSpec ReadControllerSpec(const std::string& name, const ConfigNode& node, const ControllerContext& context);

/// A designed controller, or why it could not be designed.
struct BuiltController {
  std::string name;
  bool ok = false;
  std::string failure, message;                ///< numerical failure of the design
  std::unique_ptr<adapt::Controller> controller;
  nlohmann::json design_report = nlohmann::json::object();
  std::filesystem::path gain_file;             ///< written file (empty: none)
  std::string summary;
};

/// Designs (when the spec has a design), writes the gain file under `out_dir`, builds the
/// controller. Numerical failures come back in the result; bad input throws.
BuiltController BuildController(const ControllerSpec& spec, const ControllerContext& context,
                                const std::filesystem::path& out_dir, const nlohmann::json& resolved_config);

}  // namespace heliadapt::app
