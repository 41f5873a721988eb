#include "sim/dryden.h"

#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.h"
#include "core/units.h"

namespace heliadapt::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// One second-order Dryden filter K (1 + sqrt(3) T s) / (1 + T s)^2, T = L / V, in controllable
// form, discretized exactly at step h for unit white noise of intensity pi.
struct SecondOrder {
  Eigen::Matrix2d phi, noise_factor, stationary;
  Eigen::RowVector2d c;
};

SecondOrder DiscretizeSecondOrder(double sigma_m_s, double L_m, double V_m_s, double h_s) {
  const double T = L_m / V_m_s, lambda = 1.0 / T;
  const double K = sigma_m_s * std::sqrt(L_m / (kPi * V_m_s));
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -lambda * lambda, -2.0 * lambda;
  const Eigen::Vector2d B(0.0, 1.0);
  SecondOrder f;
  f.c << K * lambda * lambda, K * lambda * lambda * std::sqrt(3.0) * T;
  // Van Loan: exp([[-A, B pi B^T], [0, A^T]] h) = [[., F12], [0, F22]]; Phi = F22^T, Q_d = Phi F12.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M.topLeftCorner<2, 2>() = -A * h_s;
  M.topRightCorner<2, 2>() = B * kPi * B.transpose() * h_s;
  M.bottomRightCorner<2, 2>() = A.transpose() * h_s;
  const Eigen::Matrix4d E = M.exp();
  f.phi = E.bottomRightCorner<2, 2>().transpose();
  Eigen::Matrix2d Q = f.phi * E.topRightCorner<2, 2>();
  Q = 0.5 * (Q + Q.transpose());
  const Eigen::LLT<Eigen::Matrix2d> llt(Q);
  HELIADAPT_CHECK(llt.info() == Eigen::Success, "Dryden: the discrete noise covariance is not positive definite");
  f.noise_factor = llt.matrixL();
  // Stationary covariance: P = Phi P Phi^T + Q_d, as (I - Phi (x) Phi) vec(P) = vec(Q_d).
  Eigen::Matrix4d kron;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) kron.block<2, 2>(2 * i, 2 * j) = f.phi(i, j) * f.phi;
  }
  const Eigen::Vector4d vec_q(Q(0, 0), Q(1, 0), Q(0, 1), Q(1, 1));
  const Eigen::Vector4d vec_p = (Eigen::Matrix4d::Identity() - kron).partialPivLu().solve(vec_q);
  f.stationary << vec_p[0], vec_p[2], vec_p[1], vec_p[3];
  f.stationary = 0.5 * (f.stationary + f.stationary.transpose());
  return f;
}

// A uniform double in [0, 1) from the 53 high bits of a 64-bit draw: the same on every platform.
double Uniform01(std::mt19937_64& generator) { return static_cast<double>(generator() >> 11) * 0x1.0p-53; }

}  // namespace

std::string DrydenOptions::Validate() const {
  for (const auto& [name, sigma] : {std::pair{"sigma_u_m_s", sigma_u_m_s}, std::pair{"sigma_v_m_s", sigma_v_m_s},
                                    std::pair{"sigma_w_m_s", sigma_w_m_s}}) {
    if (!(sigma >= 0.0 && sigma <= 100.0)) return std::string(name) + " must be in [0, 100] m/s";
  }
  for (const auto& [name, L] : {std::pair{"L_u_m", L_u_m}, std::pair{"L_v_m", L_v_m}, std::pair{"L_w_m", L_w_m}}) {
    if (!(L >= 0.1 && L <= 1e5)) return std::string(name) + " must be in [0.1, 1e5] m";
  }
  if (!(airspeed_m_s >= kMinAirspeed_m_s && airspeed_m_s <= 1e3)) {
    return "airspeed_m_s must be in [" + std::to_string(kMinAirspeed_m_s) + ", 1000] m/s";
  }
  return {};
}

DrydenOptions DrydenOptions::Scaled(double factor) const {
  DrydenOptions scaled = *this;
  scaled.sigma_u_m_s *= factor;
  scaled.sigma_v_m_s *= factor;
  scaled.sigma_w_m_s *= factor;
  return scaled;
}

DrydenOptions LowAltitudeDryden(double altitude_m, double wind_speed_6m_m_s, double airspeed_m_s) {
  const double h_ft = altitude_m / kFoot_m;
  const double base = 0.177 + 0.000823 * h_ft;
  DrydenOptions o;
  o.L_w_m = altitude_m;
  o.L_u_m = o.L_v_m = h_ft / std::pow(base, 1.2) * kFoot_m;
  o.sigma_w_m_s = 0.1 * wind_speed_6m_m_s;
  o.sigma_u_m_s = o.sigma_v_m_s = o.sigma_w_m_s / std::pow(base, 0.4);
  o.airspeed_m_s = airspeed_m_s;
  return o;
}

DrydenTurbulence::DrydenTurbulence(const DrydenOptions& options, double step_s, std::uint64_t seed)
    : options_(options) {
  const std::string invalid = options.Validate();
  HELIADAPT_CHECK(invalid.empty(), "DrydenOptions: " + invalid);
  HELIADAPT_CHECK(step_s > 0.0, "DrydenTurbulence: step_s > 0");
  const double V = options.airspeed_m_s;
  // u: unit-variance first-order state s_{k+1} = phi s_k + sqrt(1 - phi^2) xi, u_g = sigma_u s.
  phi_u_ = std::exp(-V * step_s / options.L_u_m);
  noise_u_ = std::sqrt(1.0 - phi_u_ * phi_u_);
  const SecondOrder v = DiscretizeSecondOrder(options.sigma_v_m_s, options.L_v_m, V, step_s);
  const SecondOrder w = DiscretizeSecondOrder(options.sigma_w_m_s, options.L_w_m, V, step_s);
  phi_v_ = v.phi, noise_v_ = v.noise_factor, c_v_ = v.c, stationary_v_ = v.stationary;
  phi_w_ = w.phi, noise_w_ = w.noise_factor, c_w_ = w.c, stationary_w_ = w.stationary;
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         0x44727964u /* a stream of its own: "Dryd" */};
  generator_.seed(sequence);
  // The first sample from the stationary distribution.
  x_u_ = StandardNormal();
  const Eigen::Matrix2d start_v = stationary_v_.llt().matrixL(), start_w = stationary_w_.llt().matrixL();
  Eigen::Vector2d xi;
  xi << StandardNormal(), StandardNormal();
  x_v_ = start_v * xi;
  xi << StandardNormal(), StandardNormal();
  x_w_ = start_w * xi;
  gust_ = {options_.sigma_u_m_s > 0.0 ? options_.sigma_u_m_s * x_u_ : 0.0,
           options_.sigma_v_m_s > 0.0 ? c_v_.dot(x_v_) : 0.0, options_.sigma_w_m_s > 0.0 ? c_w_.dot(x_w_) : 0.0};
}

double DrydenTurbulence::StandardNormal() {
  const double u1 = 1.0 - Uniform01(generator_), u2 = Uniform01(generator_);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

void DrydenTurbulence::Step() {
  x_u_ = phi_u_ * x_u_ + noise_u_ * StandardNormal();
  Eigen::Vector2d xi;
  xi << StandardNormal(), StandardNormal();
  x_v_ = phi_v_ * x_v_ + noise_v_ * xi;
  xi << StandardNormal(), StandardNormal();
  x_w_ = phi_w_ * x_w_ + noise_w_ * xi;
  // A component of zero intensity stays +0 exactly (0 times a negative state would be -0).
  gust_[0] = options_.sigma_u_m_s > 0.0 ? options_.sigma_u_m_s * x_u_ : 0.0;
  gust_[1] = options_.sigma_v_m_s > 0.0 ? c_v_.dot(x_v_) : 0.0;
  gust_[2] = options_.sigma_w_m_s > 0.0 ? c_w_.dot(x_w_) : 0.0;
}

double DrydenTurbulence::Psd(int component, double omega_rad_s) const {
  const double V = options_.airspeed_m_s;
  if (component == 0) {
    const double L = options_.L_u_m, a = L * omega_rad_s / V;
    return options_.sigma_u_m_s * options_.sigma_u_m_s * 2.0 * L / (kPi * V) / (1.0 + a * a);
  }
  const double sigma = component == 1 ? options_.sigma_v_m_s : options_.sigma_w_m_s;
  const double L = component == 1 ? options_.L_v_m : options_.L_w_m, a = L * omega_rad_s / V;
  return sigma * sigma * L / (kPi * V) * (1.0 + 3.0 * a * a) / ((1.0 + a * a) * (1.0 + a * a));
}

double DrydenTurbulence::Autocorrelation(int component, double tau_s) const {
  const double V = options_.airspeed_m_s, tau = std::abs(tau_s);
  if (component == 0) return options_.sigma_u_m_s * options_.sigma_u_m_s * std::exp(-V * tau / options_.L_u_m);
  const double sigma = component == 1 ? options_.sigma_v_m_s : options_.sigma_w_m_s;
  const double L = component == 1 ? options_.L_v_m : options_.L_w_m;
  return sigma * sigma * (1.0 - V * tau / (2.0 * L)) * std::exp(-V * tau / L);
}

double DrydenTurbulence::SampledVariance(int component) const {
  if (component == 0) return options_.sigma_u_m_s * options_.sigma_u_m_s;
  const Eigen::RowVector2d& c = component == 1 ? c_v_ : c_w_;
  const Eigen::Matrix2d& P = component == 1 ? stationary_v_ : stationary_w_;
  return c * P * c.transpose();
}

}  // namespace heliadapt::sim
