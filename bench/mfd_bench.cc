// MFD plus compensators (issue 5 target: under 5 ms for linearize + MFD + compensators of the
// 5x5 helicopter): the X-Cell 60 at hover (trim solved once, outside the timed loop) and a
// random well-scaled 5-input, 5-output, 14-state model (the helicopter's reduced size), with
// both MFD constructions.
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/hover_point.h"
#include "core/data_path.h"
#include "heli_model/model_factory.h"
#include "linearize/linearize.h"
#include "mfd/mfd.h"
#include "trim/trim.h"

namespace {

heliadapt::linearize::LinearModel RandomModel(int n, int m, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  auto random = [&](int r, int c) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&]() { return normal(rng); }));
  };
  heliadapt::linearize::LinearModel model;
  model.A = random(n, n) / std::sqrt(double(n));
  model.B = random(n, m);
  model.C = random(p, n);
  model.D = Eigen::MatrixXd::Zero(p, m);
  return model;
}

using heliadapt::bench::Hover;
using heliadapt::bench::HoverPoint;

// The blended outputs of examples/mfd_hover.yaml: p + phi + 0.1 v, q + theta - 0.1 u,
// r + psi, w, Omega.
Eigen::MatrixXd BlendedPostcompensator(const heliadapt::linearize::LinearModel& model) {
  auto column = [&](const std::string& name) {
    for (int i = 0; i < model.num_outputs(); ++i)
      if (model.outputs[i].name == name) return i;
    throw std::runtime_error("no output " + name);
  };
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(5, model.num_outputs());
  T(0, column("p")) = 1.0, T(0, column("phi")) = 1.0, T(0, column("v")) = 0.1;
  T(1, column("q")) = 1.0, T(1, column("theta")) = 1.0, T(1, column("u")) = -0.1;
  T(2, column("r")) = 1.0, T(2, column("psi")) = 1.0;
  T(3, column("w")) = 1.0;
  T(4, column("Omega")) = 1.0;
  return T;
}

// What `heliadapt mfd` does per operating point on the helicopter: Linearize() (Jacobian,
// checks, reductions) and the whole MFD analysis with the blended postcompensator.
// Arg 0: the linearize defaults (with the minimal-realization check: TB01PD orders, PBH
// margins); arg 1: reduce.minimal = off.
void BM_HoverLinearizeMfdCompensators(benchmark::State& state) {
  const Hover& hover = HoverPoint();
  heliadapt::linearize::LinearizeOptions options;
  if (state.range(0) == 1) options.reduce.minimal = "off";
  const auto first = heliadapt::linearize::Linearize(*hover.plant, hover.x0, hover.u0, options);
  const Eigen::MatrixXd T = BlendedPostcompensator(first.model);
  for (auto _ : state) {
    auto result = heliadapt::linearize::Linearize(*hover.plant, hover.x0, hover.u0, options);
    auto analysis = heliadapt::mfd::AnalyzeLinearModel(result.model, T, {});
    benchmark::DoNotOptimize(analysis);
  }
}
BENCHMARK(BM_HoverLinearizeMfdCompensators)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_HoverAnalyzeOnly(benchmark::State& state) {
  const Hover& hover = HoverPoint();
  const auto result = heliadapt::linearize::Linearize(*hover.plant, hover.x0, hover.u0, {});
  const Eigen::MatrixXd T = BlendedPostcompensator(result.model);
  for (auto _ : state) {
    auto analysis = heliadapt::mfd::AnalyzeLinearModel(result.model, T, {});
    benchmark::DoNotOptimize(analysis);
  }
}
BENCHMARK(BM_HoverAnalyzeOnly)->Unit(benchmark::kMicrosecond);

void BM_HoverCheckMfd(benchmark::State& state) {
  const Hover& hover = HoverPoint();
  const auto result = heliadapt::linearize::Linearize(*hover.plant, hover.x0, hover.u0, {});
  const auto& m = result.model;
  const auto mfd = heliadapt::mfd::ComputeRightCoprimeMfd(m.A, m.B, m.C, m.D);
  for (auto _ : state) {
    auto checks = heliadapt::mfd::CheckMfd(mfd, m.A, m.B, m.C, m.D);
    benchmark::DoNotOptimize(checks);
  }
}
BENCHMARK(BM_HoverCheckMfd)->Unit(benchmark::kMicrosecond);

void BM_HoverMfdOnly(benchmark::State& state) {
  const Hover& hover = HoverPoint();
  const auto result = heliadapt::linearize::Linearize(*hover.plant, hover.x0, hover.u0, {});
  heliadapt::mfd::MfdOptions options;
  options.construction = static_cast<heliadapt::mfd::MfdConstruction>(state.range(0));
  const auto& m = result.model;
  for (auto _ : state) {
    auto mfd = heliadapt::mfd::ComputeRightCoprimeMfd(m.A, m.B, m.C, m.D, options);
    benchmark::DoNotOptimize(mfd);
  }
}
// 0: orthogonal (default), 1: structure theorem.
BENCHMARK(BM_HoverMfdOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_RightCoprimeMfd_n14_m5(benchmark::State& state) {
  const auto model = RandomModel(14, 5, 5, 1);
  heliadapt::mfd::MfdOptions options;
  options.construction = static_cast<heliadapt::mfd::MfdConstruction>(state.range(0));
  for (auto _ : state) {
    auto mfd = heliadapt::mfd::ComputeRightCoprimeMfd(model.A, model.B, model.C, model.D, options);
    benchmark::DoNotOptimize(mfd);
  }
}
BENCHMARK(BM_RightCoprimeMfd_n14_m5)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// MFD, checks on the frequency grid, relative degrees, interactor, W_c, K_p-bar and
// transmission zeros: what `heliadapt mfd` does per operating point.
void BM_AnalyzeLinearModel_n14_m5(benchmark::State& state) {
  const auto model = RandomModel(14, 5, 5, 1);
  for (auto _ : state) {
    auto analysis = heliadapt::mfd::AnalyzeLinearModel(model, Eigen::MatrixXd(), {});
    benchmark::DoNotOptimize(analysis);
  }
}
BENCHMARK(BM_AnalyzeLinearModel_n14_m5)->Unit(benchmark::kMicrosecond);

void BM_TransmissionZeros_n14_m5(benchmark::State& state) {
  const auto model = RandomModel(14, 5, 5, 1);
  for (auto _ : state) {
    auto zeros = heliadapt::mfd::TransmissionZeros(model.A, model.B, model.C, model.D);
    benchmark::DoNotOptimize(zeros);
  }
}
BENCHMARK(BM_TransmissionZeros_n14_m5)->Unit(benchmark::kMicrosecond);

}  // namespace
