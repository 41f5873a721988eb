#include "scenario/campaign_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

// Boost.Math's inverse regularized incomplete beta function gives the exact binomial interval;
// writing a robust ibeta_inv by hand would duplicate a well-tested library.
#include <boost/math/special_functions/beta.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/sha256.h"
#include "heli_model/parameters.h"
#include "scenario/config.h"
#include "scenario/internal.h"
#include "sim/markdown.h"
#include "sim/plot.h"

namespace heliadapt::scenario {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kShardFormat = "heliadapt.campaign_shard/1";

// The q-quantile (0..1) of sorted values by linear interpolation between order statistics.
double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double position = q * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(sorted.size() - 1, below + 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

double MetricOf(const Outcome& outcome, const std::string& metric) {
  for (const auto& [name, value] : outcome.metrics) {
    if (name == metric) return value;
  }
  return kNaN;
}

ControllerSummary SummarizeController(const std::string& controller, const std::vector<const Outcome*>& outcomes) {
  ControllerSummary s;
  s.controller = controller;
  std::vector<double> divergence;
  std::map<std::string, std::vector<double>> values;
  std::vector<std::string> order;
  for (const Outcome* o : outcomes) {
    ++s.samples;
    if (!o->bounded) {
      if (std::isfinite(o->divergence_time_s)) divergence.push_back(o->divergence_time_s);
      continue;
    }
    ++s.bounded;
    for (const auto& [name, value] : o->metrics) {
      if (!values.count(name)) order.push_back(name);
      if (std::isfinite(value)) values[name].push_back(std::abs(value));
      else values[name];
    }
  }
  s.bounded_fraction = s.samples ? static_cast<double>(s.bounded) / static_cast<double>(s.samples) : kNaN;
  std::tie(s.ci_low, s.ci_high) = ClopperPearson(s.bounded, s.samples);
  std::sort(divergence.begin(), divergence.end());
  if (!divergence.empty()) s.earliest_divergence_s = divergence.front(), s.median_divergence_s = Quantile(divergence, 0.5);
  for (const auto& name : order) {
    std::vector<double>& v = values[name];
    std::sort(v.begin(), v.end());
    s.metrics.push_back({name, static_cast<long>(v.size()), Quantile(v, 0.5), Quantile(v, 0.95),
                         v.empty() ? kNaN : v.back()});
  }
  return s;
}

std::string ScaleText(double scale) { return sim::FormatSignificant(scale, 4); }

}  // namespace

std::pair<double, double> ClopperPearson(long successes, long trials, double confidence) {
  if (trials <= 0) return {kNaN, kNaN};
  const double alpha = 1.0 - confidence;
  const double k = static_cast<double>(successes), n = static_cast<double>(trials);
  const double low = successes == 0 ? 0.0 : boost::math::ibeta_inv(k, n - k + 1.0, alpha / 2.0);
  const double high = successes == trials ? 1.0 : boost::math::ibeta_inv(k + 1.0, n - k, 1.0 - alpha / 2.0);
  return {low, high};
}

CampaignSummary Summarize(const std::vector<SampleResult>& results, const CampaignSpec& spec, std::uint64_t seed,
                          const std::string& replay_config) {
  CampaignSummary summary;
  std::vector<std::string> controllers;
  for (const SampleResult& r : results) {
    for (const Outcome& o : r.outcomes) {
      if (std::find(controllers.begin(), controllers.end(), o.controller) == controllers.end()) controllers.push_back(o.controller);
      if (summary.ranking_metric.empty() && !o.metrics.empty()) summary.ranking_metric = o.metrics.front().first;
    }
  }
  for (double scale : spec.scales) {
    ScaleSummary s{scale, {}};
    for (const std::string& controller : controllers) {
      std::vector<const Outcome*> outcomes;
      for (const SampleResult& r : results) {
        if (r.draw.scale != scale) continue;
        for (const Outcome& o : r.outcomes) {
          if (o.controller == controller && o.designed) outcomes.push_back(&o);
        }
      }
      s.controllers.push_back(SummarizeController(controller, outcomes));
    }
    summary.scales.push_back(std::move(s));
  }
  std::vector<WorstDraw> candidates;
  for (const SampleResult& r : results) {
    for (const Outcome& o : r.outcomes) {
      if (!o.designed) continue;
      WorstDraw w{o.controller, r.draw.index, r.draw.scale, o.bounded,
                  o.bounded ? MetricOf(o, summary.ranking_metric) : o.divergence_time_s, ""};
      std::ostringstream replay;
      replay << "heliadapt compare --config " << replay_config << " --sample " << r.draw.index << " --seed " << seed;
      if (r.draw.scale != 1.0) replay << " --scale " << ScaleText(r.draw.scale);
      w.replay = replay.str();
      candidates.push_back(w);
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const WorstDraw& a, const WorstDraw& b) {
    if (a.bounded != b.bounded) return !a.bounded;
    if (!a.bounded) return a.value < b.value;
    const double va = std::isfinite(a.value) ? a.value : -1.0, vb = std::isfinite(b.value) ? b.value : -1.0;
    return va > vb;
  });
  std::set<std::pair<double, long>> listed;
  for (const WorstDraw& w : candidates) {
    if (static_cast<int>(summary.worst.size()) >= spec.worst) break;
    if (listed.insert({w.scale, w.index}).second) summary.worst.push_back(w);
  }
  return summary;
}

CampaignHeader MakeCampaignHeader(const ScenarioConfig& config, const CampaignSpec& spec, const CampaignOptions& options) {
  CampaignHeader header;
  header.config_digest = Sha256Hex(config.resolved.dump());
  header.seed = options.seed;
  header.samples = spec.SamplesFor(options.samples);
  header.scales = spec.scales;
  header.shard = options.shard;
  header.shards = options.shards;
  return header;
}

nlohmann::json ShardJson(const CampaignHeader& header, const std::vector<SampleResult>& results,
                         const model::Plant& plant) {
  nlohmann::json list = nlohmann::json::array();
  for (const SampleResult& r : results) {
    nlohmann::json outcomes = nlohmann::json::array();
    for (const Outcome& o : r.outcomes) {
      // [name, value] pairs: a JSON object would sort the names, and their order ranks the draws.
      nlohmann::json metrics = nlohmann::json::array();
      for (const auto& [name, value] : o.metrics) {
        metrics.push_back({name, std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr)});
      }
      outcomes.push_back({{"controller", o.controller}, {"designed", o.designed}, {"bounded", o.bounded},
                          {"divergence_time_s", std::isfinite(o.divergence_time_s) ? nlohmann::json(o.divergence_time_s) : nlohmann::json(nullptr)},
                          {"divergence_reason", o.divergence_reason},
                          {"control_effort", std::isfinite(o.control_effort) ? nlohmann::json(o.control_effort) : nlohmann::json(nullptr)},
                          {"metrics", metrics}});
    }
    list.push_back({{"draw", r.draw.ToJson(plant)}, {"outcomes", outcomes}});
  }
  return {{"format", kShardFormat}, {"config_digest", header.config_digest}, {"seed", header.seed},
          {"samples", header.samples}, {"scales", header.scales}, {"shard", header.shard},
          {"shards", header.shards}, {"results", list}};
}

std::pair<CampaignHeader, std::vector<SampleResult>> ReadShard(const std::filesystem::path& path) {
  const std::string label = path.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadInputFile(path, "campaign shard", kMaxShardBytes));
  } catch (const nlohmann::json::exception& error) {
    throw InputError(label, 0, "", std::string("not a campaign shard (JSON: ") + error.what() + ")");
  }
  try {
    if (j.value("format", std::string()) != kShardFormat) throw InputError(label, 0, "format", std::string("is not ") + kShardFormat);
    CampaignHeader header;
    header.config_digest = j.at("config_digest").get<std::string>();
    header.seed = j.at("seed").get<std::uint64_t>();
    header.samples = j.at("samples").get<long>();
    header.scales = j.at("scales").get<std::vector<double>>();
    header.shard = j.at("shard").get<int>();
    header.shards = j.at("shards").get<int>();
    std::vector<SampleResult> results;
    for (const auto& entry : j.at("results")) {
      SampleResult r;
      r.draw.index = entry.at("draw").at("index").get<long>();
      r.draw.scale = entry.at("draw").at("scale").get<double>();
      for (const auto& o : entry.at("outcomes")) {
        Outcome outcome;
        outcome.controller = o.at("controller").get<std::string>();
        outcome.designed = o.at("designed").get<bool>();
        outcome.bounded = o.at("bounded").get<bool>();
        outcome.divergence_time_s = o.at("divergence_time_s").is_null() ? kNaN : o.at("divergence_time_s").get<double>();
        outcome.divergence_reason = o.at("divergence_reason").get<std::string>();
        outcome.control_effort = o.at("control_effort").is_null() ? kNaN : o.at("control_effort").get<double>();
        for (const auto& pair : o.at("metrics")) {
          outcome.metrics.emplace_back(pair.at(0).get<std::string>(), pair.at(1).is_null() ? kNaN : pair.at(1).get<double>());
        }
        r.outcomes.push_back(std::move(outcome));
      }
      results.push_back(std::move(r));
    }
    return {header, results};
  } catch (const nlohmann::json::exception& error) {
    throw InputError(label, 0, "", std::string("not a campaign shard: ") + error.what());
  }
}

std::vector<SampleResult> MergeShards(const std::vector<std::pair<CampaignHeader, std::vector<SampleResult>>>& shards,
                                      CampaignHeader* merged) {
  if (shards.empty()) throw InputError("campaign merge", 0, "", "no shard files");
  const CampaignHeader& first = shards.front().first;
  std::map<std::pair<double, long>, int> seen;
  std::vector<SampleResult> results;
  for (const auto& [header, list] : shards) {
    if (header.config_digest != first.config_digest || header.seed != first.seed || header.samples != first.samples ||
        header.scales != first.scales) {
      throw InputError("campaign merge", 0, "", "the shards come from different campaigns (configuration, seed, "
                                                "samples or scales differ)");
    }
    for (const SampleResult& r : list) {
      if (++seen[{r.draw.scale, r.draw.index}] == 1) results.push_back(r);
    }
  }
  std::string missing, duplicate;
  int missing_count = 0, duplicate_count = 0;
  for (double scale : first.scales) {
    for (long i = 0; i < first.samples; ++i) {
      const int count = seen.count({scale, i}) ? seen.at({scale, i}) : 0;
      const std::string name = "sample " + std::to_string(i) + (first.scales.size() > 1 ? " at scale " + ScaleText(scale) : "");
      if (count == 0 && ++missing_count <= 20) missing += (missing.empty() ? "" : ", ") + name;
      if (count > 1 && ++duplicate_count <= 20) duplicate += (duplicate.empty() ? "" : ", ") + name;
    }
  }
  if (missing_count || duplicate_count) {
    std::string problem;
    if (missing_count) problem += std::to_string(missing_count) + " missing (" + missing + (missing_count > 20 ? ", ..." : "") + ")";
    if (duplicate_count) {
      problem += (problem.empty() ? "" : "; ") + std::to_string(duplicate_count) + " given more than once (" + duplicate +
                 (duplicate_count > 20 ? ", ..." : "") + ")";
    }
    throw InputError("campaign merge", 0, "", "every sample must be in exactly one shard: " + problem);
  }
  std::sort(results.begin(), results.end(), [](const SampleResult& a, const SampleResult& b) {
    return a.draw.scale != b.draw.scale ? a.draw.scale < b.draw.scale : a.draw.index < b.draw.index;
  });
  if (merged) *merged = first, merged->shard = 0, merged->shards = 1;
  return results;
}

}  // namespace heliadapt::scenario
