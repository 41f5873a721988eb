#pragma once
// The contract every `heliadapt <command>` keeps: --config FILE, --out DIR, --json; a report
// DIR/<command>.json with ok/heliadapt_version/command/config/error; exit codes 0 (success),
// 2 (bad input), 3 (numerical failure), 1 (anything else, e.g. the output folder cannot be
// written). The results folder is locked during the run and its files are staged and moved in
// at the end (core/results_folder.h), so it never mixes two runs of a command.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/config.h"

namespace heliadapt::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNumerical = 3;

struct CommonOptions {
  std::string config_file;  ///< --config (may be empty when the command allows it)
  std::string out_dir = "out";
  bool out_given = false;   ///< --out was on the command line
  bool json = false;        ///< --json: report to stdout instead of the summary
};

/// What a command body sees: its loaded configuration (if any) and where to write.
struct CommandContext {
  std::optional<ConfigNode> config;
  /// The results folder: the paths reports name.
  std::filesystem::path out_dir;
  /// Where the body writes its files (the staging folder inside out_dir).
  std::filesystem::path write_dir;
  /// Call once the body has read every key it needs and before long work: an unknown or
  /// misspelt key then stops the run at once (exit 2) instead of after the work.
  void FinishReadingConfig() const {
    if (config) config->CheckAllKeysUsed();
  }
};

/// A command body fills `report` (the skeleton is already there) and returns the human
/// summary. It throws InputError for bad input and NumericalFailure for a numerical failure
/// (after putting whatever it computed into `report`).
using CommandBody = std::function<std::string(const CommandContext&, nlohmann::json& report)>;

/// Adds --config/--out/--json to `command` and returns the options they fill.
CommonOptions& AddCommonOptions(CLI::App& command, bool config_required);

/// How a command uses its results folder.
enum class Writes {
  kResults,       ///< always: the report and the command's files
  kReportIfAsked, ///< only with --out (info: a query, nothing to keep by default)
};

/// Runs `body` under the contract above and returns the exit code.
int RunCommand(const std::string& name, const CommonOptions& options, const CommandBody& body,
               Writes writes = Writes::kResults);

/// Registers every command on the top-level app; each sets `*exit_code` when it runs.
void RegisterInfoCommand(CLI::App& app, int* exit_code);
void RegisterTrimCommand(CLI::App& app, int* exit_code);
void RegisterLinearizeCommand(CLI::App& app, int* exit_code);
void RegisterMfdCommand(CLI::App& app, int* exit_code);
void RegisterDesignCommand(CLI::App& app, int* exit_code);
void RegisterScenarioCommands(CLI::App& app, int* exit_code);
void RegisterCampaignCommand(CLI::App& app, int* exit_code);
void RegisterMarginsCommand(CLI::App& app, int* exit_code);
}  // namespace heliadapt::app
