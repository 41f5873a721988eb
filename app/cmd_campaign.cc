// heliadapt campaign --config FILE --samples N [--seed S] [--shard K/M] [--threads T] [--resume]
//                    --out DIR
// heliadapt campaign merge DIR... --out DIR
// A Monte Carlo robustness campaign over the `campaign:` section (scenario/campaign.h): the
// scenario's controllers designed once (or flown from --gains), then flown on every draw. One
// shard (--shard K/M: the samples with index mod M = K) writes OUT/shards/shard_K_of_M.json,
// checkpointed atomically while it runs, so --resume continues a killed shard; a campaign of
// one shard also writes the report (campaign.json, report.md, plots), `merge` writes it from
// the shards of several folders after checking every sample is there exactly once.
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"
#include "core/atomic_file.h"
#include "core/progress.h"
#include "scenario/campaign.h"
#include "scenario/campaign_report.h"
#include "scenario/config.h"
#include "scenario/scenario.h"

namespace heliadapt::app {
namespace {

struct CampaignArguments {
  long samples = 100;
  std::uint64_t seed = 1;
  std::string shard = "0/1";
  int threads = 0;
  bool resume = false;
  std::vector<std::string> gains;
  std::vector<std::string> merge_dirs;
};

std::pair<int, int> ParseShard(const std::string& text) {
  const auto cut = text.find('/');
  try {
    if (cut != std::string::npos) {
      std::size_t used_k = 0, used_m = 0;
      const int k = std::stoi(text.substr(0, cut), &used_k), m = std::stoi(text.substr(cut + 1), &used_m);
      if (used_k == cut && used_m == text.size() - cut - 1 && m >= 1 && k >= 0 && k < m) return {k, m};
    }
  } catch (const std::exception&) {
  }
  throw InputError("--shard", 0, text, "K/M with 0 <= K < M (shard K of M)");
}

std::string ShardName(int shard, int shards) {
  return "shards/shard_" + std::to_string(shard) + "_of_" + std::to_string(shards) + ".json";
}

// The report of a complete campaign, written into the staging folder.
std::string WriteCampaignReport(const std::vector<scenario::SampleResult>& results, const scenario::CampaignSpec& spec,
                                const scenario::CampaignHeader& header, const std::string& config_file,
                                const CommandContext& context, nlohmann::json& report) {
  const scenario::CampaignSummary summary = scenario::Summarize(results, spec, header.seed, config_file);
  report.update(scenario::CampaignJson(summary, header));
  const auto plots = scenario::WriteCampaignPlots(summary, results, context.write_dir);
  WriteFileAtomically(context.write_dir / "report.md", scenario::CampaignMarkdown(summary, header, plots));
  std::string text;
  for (const scenario::ScaleSummary& s : summary.scales) {
    for (const scenario::ControllerSummary& c : s.controllers) {
      text += c.controller + " (scale " + std::to_string(s.scale).substr(0, 4) + "): " + std::to_string(c.bounded) + " of " +
              std::to_string(c.samples) + " bounded\n";
    }
  }
  return text + "wrote " + (context.out_dir / "report.md").string();
}

std::string RunCampaignCommand(const CampaignArguments& arguments, const CommandContext& context, nlohmann::json& report) {
  scenario::ReadOptions read{scenario::Stage::kScenario, "", {}};
  for (const auto& text : arguments.gains) read.gains.push_back(scenario::ParseGainsOption(text));
  const scenario::ScenarioConfig config = scenario::ReadScenarioConfig(*context.config, read);
  if (!config.campaign) throw context.config->Error("campaign", "the campaign command needs a campaign: section");
  scenario::CampaignOptions options;
  options.samples = arguments.samples;
  options.seed = arguments.seed;
  std::tie(options.shard, options.shards) = ParseShard(arguments.shard);
  options.threads = arguments.threads;
  if (const std::string problem = options.Validate(); !problem.empty()) throw InputError("", 0, "--" + problem.substr(0, problem.find(':')), problem);
  const scenario::Scenario prepared = scenario::Scenario::Prepare(config);
  if (!prepared.ok()) throw NumericalFailure(prepared.failure(), prepared.message());
  const scenario::Designs designs = prepared.Design();
  for (const auto& design : designs.controllers) {
    if (!design.ok) throw NumericalFailure(design.failure, design.name + ": " + design.message);
  }
  const scenario::CampaignHeader header = scenario::MakeCampaignHeader(config, *config.campaign, options);
  // The shard file goes straight into the results folder (the run holds its lock), so a killed
  // run leaves its checkpoint for --resume.
  const std::filesystem::path shard_path = context.out_dir / ShardName(options.shard, options.shards);
  if (arguments.resume && std::filesystem::exists(shard_path)) {
    auto [done_header, done] = scenario::ReadShard(shard_path);
    if (done_header.config_digest != header.config_digest || done_header.seed != header.seed ||
        done_header.samples != header.samples || done_header.scales != header.scales) {
      throw InputError(shard_path.string(), 0, "", "--resume: the shard was written by another campaign");
    }
    options.done = std::move(done);
  }
  std::filesystem::create_directories(shard_path.parent_path());
  // Samples per second and the ETA on a terminal (core/progress.h), counted from this run's start.
  std::optional<Progress> progress;
  options.on_progress = [&](const std::vector<scenario::SampleResult>& results, long total) {
    WriteFileAtomically(shard_path, scenario::ShardJson(header, results, *config.sim_plant).dump());
    if (!progress) progress.emplace("campaign", static_cast<double>(total), "samples");
    progress->Update(static_cast<double>(results.size()));
  };
  const std::vector<scenario::SampleResult> results = scenario::RunCampaign(prepared, designs, *config.campaign, options);
  progress.reset();
  report["shard_file"] = shard_path.string();
  if (options.shards > 1) {
    return "shard " + arguments.shard + ": " + std::to_string(results.size()) + " samples in " + shard_path.string() +
           " (heliadapt campaign merge writes the report)";
  }
  return WriteCampaignReport(results, *config.campaign, header, context.config->file(), context, report);
}

std::string RunMerge(const CampaignArguments& arguments, const CommandContext& context, nlohmann::json& report) {
  if (!context.config) throw InputError("", 0, "--config", "merge needs the campaign's configuration (--config FILE)");
  const scenario::ScenarioConfig config = scenario::ReadScenarioConfig(*context.config, {scenario::Stage::kScenario, {}, {}});
  if (!config.campaign) throw context.config->Error("campaign", "the campaign command needs a campaign: section");
  std::vector<std::pair<scenario::CampaignHeader, std::vector<scenario::SampleResult>>> shards;
  for (const std::string& dir : arguments.merge_dirs) {
    const std::filesystem::path folder = std::filesystem::path(dir) / "shards";
    if (!std::filesystem::is_directory(folder)) throw InputError(dir, 0, "", "has no shards/ folder (not a campaign shard's --out)");
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().extension() == ".json") shards.push_back(scenario::ReadShard(entry.path()));
    }
  }
  scenario::CampaignHeader header;
  const std::vector<scenario::SampleResult> results = scenario::MergeShards(shards, &header);
  scenario::CampaignOptions options;
  options.samples = header.samples;
  options.seed = header.seed;
  if (scenario::MakeCampaignHeader(config, *config.campaign, options).config_digest != header.config_digest) {
    throw InputError(context.config->file(), 0, "", "the shards were written by another configuration");
  }
  report["subcommand"] = "merge";
  report["merged_shards"] = shards.size();
  return WriteCampaignReport(results, *config.campaign, header, context.config->file(), context, report);
}

}  // namespace

void RegisterCampaignCommand(CLI::App& app, int* exit_code) {
  CLI::App* command = app.add_subcommand("campaign", "Monte Carlo robustness campaign over the campaign: section");
  CommonOptions& options = AddCommonOptions(*command, false);
  auto arguments = std::make_shared<CampaignArguments>();
  command->add_option("--samples", arguments->samples, "draws per dispersion scale")->capture_default_str();
  command->add_option("--seed", arguments->seed, "seed of the draws (sample i depends on (seed, i) alone)")
      ->capture_default_str();
  command->add_option("--shard", arguments->shard, "K/M: fly the samples with index mod M = K")->capture_default_str();
  command->add_option("--threads", arguments->threads, "worker threads (0: every core)")->capture_default_str();
  command->add_flag("--resume", arguments->resume, "continue the shard file of a run that was stopped");
  command->add_option("--gains", arguments->gains, "NAME=FILE: fly controller NAME from a saved gain file");
  CLI::App* merge = command->add_subcommand("merge", "merge shard folders into the campaign's report");
  CommonOptions& merge_options = AddCommonOptions(*merge, true);
  merge->add_option("dirs", arguments->merge_dirs, "the shards' --out folders")->required();
  command->callback([exit_code, &options, arguments, command] {
    if (command->got_subcommand("merge")) return;
    if (options.config_file.empty()) {
      *exit_code = RunCommand("campaign", options, [](const CommandContext&, nlohmann::json&) -> std::string {
        throw InputError("", 0, "--config", "a campaign needs its configuration (--config FILE)");
      });
      return;
    }
    *exit_code = RunCommand("campaign", options, [&](const CommandContext& context, nlohmann::json& report) {
      return RunCampaignCommand(*arguments, context, report);
    });
  });
  merge->callback([exit_code, &merge_options, arguments] {
    *exit_code = RunCommand("campaign", merge_options, [&](const CommandContext& context, nlohmann::json& report) {
      return RunMerge(*arguments, context, report);
    });
  });
}

}  // namespace heliadapt::app
