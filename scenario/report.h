#pragma once
// The files of a comparison: compare.json's fields (docs/cli.md documents the schema),
// report.md (metric tables, the claims, who wins), traces/<controller>.csv and plots/*.svg.
// Every file is written whole or not at all (core/atomic_file.h).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenario/analysis.h"
#include "scenario/evaluation.h"
#include "scenario/scenario.h"

namespace heliadapt::scenario {

/// The files WriteReports wrote, relative to the folder it wrote into.
struct WrittenReports {
  std::vector<std::filesystem::path> traces;  ///< one per flown controller
  std::vector<std::filesystem::path> plots;
  std::filesystem::path report_markdown;
};

/// compare.json's scenario, controllers, claims, winners and hover fields (the paths of the
/// traces and plots when `written` is given). `out_dir` is where the files are or will be (the
/// paths in the report are under it).
nlohmann::json CompareJson(const Verdict& verdict, const std::filesystem::path& out_dir,
                           const WrittenReports* written = nullptr);

/// report.md's text (its links are relative to its own folder).
std::string ReportMarkdown(const Verdict& verdict, const WrittenReports& written);

/// Writes the traces, the plots and report.md under `dir` (creating traces/ and plots/).
/// `stages`: Markdown put before the comparison (the pipeline's StagesMarkdown).
WrittenReports WriteReports(const Verdict& verdict, const std::filesystem::path& dir, const std::string& stages = "");

/// The pipeline's earlier stages for report.md: the trim, the linear model, the MFD and every
/// controller's design.
std::string StagesMarkdown(const Scenario& scenario, const MfdStage& mfd, const Designs& designs);

/// Writes every designed controller's gain file (and its MATLAB copy) under `dir`; returns
/// their paths relative to `dir` by controller name (controllers flown from a saved file
/// write none).
std::vector<std::pair<std::string, std::filesystem::path>> WriteGainFiles(const Designs& designs,
                                                                          const ScenarioConfig& config,
                                                                          const std::filesystem::path& out_dir);

/// One line per designed controller with the margins of its loop (the first design point;
/// "worst over N points" for a schedule); empty when no design computed them.
std::string MarginsSummary(const Designs& designs);

/// The human summary of a comparison: one line per controller, then the files.
std::string SummaryText(const Verdict& verdict, const WrittenReports& written, const std::filesystem::path& out_dir);

/// The trim report (trim.json's body) of the design points: trim::TrimReportJson.
nlohmann::json TrimJson(const Scenario& scenario);

/// A controller's design report: the point's design.json fields, {"points": [...]} over a
/// schedule, {"loaded_from": FILE} for gains flown from a saved file, {} for laws without one.
nlohmann::json DesignReportJson(const ControllerDesign& design);

/// Complex numbers (zeros, poles) as a list of [re, im] pairs, the reports' format.
nlohmann::json ComplexToJson(const Eigen::VectorXcd& values);

}  // namespace heliadapt::scenario
