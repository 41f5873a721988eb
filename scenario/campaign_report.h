#pragma once
// What a campaign measured: per dispersion scale and controller, the fraction of samples that
// stayed bounded with its 95 % Clopper-Pearson interval, each metric's median, 95th percentile
// and worst over the bounded samples, the divergence times; the worst draws with the command
// that replays each. Shard files (one per `--shard K/M`) hold the per-sample outcomes so that
// `heliadapt campaign merge` can check and combine them.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenario/campaign.h"

namespace heliadapt::scenario {

struct ScenarioConfig;

/// The exact binomial (Clopper-Pearson) interval of `successes` in `trials` at `confidence`.
std::pair<double, double> ClopperPearson(long successes, long trials, double confidence = 0.95);

struct MetricSummary {
  std::string metric;  ///< "OUTPUT.metric[@PHASE]"
  long count = 0;      ///< bounded samples where it is defined
  double median = 0.0, p95 = 0.0, worst = 0.0;
};

struct ControllerSummary {
  std::string controller;
  long samples = 0, bounded = 0;
  double bounded_fraction = 0.0, ci_low = 0.0, ci_high = 0.0;
  std::optional<double> earliest_divergence_s, median_divergence_s;
  std::vector<MetricSummary> metrics;
};

struct ScaleSummary {
  double scale = 1.0;
  std::vector<ControllerSummary> controllers;
};

/// A draw among the worst: unbounded first (earliest divergence), then the largest value of
/// the ranking metric.
struct WorstDraw {
  std::string controller;
  long index = 0;
  double scale = 1.0;
  bool bounded = true;
  double value = 0.0;  ///< divergence time, or the ranking metric
  std::string replay;  ///< the command that flies it again, with traces
};

struct CampaignSummary {
  std::vector<ScaleSummary> scales;
  std::string ranking_metric;  ///< the first commanded output's whole-run rms error
  std::vector<WorstDraw> worst;
};

/// Summarizes `results` (any order; every controller of every sample). `replay_config` names
/// the configuration file in the replay commands.
CampaignSummary Summarize(const std::vector<SampleResult>& results, const CampaignSpec& spec, std::uint64_t seed,
                          const std::string& replay_config);

/// The identity of a campaign, stored in every shard: the resolved configuration's digest, the
/// seed, the samples, the scales. Shards of different campaigns do not merge.
struct CampaignHeader {
  std::string config_digest;
  std::uint64_t seed = 1;
  long samples = 0;
  std::vector<double> scales;
  int shard = 0, shards = 1;
};
CampaignHeader MakeCampaignHeader(const ScenarioConfig& config, const CampaignSpec& spec, const CampaignOptions& options);

/// A shard file: {"format": "heliadapt.campaign_shard/1", header, "results": [...]}.
nlohmann::json ShardJson(const CampaignHeader& header, const std::vector<SampleResult>& results,
                         const model::Plant& plant);
/// Largest shard file read (merge, --resume): 1 GiB. A result of a two-controller helicopter
/// campaign takes about 2.2 kB, so a shard holds some 450,000 (sample, scale) results; a
/// 10,000-draw campaign in 4 shards writes 11 MB per shard.
inline constexpr std::size_t kMaxShardBytes = std::size_t{1} << 30;

/// Parses a shard file (InputError naming the file and key when it is not one, or when it is
/// larger than kMaxShardBytes).
std::pair<CampaignHeader, std::vector<SampleResult>> ReadShard(const std::filesystem::path& path);

/// Merges shards: every (scale, sample) of the campaign exactly once, else InputError naming
/// the missing and the duplicate samples; shards of different campaigns are refused.
std::vector<SampleResult> MergeShards(const std::vector<std::pair<CampaignHeader, std::vector<SampleResult>>>& shards,
                                      CampaignHeader* merged);

/// campaign.json's fields.
nlohmann::json CampaignJson(const CampaignSummary& summary, const CampaignHeader& header);
/// report.md of a campaign, and its plots (empirical CDFs per metric, bounded fraction against
/// the dispersion scale) under dir/plots; returns the plot paths relative to `dir`.
std::string CampaignMarkdown(const CampaignSummary& summary, const CampaignHeader& header,
                             const std::vector<std::filesystem::path>& plots);
std::vector<std::filesystem::path> WriteCampaignPlots(const CampaignSummary& summary,
                                                      const std::vector<SampleResult>& results,
                                                      const std::filesystem::path& dir);

}  // namespace heliadapt::scenario
