// Speed of the linearization (issue 5): the helicopter at hover, Jet Jacobian alone, and the
// whole Linearize() (Jacobian, central-difference check, reductions, TB01PD orders, PBH
// margins, eigenvalues). The trim is solved once outside the timed loop.
#include <benchmark/benchmark.h>

#include <memory>
#include <stdexcept>

#include "bench/hover_point.h"
#include "core/data_path.h"
#include "heli_model/model_factory.h"
#include "linearize/coordinates.h"
#include "linearize/jacobian.h"
#include "linearize/linearize.h"
#include "trim/trim.h"

namespace {

using heliadapt::bench::Hover;
using heliadapt::bench::HoverPoint;

void BM_HoverJetJacobianEuler(benchmark::State& state) {
  const Hover& hover = HoverPoint();
  const heliadapt::linearize::Coordinates coordinates(hover.plant->states(), true);
  const Eigen::VectorXd xi0 = coordinates.FromPlantState(hover.x0);
  for (auto _ : state) {
    auto jacobian = heliadapt::linearize::JetJacobian(*hover.plant, coordinates, xi0, hover.u0);
    benchmark::DoNotOptimize(jacobian.A.data());
  }
}
BENCHMARK(BM_HoverJetJacobianEuler)->Unit(benchmark::kMicrosecond);

void BM_HoverLinearizeFull(benchmark::State& state) {
  const Hover& hover = HoverPoint();
  const heliadapt::linearize::LinearizeOptions options;
  for (auto _ : state) {
    auto result = heliadapt::linearize::Linearize(*hover.plant, hover.x0, hover.u0, options);
    benchmark::DoNotOptimize(result.model.A.data());
  }
}
BENCHMARK(BM_HoverLinearizeFull)->Unit(benchmark::kMicrosecond);

void BM_HoverLinearizeNoRealizationCheck(benchmark::State& state) {
  const Hover& hover = HoverPoint();
  heliadapt::linearize::LinearizeOptions options;
  options.reduce.minimal = "off";
  for (auto _ : state) {
    auto result = heliadapt::linearize::Linearize(*hover.plant, hover.x0, hover.u0, options);
    benchmark::DoNotOptimize(result.model.A.data());
  }
}
BENCHMARK(BM_HoverLinearizeNoRealizationCheck)->Unit(benchmark::kMicrosecond);

}  // namespace
