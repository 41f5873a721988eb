#pragma once
// Small helpers the scenario library's files share (not installed).

#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "design/design.h"
#include "design/margins.h"
#include "heli_model/plant.h"
#include "sim/closed_loop.h"

namespace heliadapt::scenario {

/// "a, b, c".
std::string JoinNames(const std::vector<std::string>& names);

/// Display units: value_in_unit = value_si / factor; nullopt for an unknown unit. Empty is SI.
std::optional<double> DisplayFactor(const std::string& unit);

/// The SI unit of a tracked output name: the plant output or state of that name, "m" for the
/// quadrotor's altitude "z", "1" for anything else (blended outputs).
std::string SignalUnit(const model::Plant& plant, const std::string& name);

/// A file name written under --out: relative, inside the folder (no "..", not absolute, not
/// empty when given). InputError at `key` otherwise.
std::string ReadOutputFileName(const ConfigNode& node, const std::string& key, const std::string& default_value);

/// The stability margins of a successful point design on the linear model it was designed on
/// (the loop with the design's initial or fixed gains, docs/margins.md): into d->report
/// ["margins"] and a line of d->summary (design::MarginsOneLine). A loop the analysis
/// finds unstable is reported there (its termination), not thrown. Returns the analysis.
design::MarginAnalysis AddMargins(const linearize::LinearModel& model, design::DesignKind kind, const design::MarginOptions& options,
                design::PointDesign* d);

/// "U_rcyc 12 % of the time (peak 30 % of its range beyond), ..." for every input whose demand
/// left the plant's limits during `result`; empty when none did.
std::string DemandsBeyondLimits(const sim::SimulationResult& result);

/// `value` with `digits` decimals.
std::string Fixed(double value, int digits);

}  // namespace heliadapt::scenario
