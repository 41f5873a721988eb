#pragma once
// The pipeline's stages before the closed loop, as library calls with typed results and the
// JSON each command writes: trim (trim.json), linearize (linearize.json), design (design.json
// and the gain file). The mfd stage is in scenario/analysis.h, the closed loop in
// scenario/scenario.h.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "design/design.h"
#include "design/gain_file.h"
#include "design/margins.h"
#include "scenario/config.h"
#include "scenario/scenario.h"
#include "trim/trim.h"

namespace heliadapt::scenario {

/// Every trim point of `trim:`, and the random-start evidence when asked for.
struct TrimStage {
  std::vector<trim::TrimResult> results;
  std::optional<trim::StartStatistics> evidence;  ///< trim.evidence (only when every point trimmed)
  const trim::TrimResult* FirstFailure() const;
};
TrimStage RunTrimStage(const ScenarioConfig& config);

/// trim.json's fields: {"model": {kind, provenance}, "trim": {...}}.
nlohmann::json TrimStageJson(const ScenarioConfig& config, const TrimStage& stage);
std::string TrimStageSummary(const ScenarioConfig& config, const TrimStage& stage);

/// linearize.json's fields for the design point.
nlohmann::json LinearizeStageJson(const Scenario& scenario);
std::string LinearizeStageSummary(const OperatingModel& at);

/// `heliadapt design` with a `design:` section: the design at every design point and the gain
/// file (a gain schedule over a trim schedule). A point that fails leaves ok = false.
struct DesignStage {
  bool ok = false;
  std::string failure, message;
  bool scheduled = false;
  std::vector<design::PointDesign> points;
  /// The margins of each point's loop (docs/margins.md), when the configuration asks for them
  /// (the default) and the point designed; also in each point's report.
  std::vector<std::optional<design::MarginAnalysis>> margins;
  std::optional<design::GainFile> gains;  ///< set when every point designed
};
DesignStage RunDesignStage(const Scenario& scenario);

/// design.json's fields: the single point's report at top level, or "points" and the worst
/// pole error, model match and Bezout residual over a schedule.
nlohmann::json DesignStageJson(const DesignStage& stage);
std::string DesignStageSummary(const DesignStage& stage);

/// design.json's "controllers" for a scenario's designs (each design's report and gain file).
nlohmann::json DesignsJson(const Designs& designs, const ScenarioConfig& config, const std::filesystem::path& out_dir);

}  // namespace heliadapt::scenario
