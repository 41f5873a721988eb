// Campaigns: draws that depend on (seed, index) alone, results that do not depend on threads,
// shards or order, merges that name missing and duplicate samples, exact binomial intervals.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "scenario/campaign.h"
#include "scenario/campaign_report.h"
#include "scenario/config.h"
#include "scenario/scenario.h"
#include "tests/scenario/hover_design_point.h"

namespace heliadapt::scenario {
namespace {

// Hover on the default helicopter, 4 s, the fixed pole placement of the main job, with a
// campaign over mass, inertias, delay and the initial vertical speed.
std::string CampaignScenario(const std::string& campaign) {
  return R"(
model: {params: xcell60}
)" + std::string(heliadapt::testing::kHoverDesignPoint) + R"(simulation: {plant_step: 0.001, controller_rate: 100, trace_interval: 0.05}
scenario:
  name: hover_campaign
  duration: 4
  commands:
    w: {unit: ft/s, initial: 0, steps: [[1, -5]]}
controllers:
  fixed_pp:
    design:
      kind: bezout
      bezout:
        nu: 5
        filter_poles: [-5.0, -6.0, -7.0, -8.0, -9.0, -10.0]
        reference_model: hermite
        hermite_poles: [-1.5, -2.0, -2.5]
campaign:
)" + campaign;
}

const char* kDispersions = R"(  parameters:
    - {name: m_e, distribution: uniform, low: 0.8, high: 1.2}
    - {names: [Ixx, Iyy], distribution: truncated_normal, mean: 1.0, std: 0.1, low: 0.8, high: 1.2}
  input_delay: {distribution: uniform, low: 0.0, high: 0.004}
  initial_state: {w: {distribution: normal, mean: 0.0, std: 0.2}}
  scales: [1.0, 2.0]
)";

struct Fixture {
  ScenarioConfig config;
  Scenario prepared;
  Designs designs;
  static Fixture Make(const std::string& campaign) {
    ScenarioConfig config = ReadScenarioConfigText(CampaignScenario(campaign), "in-memory");
    return Fixture(std::move(config));
  }
  explicit Fixture(ScenarioConfig c)
      : config(std::move(c)), prepared(Scenario::Prepare(config)), designs(prepared.Design()) {}
};

void ExpectSameResults(const std::vector<SampleResult>& a, const std::vector<SampleResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].draw.index, b[k].draw.index);
    EXPECT_EQ(a[k].draw.scale, b[k].draw.scale);
    ASSERT_EQ(a[k].outcomes.size(), b[k].outcomes.size());
    for (std::size_t c = 0; c < a[k].outcomes.size(); ++c) {
      const Outcome &x = a[k].outcomes[c], &y = b[k].outcomes[c];
      EXPECT_EQ(x.bounded, y.bounded);
      ASSERT_EQ(x.metrics.size(), y.metrics.size());
      for (std::size_t m = 0; m < x.metrics.size(); ++m) {
        // Bitwise: the same draw flies the same arithmetic whatever the thread.
        EXPECT_TRUE(x.metrics[m].second == y.metrics[m].second ||
                    (std::isnan(x.metrics[m].second) && std::isnan(y.metrics[m].second)))
            << "sample " << a[k].draw.index << " " << x.metrics[m].first << " " << y.metrics[m].first << ": "
            << x.metrics[m].second << " vs " << y.metrics[m].second;
      }
    }
  }
}

TEST(CampaignTest, DrawsDependOnSeedAndIndexAlone) {
  const Fixture f = Fixture::Make(kDispersions);
  const CampaignSpec& spec = *f.config.campaign;
  const Draw a = DrawSample(spec, 7, 3, 1.0), b = DrawSample(spec, 7, 3, 1.0), c = DrawSample(spec, 7, 4, 1.0);
  ASSERT_EQ(a.perturbations.size(), 3u);  // m_e, and Ixx, Iyy with one shared factor
  EXPECT_EQ(a.perturbations[0].scale, b.perturbations[0].scale);
  EXPECT_NE(a.perturbations[0].scale, c.perturbations[0].scale);
  EXPECT_EQ(a.perturbations[1].scale, a.perturbations[2].scale);
  // The sensor noise and the gusts are the draw's too: the same for the same (seed, index),
  // different for another index or another campaign seed, and the same at both scales.
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_NE(a.noise_seed, c.noise_seed);
  EXPECT_NE(a.noise_seed, DrawSample(spec, 8, 3, 1.0).noise_seed);
  EXPECT_NE(a.turbulence_seed, DrawSample(spec, 8, 3, 1.0).turbulence_seed);
  EXPECT_EQ(a.noise_seed, DrawSample(spec, 7, 3, 2.0).noise_seed);
  for (long i = 0; i < 200; ++i) {
    const Draw d = DrawSample(spec, 1, i, 1.0), wide = DrawSample(spec, 1, i, 2.0);
    EXPECT_GE(d.perturbations[0].scale, 0.8);
    EXPECT_LE(d.perturbations[0].scale, 1.2);
    EXPECT_GE(d.perturbations[1].scale, 0.8);
    EXPECT_LE(d.perturbations[1].scale, 1.2);
    EXPECT_GE(wide.perturbations[0].scale, 0.6 - 1e-12);
    EXPECT_LE(wide.perturbations[0].scale, 1.4 + 1e-12);
    // The same random numbers at both scales: twice as far from the centre.
    EXPECT_NEAR(wide.perturbations[0].scale - 1.0, 2.0 * (d.perturbations[0].scale - 1.0), 1e-12);
    EXPECT_GE(d.input_delay_s, 0.0);
    EXPECT_LE(d.input_delay_s, 0.004);
  }
}

TEST(CampaignTest, ResultsDoNotDependOnThreadsOrShards) {
  const Fixture f = Fixture::Make(kDispersions);
  CampaignOptions one;
  one.samples = 6;
  one.seed = 11;
  one.threads = 1;
  const std::vector<SampleResult> serial = RunCampaign(f.prepared, f.designs, *f.config.campaign, one);
  ASSERT_EQ(serial.size(), 12u);  // 6 samples at 2 scales
  // Each draw keeps its actuator use: the fraction of the time each limited input's demand
  // left its limits (every helicopter input is limited).
  for (const SampleResult& r : serial) {
    for (const Outcome& o : r.outcomes) {
      for (const char* input : {"U_rcyc", "U_pcyc", "U_ped", "U_col", "U_thr"}) {
        const auto found = std::find_if(o.metrics.begin(), o.metrics.end(),
                                        [&](const auto& m) { return m.first == std::string(input) + ".beyond_limits"; });
        ASSERT_NE(found, o.metrics.end()) << input;
        EXPECT_GE(found->second, 0.0);
        EXPECT_LE(found->second, 1.0);
      }
    }
  }
  CampaignOptions two = one;
  two.threads = 2;
  ExpectSameResults(serial, RunCampaign(f.prepared, f.designs, *f.config.campaign, two));
  // Two shards, merged through their files' JSON, give the same campaign.
  std::vector<std::pair<CampaignHeader, std::vector<SampleResult>>> shards;
  for (int k = 0; k < 2; ++k) {
    CampaignOptions shard = one;
    shard.shard = k;
    shard.shards = 2;
    const auto results = RunCampaign(f.prepared, f.designs, *f.config.campaign, shard);
    const CampaignHeader header = MakeCampaignHeader(f.config, *f.config.campaign, shard);
    const std::string path = "/tmp/heliadapt_campaign_test_shard_" + std::to_string(k) + ".json";
    std::ofstream(path) << ShardJson(header, results, *f.config.sim_plant).dump();
    shards.push_back(ReadShard(path));
    std::remove(path.c_str());
  }
  CampaignHeader merged;
  ExpectSameResults(serial, MergeShards(shards, &merged));
  EXPECT_EQ(merged.samples, 6);
  // A shard given twice, or one left out, is named.
  auto twice = shards;
  twice.push_back(shards.front());
  try {
    MergeShards(twice, nullptr);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("more than once (sample 0"), std::string::npos) << error.what();
  }
  try {
    MergeShards({shards.front()}, nullptr);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("missing (sample 1"), std::string::npos) << error.what();
  }
}

// A shard of a large campaign (10,000 draws in 4 shards write 11 MB each) is read back whole:
// the configuration files' 4 MiB limit does not apply to it.
TEST(CampaignTest, LargeShardIsReadBack) {
  const Fixture f = Fixture::Make(kDispersions);
  CampaignOptions options;
  options.samples = 1;
  options.threads = 1;
  const std::vector<SampleResult> flown = RunCampaign(f.prepared, f.designs, *f.config.campaign, options);
  ASSERT_EQ(flown.size(), 2u);  // 1 sample at 2 scales
  std::vector<SampleResult> many;
  const long samples = 2500;
  for (long i = 0; i < samples; ++i) {
    for (SampleResult r : flown) {
      r.draw.index = i;
      many.push_back(std::move(r));
    }
  }
  options.samples = samples;
  const CampaignHeader header = MakeCampaignHeader(f.config, *f.config.campaign, options);
  const std::string path = "/tmp/heliadapt_campaign_test_large_shard.json";
  const std::string text = ShardJson(header, many, *f.config.sim_plant).dump();
  ASSERT_GT(text.size(), std::size_t{4} << 20);
  std::ofstream(path) << text;
  const auto shard = ReadShard(path);
  std::remove(path.c_str());
  EXPECT_EQ(shard.second.size(), many.size());
  CampaignHeader merged;
  EXPECT_EQ(MergeShards({shard}, &merged).size(), many.size());
  EXPECT_EQ(merged.samples, samples);
}

TEST(CampaignTest, ResumedShardSkipsFinishedSamples) {
  const Fixture f = Fixture::Make(kDispersions);
  CampaignOptions options;
  options.samples = 4;
  options.threads = 1;
  const auto all = RunCampaign(f.prepared, f.designs, *f.config.campaign, options);
  CampaignOptions resumed = options;
  resumed.done.assign(all.begin(), all.begin() + 3);
  for (SampleResult& done : resumed.done) done.outcomes.front().metrics.front().second = -12345.0;  // a marker
  const auto again = RunCampaign(f.prepared, f.designs, *f.config.campaign, resumed);
  ASSERT_EQ(again.size(), all.size());
  for (std::size_t k = 0; k < again.size(); ++k) {
    const double first = again[k].outcomes.front().metrics.front().second;
    // The finished samples were not flown again (they keep the marker); the others were.
    const double expected = k < 3 ? -12345.0 : all[k].outcomes.front().metrics.front().second;
    EXPECT_EQ(first, expected) << k;
  }
}

TEST(CampaignTest, CornersAreTheBoxCorners) {
  const Fixture f = Fixture::Make("  corners: {m_e: 0.2, Iyy: 0.1}\n");
  const CampaignSpec& spec = *f.config.campaign;
  EXPECT_EQ(spec.SamplesFor(1000), 4);
  const Draw d3 = DrawSample(spec, 1, 3, 1.0), d0 = DrawSample(spec, 1, 0, 1.0);
  EXPECT_DOUBLE_EQ(d3.perturbations[0].scale, 1.2);
  EXPECT_DOUBLE_EQ(d3.perturbations[1].scale, 1.1);
  EXPECT_DOUBLE_EQ(d0.perturbations[0].scale, 0.8);
  EXPECT_DOUBLE_EQ(d0.perturbations[1].scale, 0.9);
}

TEST(CampaignTest, ClopperPearsonMatchesTheTables) {
  // Exact binomial 95 % intervals (e.g. Newcombe 1998, Stat. Med. 17, 857, table I: 0/10
  // gives 0-0.3085, 10/10 gives 0.6915-1; 5/10 gives 0.1871-0.8129).
  auto [low0, high0] = ClopperPearson(0, 10);
  EXPECT_DOUBLE_EQ(low0, 0.0);
  EXPECT_NEAR(high0, 0.3085, 5e-5);
  auto [low10, high10] = ClopperPearson(10, 10);
  EXPECT_NEAR(low10, 0.6915, 5e-5);
  EXPECT_DOUBLE_EQ(high10, 1.0);
  auto [low5, high5] = ClopperPearson(5, 10);
  EXPECT_NEAR(low5, 0.1871, 5e-5);
  EXPECT_NEAR(high5, 0.8129, 5e-5);
}

TEST(CampaignTest, BadCampaignSectionsAreInputErrors) {
  EXPECT_THROW(Fixture::Make("  parameters: [{name: m_ee, distribution: uniform, low: 0.8, high: 1.2}]\n"), InputError);
  EXPECT_THROW(Fixture::Make("  parameters: [{name: m_e, distribution: uniform, low: 1.2, high: 0.8}]\n"), InputError);
  EXPECT_THROW(Fixture::Make("  initial_state: {ww: {distribution: normal, mean: 0, std: 1}}\n"), InputError);
  EXPECT_THROW(Fixture::Make("  scales: [1.0]\n"), InputError);  // nothing to disperse
}

}  // namespace
}  // namespace heliadapt::scenario
