// Cost of one controller sample (issue 7: the task 3 closed loop, full model with actuators,
// 1 kHz plant step, adaptive controller, should run at least 20,000 times real time; this
// measures the controller's share). Sizes as in the paper: m = 4, nu = 3 (task 3, 96
// parameters) and m = 5, nu = 4 (task 4, 200 parameters, 80 filter states at relative degree 2).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include <Eigen/Core>

#include "adapt/pole_placement.h"
#include "bench/synthetic_gains.h"

namespace {

using heliadapt::adapt::PolePlacementController;
using heliadapt::adapt::PolePlacementOptions;

void BM_AdaptiveUpdate(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0)), nu = static_cast<int>(state.range(1));
  const int relative_degree = static_cast<int>(state.range(2));
  const int adaptive = static_cast<int>(state.range(3));
  const int p = 14;  // measured plant outputs (task 3: the state without a1, b1, a1_fb, b1_fb, lambda_f)
  PolePlacementOptions options;
  options.adaptive = adaptive != 0;
  options.relative_degree = relative_degree;
  options.controller_period_s = 1e-3;
  options.sigma = 0.01;
  options.adaptation_gain = 1e-3;
  std::vector<heliadapt::SignalInfo> names;
  for (int i = 0; i < m; ++i) {
    std::string name = "z";
    name += std::to_string(i);
    names.push_back({name, "1", ""});
  }
  PolePlacementController controller(heliadapt::bench::SyntheticGains(m, nu, p), options, heliadapt::SignalLayout(names), p, m + 1);
  Eigen::VectorXd y = Eigen::VectorXd::Random(p), command = Eigen::VectorXd::Random(m), u(m + 1);
  double t = 0.0;
  for (auto _ : state) {
    controller.Update(t, 1e-3, y, command, &u);
    t += 1e-3;
    y[0] = 0.01 * u[0];
    benchmark::DoNotOptimize(u.data());
  }
  state.counters["parameters"] = controller.num_parameters();
  state.counters["filter_states"] = controller.num_filter_states();
}
// Args: m, nu, relative degree, adaptive (0: the fixed pole placement).
BENCHMARK(BM_AdaptiveUpdate)
    ->Args({4, 3, 1, 1})
    ->Args({4, 3, 2, 1})
    ->Args({4, 3, 1, 0})
    ->Args({5, 4, 2, 1})
    ->Args({5, 4, 1, 0});

}  // namespace
