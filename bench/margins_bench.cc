// One margin analysis (design/margins.h) of the task-3 fixed pole placement
// (examples/design_fixed_pp_task3.yaml: 4 inputs, nu = 5, a controller of 32 filter states
// and 2 of W_c around the 14-state plant), both breaks, multiloop mu bounds included; and the
// same without the mu bounds, to show what they cost. The design is made once, outside the
// timed loop, by the library calls `heliadapt margins` makes.
#include <filesystem>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "core/data_path.h"
#include "design/controller_realization.h"
#include "design/margins.h"
#include "scenario/config.h"
#include "scenario/scenario.h"
#include "scenario/stages.h"

namespace {

const heliadapt::design::DesignedLoop& Task3Loop() {
  static const heliadapt::design::DesignedLoop loop = [] {
    using namespace heliadapt;
    const std::filesystem::path file = DataDirectories().front() / "examples/design_fixed_pp_task3.yaml";
    const scenario::ScenarioConfig config =
        scenario::ReadScenarioConfig(ConfigNode::LoadFile(file), {scenario::Stage::kDesign, {}, {}});
    const scenario::Scenario prepared = scenario::Scenario::Prepare(config);
    if (!prepared.ok()) throw std::runtime_error("task-3 trim or linearization failed: " + prepared.message());
    const scenario::DesignStage stage = scenario::RunDesignStage(prepared);
    if (!stage.ok) throw std::runtime_error("task-3 design failed: " + stage.message);
    return design::RealizeDesignedLoop(prepared.points().front().linear.model,
                                       design::DesignKindName(config.design->spec.kind), stage.points.front().controller,
                                       stage.points.front().point);
  }();
  return loop;
}

void BM_MarginsTask3(benchmark::State& state) {
  const auto& loop = Task3Loop();
  heliadapt::design::MarginOptions options;
  options.multiloop = state.range(0) != 0;
  heliadapt::design::MarginAnalysis analysis;
  for (auto _ : state) {
    analysis = heliadapt::design::AnalyzeMargins(loop, options);
    benchmark::DoNotOptimize(analysis.input.min_singular_value);
  }
  if (!analysis.ok()) state.SkipWithError(analysis.message.c_str());
  state.counters["states"] = loop.plant.num_states() + loop.controller.num_states();
  state.counters["frequencies_in"] = analysis.input.grid_points;
  if (analysis.input.multiloop.computed) state.counters["alpha_in"] = analysis.input.multiloop.guaranteed.alpha;
  state.counters["alpha_unstructured_in"] = analysis.input.multiloop.unstructured.alpha;
}
BENCHMARK(BM_MarginsTask3)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
