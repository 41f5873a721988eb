// Campaign throughput on paper task 3 (examples/campaign_task3_still_air.yaml: the X-Cell 60 with servos,
// 1 kHz plant step and controller rate, 120 s per flight, the adaptive and the fixed pole
// placement): samples per second of RunCampaign against flying the same scenario in a plain loop
// (Scenario::FlyOn on the configuration's plant, no draws, no evaluation). The goal: the
// campaign within 10 % of the loop per core.
//
// The campaign's draws here are the nominal plant with the sensor noise scaled 0.9-1.1x, so
// every draw flies the whole 120 s like the loop does (the file's dispersions diverge about
// half of the draws in the first seconds, which would make the campaign look cheaper than it
// is). Each iteration flies kSamples samples per thread (each sample: both controllers). Times
// are the process's CPU time (every thread), so samples_per_s is samples per core-second and
// depends little on what else the machine runs (the wall time, column Time, does); BM_DrydenStep is the turbulence's cost per plant step (the
// four derivative evaluations of an RK4 step of the helicopter take about 7 us).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "core/config.h"
#include "core/data_path.h"
#include "sim/dryden.h"
#include "scenario/campaign.h"
#include "scenario/config.h"
#include "scenario/scenario.h"

namespace {

using namespace heliadapt;

constexpr long kSamples = 4;

struct Task3 {
  scenario::ScenarioConfig config;
  std::unique_ptr<scenario::Scenario> prepared;
  scenario::Designs designs;
};

// The scenario keeps a pointer to its configuration: both live on the heap, never moved.
const Task3& Prepared() {
  auto make = [] {
    auto t = std::make_unique<Task3>();
    const std::filesystem::path file = DataDirectories().front() / "examples/campaign_task3_still_air.yaml";
    t->config = scenario::ReadScenarioConfig(ConfigNode::LoadFile(file));
    scenario::CampaignSpec spec;
    spec.noise_scale = scenario::RandomVariable{scenario::Distribution::kUniform, 0.9, 1.1, 0.0, 0.0};
    spec.scales = {1.0};
    t->config.campaign = spec;
    t->prepared = std::make_unique<scenario::Scenario>(scenario::Scenario::Prepare(t->config));
    if (t->prepared->ok()) t->designs = t->prepared->Design();
    return t;
  };
  static const std::unique_ptr<Task3> task3 = make();
  return *task3;
}

void BM_Task3FlownInALoop(benchmark::State& state) {
  const Task3& t = Prepared();
  if (!t.prepared->ok()) {
    state.SkipWithError(t.prepared->message().c_str());
    return;
  }
  long flown = 0;
  for (auto _ : state) {
    for (long i = 0; i < kSamples; ++i) {
      const scenario::Flown f =
          t.prepared->FlyOn(t.designs, *t.config.sim_plant, t.config.scenario->options, t.prepared->sim_x0(), true);
      for (const scenario::Flight& flight : f.flights) {
        if (flight.result.diverged) state.SkipWithError("the nominal task-3 flight diverged");
      }
      benchmark::DoNotOptimize(f.flights.data());
      ++flown;
    }
  }
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(flown), benchmark::Counter::kIsRate);
}

void BM_Task3Campaign(benchmark::State& state) {
  const Task3& t = Prepared();
  if (!t.prepared->ok()) {
    state.SkipWithError(t.prepared->message().c_str());
    return;
  }
  scenario::CampaignOptions options;
  // Arg: threads.
  options.samples = kSamples * state.range(0);
  options.threads = static_cast<int>(state.range(0));
  long flown = 0, bounded = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    options.seed = seed++;
    const std::vector<scenario::SampleResult> results =
        scenario::RunCampaign(*t.prepared, t.designs, *t.config.campaign, options);
    for (const scenario::SampleResult& r : results) {
      for (const scenario::Outcome& o : r.outcomes) bounded += o.bounded ? 1 : 0;
    }
    flown += static_cast<long>(results.size());
  }
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(flown), benchmark::Counter::kIsRate);
  state.counters["bounded_fraction"] = flown > 0 ? static_cast<double>(bounded) / (2.0 * static_cast<double>(flown)) : 0.0;
}

void BM_DrydenStep(benchmark::State& state) {
  sim::DrydenTurbulence turbulence(sim::LowAltitudeDryden(30.0, 7.7, 5.0), 1e-3, 1);
  for (auto _ : state) {
    turbulence.Step();
    benchmark::DoNotOptimize(turbulence.velocity_B_m_s().data());
  }
}

BENCHMARK(BM_Task3FlownInALoop)->Unit(benchmark::kSecond)->Iterations(3)->MeasureProcessCPUTime();
BENCHMARK(BM_Task3Campaign)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(3)->MeasureProcessCPUTime();
BENCHMARK(BM_DrydenStep);

}  // namespace
