#pragma once
// Test-local closed loops for the MRAC-family tests: an RK4 step of any right-hand side with
// the input held (zero-order hold, as the sampled controllers assume), and running RMS/max
// accumulators.

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Core>

#include "heli_model/plant.h"

namespace heliadapt::adapt::testing {

/// One classical RK4 step of xdot = f(x) over dt (f writes xdot for x).
inline void Rk4Step(const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd*)>& f, double dt,
                    Eigen::VectorXd* x) {
  Eigen::VectorXd k1(x->size()), k2(x->size()), k3(x->size()), k4(x->size());
  f(*x, &k1);
  f(*x + 0.5 * dt * k1, &k2);
  f(*x + 0.5 * dt * k2, &k3);
  f(*x + dt * k3, &k4);
  *x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// RK4 step of a Plant with u held over dt.
inline void PlantStep(const model::Plant& plant, const Eigen::VectorXd& u, double dt, Eigen::VectorXd* x) {
  Rk4Step([&](const Eigen::VectorXd& state, Eigen::VectorXd* xdot) { plant.Derivatives(state.data(), u.data(), xdot->data()); },
          dt, x);
}

/// RMS and largest magnitude of a sampled signal.
struct RmsMax {
  double sum_sq = 0.0, max_abs = 0.0;
  long count = 0;
  void Add(double value) {
    sum_sq += value * value;
    max_abs = std::max(max_abs, std::abs(value));
    ++count;
  }
  double rms() const { return count ? std::sqrt(sum_sq / count) : 0.0; }
};

}  // namespace heliadapt::adapt::testing
