#pragma once
// Synthetic pole-placement gains of the paper's sizes for benchmarks (the cost of an update
// does not depend on the values): r_q = (s + 5)^(nu - 1), H_p = 1/((s + 1)(s + 2)), K_p = I,
// a pseudo-random postcompensator T (m x p, fixed seed), one precompensated channel, a held
// extra input.
#include <random>
#include <vector>

#include <Eigen/Core>

#include "adapt/pole_placement.h"

namespace heliadapt::bench {

inline adapt::PolePlacementGains SyntheticGains(int m, int nu, int p) {
  adapt::PolePlacementGains gains;
  gains.nu = nu;
  Eigen::VectorXd r_q = Eigen::VectorXd::Ones(1);
  for (int k = 1; k < nu; ++k) {  // (s + 5)^(nu - 1)
    Eigen::VectorXd next = Eigen::VectorXd::Zero(k + 1);
    next.head(k) += 5.0 * r_q;
    next.tail(k) += r_q;
    r_q = next;
  }
  gains.r_q = r_q;
  gains.K_0 = Eigen::MatrixXd::Identity(m, m);
  gains.C.assign(nu - 1, 0.01 * Eigen::MatrixXd::Ones(m, m));
  gains.D.assign(nu, -0.1 * Eigen::MatrixXd::Identity(m, m));
  gains.reference_denominators.assign(m, Eigen::Vector3d(2.0, 3.0, 1.0));
  gains.K_p = Eigen::MatrixXd::Identity(m, m);
  // T of eq. 32, m x p, entries uniform in [-1, 1] from a fixed seed: Eigen's Random() draws
  // from std::rand, whose sequence runs on across benchmark runs, so each run got another T
  // and some of those loops diverged (measured: 1 of 2 repetitions of BM_Task3ClosedLoop/100).
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  gains.postcompensator.resize(m, p);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < p; ++j) gains.postcompensator(i, j) = uniform(generator);
  gains.precompensator_orders.assign(m, 0);
  gains.precompensator_orders[0] = 1;
  std::vector<int> inputs;
  for (int i = 0; i < m; ++i) inputs.push_back(i);
  gains.input_indices = inputs;
  gains.u0 = Eigen::VectorXd::Zero(m + 1);  // one more plant input held at trim (throttle)
  return gains;
}

}  // namespace heliadapt::bench
