#pragma once
// Time-domain stability margins on the nonlinear plant, as flight-control reviews use them:
// fly the scenario again with an extra delay at every plant input, or with every input's
// deviation from trim multiplied by a gain k, U = U0 + k (U_c - U0) (sim/closed_loop.h), and
// find by bisection the smallest delay and the gains above and below 1 at which the closed
// loop diverges (the simulator's divergence checks). Each figure is bracketed: `bounded` is the
// largest perturbation flown that stayed bounded, `diverged` the smallest that diverged.
//
// Assumption: once a perturbation of a kind makes the loop diverge, every larger one does
// (what the bisection needs); the flights at the search limits are checked, a kind that stays
// bounded up to its limit is reported as beyond it. Adaptive laws adapt during these flights,
// as they would in the air; the linear margins of the frozen design are design/margins.h.
//
// Configuration: `margins: {time_domain: {max_delay: 0.2, max_gain: 10, min_gain: 0.05,
// resolution: 0.02}}` (s, factors, relative bracket width); compare and pipeline then report
// them per controller.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/config.h"
#include "scenario/registry.h"

namespace heliadapt::scenario {

class Scenario;  // scenario/scenario.h

struct TimeMarginOptions {
  double max_delay_s = 0.2;   ///< delay search range [0, max_delay_s], s
  double max_gain = 10.0;     ///< upper gain search range [1, max_gain]
  double min_gain = 0.05;     ///< lower gain search range [min_gain, 1]
  double resolution = 0.02;   ///< stop when the bracket is narrower than this (relative)
  /// Empty when valid, else "field: problem".
  std::string Validate() const;
};

/// Reads `margins.time_domain` (keys as above). InputError naming the key.
TimeMarginOptions ReadTimeMarginOptions(const ConfigNode& node);

/// One kind of perturbation: the bracket [bounded, diverged] around the margin.
struct TimeMargin {
  double bounded = 0.0;   ///< the largest perturbation flown that stayed bounded
  double diverged = 0.0;  ///< the smallest that diverged (meaningless when beyond_limit)
  bool beyond_limit = false;  ///< bounded at the search limit: the margin is at least `bounded`
  std::string divergence;     ///< why the flight at `diverged` diverged
};

struct TimeDomainMargins {
  std::string controller;
  bool nominal_bounded = false;  ///< the unperturbed flight stayed bounded (else no margins)
  TimeMargin delay_s;            ///< extra input delay, s
  TimeMargin gain_up;            ///< input gain above 1
  TimeMargin gain_down;          ///< input gain below 1 (bounded is the smallest bounded gain)
  int flights = 0;
  double wall_time_s = 0.0;
  std::string BriefReport() const;
};

/// Measures the time-domain margins of one designed controller of `scenario` on its simulated
/// plant (the scenario's commands, timing, noise). Never throws on divergence (it is the
/// measurement); InputError for invalid options.
TimeDomainMargins MeasureTimeDomainMargins(const Scenario& scenario, const ControllerEntry& entry,
                                           const ControllerDesign& design, const TimeMarginOptions& options);

nlohmann::json TimeDomainMarginsJson(const TimeDomainMargins& margins);

}  // namespace heliadapt::scenario
