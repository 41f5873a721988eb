// Stability margins (design/margins.h) on loops with known margins: textbook SISO loops with
// hand-derived crossovers, Seiler, Packard & Gahinet (2020)'s SISO examples, the spinning
// body of Doyle & Stein (loop-at-a-time margins large, multiloop disk margin small) and the
// MathWorks diskmargin example. Independent checks evaluate the frequency response by dense
// brute force with Eigen's LU, not by the SLICOT routines the analysis uses.
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "design/controller_realization.h"
#include "design/design.h"
#include "design/margins.h"

namespace heliadapt::design {
namespace {

constexpr double kPi = 3.14159265358979323846;

SignalLayout Names(const std::string& prefix, int count) {
  std::vector<SignalInfo> signals;
  for (int i = 0; i < count; ++i) signals.push_back({prefix + std::to_string(i + 1), "1", ""});
  return SignalLayout(signals);
}

/// num(s)/den(s) (highest power first, deg num < deg den) in controllable canonical form.
linearize::LinearModel TransferFunction(std::vector<double> num, std::vector<double> den) {
  const int n = static_cast<int>(den.size()) - 1;
  for (double& c : num) c /= den[0];
  for (int k = n; k >= 0; --k) den[k] /= den[0];
  linearize::LinearModel model;
  model.A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) model.A(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) model.A(n - 1, k) = -den[n - k];  // a_k of s^k
  model.B = Eigen::MatrixXd::Zero(n, 1);
  model.B(n - 1, 0) = 1.0;
  model.C = Eigen::MatrixXd::Zero(1, n);
  for (std::size_t i = 0; i < num.size(); ++i) model.C(0, static_cast<int>(num.size() - 1 - i)) = num[i];
  model.D = Eigen::MatrixXd::Zero(1, 1);
  model.states = Names("x", n);
  model.inputs = Names("u", 1);
  model.outputs = Names("y", 1);
  return model;
}

/// The static controller u = gain y (gain = -1: unity negative feedback, L = P).
linearize::LinearModel StaticGain(const Eigen::MatrixXd& gain) {
  linearize::LinearModel k;
  k.A = Eigen::MatrixXd::Zero(0, 0);
  k.B = Eigen::MatrixXd::Zero(0, gain.cols());
  k.C = Eigen::MatrixXd::Zero(gain.rows(), 0);
  k.D = gain;
  k.inputs = Names("y", static_cast<int>(gain.cols()));
  k.outputs = Names("u", static_cast<int>(gain.rows()));
  return k;
}

MarginAnalysis SisoLoop(std::vector<double> num, std::vector<double> den, const MarginOptions& options = {}) {
  return AnalyzeMargins(TransferFunction(std::move(num), std::move(den)), StaticGain(-Eigen::MatrixXd::Ones(1, 1)),
                        options);
}

std::complex<double> Evaluate(const linearize::LinearModel& m, double w) {
  const Eigen::MatrixXcd pencil = std::complex<double>(0.0, w) * Eigen::MatrixXcd::Identity(m.A.rows(), m.A.rows()) -
                                  m.A.cast<std::complex<double>>();
  return (m.C.cast<std::complex<double>>() * pencil.partialPivLu().solve(m.B.cast<std::complex<double>>()))(0, 0) +
         m.D(0, 0);
}

/// max over a dense log grid of |S - T| / 2 = |(1 - L) / (1 + L)| / 2 for a SISO L.
double BruteForceBalancedPeak(const linearize::LinearModel& L, double w_lo, double w_hi, int points, double* at) {
  double peak = 0.0;
  for (int k = 0; k < points; ++k) {
    const double w = w_lo * std::pow(w_hi / w_lo, static_cast<double>(k) / (points - 1));
    const std::complex<double> l = Evaluate(L, w);
    const double value = std::abs((1.0 - l) / (1.0 + l)) / 2.0;
    if (value > peak) peak = value, *at = w;
  }
  return peak;
}

/// max over w in {0} u [1e-3, 1e3] (301 points) and theta (360 steps, then 200 about the best)
/// of rho(diag(1, e^(j theta)) (S(jw) - I/2)), S = (I + L)^-1 with L = P K (`output`) or K P,
/// K static: the complex mu of two scalar blocks (the D-scaled bound is exact for two blocks).
double BruteForceTwoBlockMuPeak(const linearize::LinearModel& P, const Eigen::MatrixXd& K, bool output) {
  double peak = 0.0;
  for (int k = -1; k <= 300; ++k) {
    const double w = k < 0 ? 0.0 : 1e-3 * std::pow(1e6, k / 300.0);
    const Eigen::MatrixXcd pencil = std::complex<double>(0.0, w) * Eigen::MatrixXcd::Identity(2, 2) -
                                    P.A.cast<std::complex<double>>();
    const Eigen::MatrixXcd Pw = P.C.cast<std::complex<double>>() * pencil.inverse() * P.B.cast<std::complex<double>>();
    const Eigen::MatrixXcd L = output ? Eigen::MatrixXcd(Pw * K) : Eigen::MatrixXcd(K * Pw);
    const Eigen::MatrixXcd Z = (Eigen::MatrixXcd::Identity(2, 2) + L).inverse() - 0.5 * Eigen::MatrixXcd::Identity(2, 2);
    auto rho = [&Z](double theta) {
      Eigen::MatrixXcd QZ = Z;
      QZ.row(1) *= std::polar(1.0, theta);
      return QZ.eigenvalues().cwiseAbs().maxCoeff();
    };
    double best = 0.0, best_theta = 0.0;
    for (int t = 0; t < 360; ++t)
      if (rho(2.0 * kPi * t / 360.0) > best) best = rho(2.0 * kPi * t / 360.0), best_theta = 2.0 * kPi * t / 360.0;
    for (int t = -100; t <= 100; ++t) best = std::max(best, rho(best_theta + 2.0 * kPi / 360.0 * t / 100.0));
    peak = std::max(peak, best);
  }
  return peak;
}

// L = 1/(s (s + 1) (s + 2)): L(jw) = 1 / (-3 w^2 + j w (2 - w^2)), real at w = sqrt 2 with
// L = -1/6, so the upper gain margin is 6 (15.56 dB) at sqrt 2 rad/s and no lower margin. The gain
// crossover solves x (x + 1) (x + 4) = 1 for x = w^2; PM = 90 deg - atan w - atan(w / 2).
TEST(Margins, ThirdOrderIntegratorLoopHandDerived) {
  const MarginAnalysis a = SisoLoop({1.0}, {1.0, 3.0, 2.0, 0.0});
  ASSERT_TRUE(a.ok()) << a.message;
  const ChannelMargins& c = a.input.channels.at(0);
  EXPECT_NEAR(c.gain_margin_upper_db, 20.0 * std::log10(6.0), 1e-9);
  EXPECT_NEAR(c.upper_frequency_rad_s, std::sqrt(2.0), 1e-9);
  EXPECT_EQ(c.gain_margin_lower_db, -std::numeric_limits<double>::infinity());
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 * (lo + hi);
    (x * (x + 1.0) * (x + 4.0) > 1.0 ? hi : lo) = x;
  }
  const double wc = std::sqrt(0.5 * (lo + hi));
  const double pm = 90.0 - (std::atan(wc) + std::atan(wc / 2.0)) * 180.0 / kPi;
  EXPECT_NEAR(c.phase_frequency_rad_s, wc, 1e-9);
  EXPECT_NEAR(c.phase_margin_deg, pm, 1e-7);  // 53.41 deg at 0.446 rad/s (Octave margin: 53.411, 0.4457)
  EXPECT_NEAR(c.delay_margin_s, pm * kPi / 180.0 / wc, 1e-7);
  // The same loop seen at the plant output (SISO: identical).
  EXPECT_NEAR(a.output.channels.at(0).gain_margin_upper_db, c.gain_margin_upper_db, 1e-9);
  // SISO: all channels at once is the channel itself.
  ASSERT_TRUE(a.input.multiloop.computed);
  EXPECT_NEAR(a.input.multiloop.guaranteed.alpha, c.disk.alpha, 1e-6 * c.disk.alpha);
  EXPECT_NEAR(a.input.multiloop.unstructured.alpha, c.disk.alpha, 1e-6 * c.disk.alpha);
}

// Gain 3: the margin shrinks to 6/3 = 2 (6.02 dB) at the same frequency; gain 10 > 6 leaves an
// unstable closed loop, which gets no margins.
TEST(Margins, GainScalesMarginAndUnstableLoopIsReported) {
  const MarginAnalysis a = SisoLoop({3.0}, {1.0, 3.0, 2.0, 0.0});
  ASSERT_TRUE(a.ok());
  EXPECT_NEAR(a.input.channels[0].gain_margin_upper_db, 20.0 * std::log10(2.0), 1e-9);
  const MarginAnalysis unstable = SisoLoop({10.0}, {1.0, 3.0, 2.0, 0.0});
  EXPECT_EQ(unstable.termination, MarginTermination::kUnstableClosedLoop);
  EXPECT_GT(unstable.max_closed_loop_real, 0.0);
  EXPECT_TRUE(unstable.input.channels.empty());
  EXPECT_FALSE(MarginAnalysisToJson(unstable).contains("plant_input"));
}

// Pure delay margins: L = 2/s crosses |L| = 1 at w = 2 with phase -90 deg: PM 90 deg and
// tau = (pi/2)/2 = pi/4 s; no phase crossover (no gain margin), and S - T = (s - 2)/(s + 2) has
// |.| = 1 everywhere: disk alpha = 2 (every gain, +-90 deg). L = 2/(s + 1): crossover at sqrt 3
// rad/s, PM 180 - 60 = 120 deg, tau = (2 pi / 3) / sqrt 3.
TEST(Margins, DelayMarginsHandDerived) {
  const MarginAnalysis a = SisoLoop({2.0}, {1.0, 0.0});
  ASSERT_TRUE(a.ok());
  const ChannelMargins& c = a.input.channels[0];
  EXPECT_NEAR(c.phase_margin_deg, 90.0, 1e-9);
  EXPECT_NEAR(c.phase_frequency_rad_s, 2.0, 1e-9);
  EXPECT_NEAR(c.delay_margin_s, kPi / 4.0, 1e-9);
  EXPECT_TRUE(std::isinf(c.gain_margin_upper_db));
  EXPECT_NEAR(c.disk.alpha, 2.0, 1e-6);
  EXPECT_NEAR(c.disk.gain_min, 0.0, 1e-6);
  EXPECT_NEAR(c.disk.phase_deg, 90.0, 1e-4);

  const MarginAnalysis b = SisoLoop({2.0}, {1.0, 1.0});
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b.input.channels[0].phase_frequency_rad_s, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(b.input.channels[0].phase_margin_deg, 120.0, 1e-8);
  EXPECT_NEAR(b.input.channels[0].delay_margin_s, (2.0 * kPi / 3.0) / std::sqrt(3.0), 1e-9);
}

// Open-loop unstable, closed-loop stable: L = 2/(s - 1), closed-loop pole -1. l(0) = -2: the loop
// goes unstable when the gain drops below 1/2 (lower margin -6.02 dB at w = 0), never when it
// rises; |L| = 1 at sqrt 3 with arg L = -120 deg: PM 60 deg.
TEST(Margins, LowerGainMarginOfAnOpenLoopUnstablePlant) {
  const MarginAnalysis a = SisoLoop({2.0}, {1.0, -1.0});
  ASSERT_TRUE(a.ok()) << a.message;
  const ChannelMargins& c = a.input.channels[0];
  EXPECT_NEAR(c.gain_margin_lower_db, 20.0 * std::log10(0.5), 1e-9);
  EXPECT_EQ(c.lower_frequency_rad_s, 0.0);
  EXPECT_TRUE(std::isinf(c.gain_margin_upper_db));
  EXPECT_NEAR(c.phase_margin_deg, 60.0, 1e-8);
}

// Seiler, Packard & Gahinet (2020), the first SISO example, L = 25/(s^3 + 10 s^2 + 10 s + 10):
// the paper's balanced disk margin alpha = 0.46, +-4.05 dB, +-25.8 deg, at about 1.94 rad/s
// (printed in the paper; the values python-control's tests quote from it). The classical gain
// margin is exact: L(j sqrt 10) = 25 / (-90), GM = 3.6 (11.13 dB) at sqrt 10 rad/s.
TEST(Margins, SeilerFirstExample) {
  const MarginAnalysis a = SisoLoop({25.0}, {1.0, 10.0, 10.0, 10.0});
  ASSERT_TRUE(a.ok());
  const ChannelMargins& c = a.input.channels[0];
  EXPECT_NEAR(c.gain_margin_upper_db, 20.0 * std::log10(3.6), 1e-9);
  EXPECT_NEAR(c.upper_frequency_rad_s, std::sqrt(10.0), 1e-9);
  EXPECT_NEAR(c.disk.alpha, 0.46, 0.005);
  EXPECT_NEAR(c.disk.gain_db, 4.05, 0.01);
  EXPECT_NEAR(c.disk.phase_deg, 25.8, 0.05);
  EXPECT_NEAR(c.disk_frequency_rad_s, 1.94, 0.02);
  // Against brute force on 2e5 points: alpha = 0.4581 at 1.955 rad/s (Octave: 0.4581, 1.9551).
  double at = 0.0;
  const double peak = BruteForceBalancedPeak(TransferFunction({25.0}, {1.0, 10.0, 10.0, 10.0}), 0.01, 100.0, 200001, &at);
  EXPECT_NEAR(c.disk.alpha, 1.0 / peak, 1e-6);
  EXPECT_NEAR(c.disk_frequency_rad_s, at, 1e-3);
  // Octave's margin(): PM 29.110 deg at 1.7844 rad/s.
  EXPECT_NEAR(c.phase_margin_deg, 29.110, 1e-3);
  EXPECT_NEAR(c.phase_frequency_rad_s, 1.7844, 1e-4);
}

// Seiler et al.'s second SISO example, L = 6.25 (s + 3)(s + 5) / (s (s + 1)^2 (s^2 + 0.18 s + 100)),
// a resonance of damping 0.009 at 10 rad/s, on a grid of 3 points per decade: the phase
// crossover in the resonance against a brute-force sweep, the margins against Octave.
TEST(Margins, SeilerSecondExampleOnACoarseGrid) {
  MarginOptions coarse;
  coarse.points_per_decade = 3;
  const std::vector<double> num = {6.25, 50.0, 93.75};  // 6.25 (s^2 + 8 s + 15)
  // s (s + 1)^2 (s^2 + 0.18 s + 100) = s^5 + 2.18 s^4 + 101.36 s^3 + 200.18 s^2 + 100 s
  const std::vector<double> den = {1.0, 2.18, 101.36, 200.18, 100.0, 0.0};
  const MarginAnalysis a = SisoLoop(num, den, coarse);
  ASSERT_TRUE(a.ok()) << a.message;
  const ChannelMargins& c = a.input.channels[0];
  const linearize::LinearModel L = TransferFunction(num, den);
  // Brute force: every sign change of Im L on 2e5 points over [0.1, 100] rad/s (spacing 3.5e-5
  // relative, 1/250 of the resonance's width).
  std::vector<double> crossings, gains;
  double previous = 0.0, w_previous = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double w = 0.1 * std::pow(1000.0, k / 199999.0);
    const std::complex<double> l = Evaluate(L, w);
    if (k > 0 && previous * l.imag() < 0.0) {
      crossings.push_back(0.5 * (w + w_previous));
      gains.push_back(-1.0 / l.real());
    }
    previous = l.imag(), w_previous = w;
  }
  ASSERT_GE(crossings.size(), 1u);
  std::vector<double> found;
  for (double w : c.phase_crossovers_rad_s)
    if (w > 0.1 && w < 100.0) found.push_back(w);
  ASSERT_EQ(found.size(), crossings.size());
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_NEAR(found[i], crossings[i], 1e-4 * crossings[i]);
    EXPECT_NEAR(c.critical_gains[i], gains[i], 1e-3 * std::abs(gains[i]));
  }
  // Octave margin(): GM 2.9012 at 9.9439 rad/s, PM 42.446 deg at 0.6712 rad/s.
  EXPECT_NEAR(c.gain_margin_upper_db, 20.0 * std::log10(2.9012), 1e-3);
  EXPECT_NEAR(c.upper_frequency_rad_s, 9.9439, 1e-3);
  EXPECT_NEAR(c.phase_margin_deg, 42.446, 1e-3);
  double at = 0.0;
  const double peak = BruteForceBalancedPeak(L, 0.1, 100.0, 200000, &at);
  EXPECT_NEAR(c.disk.alpha, 1.0 / peak, 1e-5);
}

// A resonance of damping 1e-4 at 10 rad/s adds a small circle to the Nyquist plot of
// 2/(s (s + 1)): L = 2/(s (s + 1)) + a s / (s^2 + 2e-3 s + 100) with a = 2e-5 crosses the negative
// real axis twice within 1e-3 rad/s of 10 rad/s (at L ~ -0.02 and ~ -0.01 + ...), the pair lying
// inside one interval of a 3-points-per-decade grid, where no sign change shows. Both must be
// found (imaginary-axis zeros of L(s) - L(-s), points about lightly damped poles) as a
// brute-force sweep with 1e-7 rad/s spacing finds them.
TEST(Margins, CloseCrossoverPairInsideOneGridIntervalIsFound) {
  const double a = 2e-5;
  const std::vector<double> num = {a, 2.0 + a, 0.004, 200.0};
  const std::vector<double> den = {1.0, 1.002, 100.002, 100.0, 0.0};  // s (s + 1)(s^2 + 0.002 s + 100)
  MarginOptions coarse;
  coarse.points_per_decade = 3;
  const MarginAnalysis r = SisoLoop(num, den, coarse);
  ASSERT_TRUE(r.ok()) << r.message;
  const linearize::LinearModel L = TransferFunction(num, den);
  std::vector<double> crossings, gains;
  double previous = 0.0;
  for (int k = 0; k <= 200000; ++k) {
    const double w = 9.99 + 0.02 * k / 200000.0;
    const std::complex<double> l = Evaluate(L, w);
    if (k > 0 && previous * l.imag() < 0.0) crossings.push_back(w), gains.push_back(-1.0 / l.real());
    previous = l.imag();
  }
  ASSERT_EQ(crossings.size(), 2u);
  const ChannelMargins& c = r.input.channels[0];
  std::vector<double> found, found_gains;
  for (std::size_t i = 0; i < c.phase_crossovers_rad_s.size(); ++i)
    if (std::abs(c.phase_crossovers_rad_s[i] - 10.0) < 0.01)
      found.push_back(c.phase_crossovers_rad_s[i]), found_gains.push_back(c.critical_gains[i]);
  ASSERT_EQ(found.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(found[i], crossings[i], 2e-7);
    EXPECT_NEAR(found_gains[i], gains[i], 1e-4 * gains[i]);
  }
  EXPECT_NEAR(c.gain_margin_upper_db, 20.0 * std::log10(std::min(gains[0], gains[1])), 1e-3);
}

// The spinning body (Doyle & Stein; Zhou, Doyle & Glover, "Robust and Optimal Control"):
// P = [s - a^2, a (s + 1); -a (s + 1), s - a^2] / (s^2 + a^2) with K = I, a = 10. Each loop
// alone, with the other closed, is l = 1/s: infinite gain margins, 90 deg, and disk alpha 2.
// Simultaneous gains f_1 = g, f_2 = 1/g: the closed loop's characteristic polynomial is
// s^2 + (f_1 + f_2) s + a^2 (1 - f_1 - f_2) + (1 + a^2) f_1 f_2, unstable once
// f_1 + f_2 = 2 + 1/a^2; with g = (2 + alpha)/(2 - alpha) that is alpha = 2 / sqrt(4 a^2 + 1) =
// 0.09988, so the multiloop disk margin is at most that; complex factors do slightly better
// (0.09975). Two scalar blocks: mu is exactly max_theta rho(diag(1, e^(j theta)) Z), swept by
// brute force over theta and w as the independent check of both bounds.
TEST(Margins, SpinningBodyLoopAtATimeLargeMultiloopSmall) {
  const double a = 10.0;
  linearize::LinearModel P;
  P.A = (Eigen::MatrixXd(2, 2) << 0.0, a, -a, 0.0).finished();
  P.B = Eigen::MatrixXd::Identity(2, 2);
  P.C = (Eigen::MatrixXd(2, 2) << 1.0, a, -a, 1.0).finished();
  P.D = Eigen::MatrixXd::Zero(2, 2);
  P.states = Names("x", 2);
  P.inputs = Names("u", 2);
  P.outputs = Names("y", 2);
  const MarginAnalysis r = AnalyzeMargins(P, StaticGain(-Eigen::MatrixXd::Identity(2, 2)));
  ASSERT_TRUE(r.ok()) << r.message;
  for (const LoopMargins* loop : {&r.input, &r.output}) {
    for (const ChannelMargins& c : loop->channels) {
      EXPECT_TRUE(std::isinf(c.gain_margin_upper_db));
      EXPECT_TRUE(std::isinf(c.gain_margin_lower_db));
      EXPECT_NEAR(c.phase_margin_deg, 90.0, 1e-8);
      EXPECT_NEAR(c.phase_frequency_rad_s, 1.0, 1e-9);
      EXPECT_NEAR(c.disk.alpha, 2.0, 1e-6);
    }
    const double real_gains_bound = 2.0 / std::sqrt(4.0 * a * a + 1.0);
    const MultiloopDiskMargin& mm = loop->multiloop;
    ASSERT_TRUE(mm.computed);
    EXPECT_LE(mm.guaranteed.alpha, real_gains_bound * (1.0 + 1e-9));
    EXPECT_LE(mm.guaranteed.alpha, mm.alpha_upper_bound * (1.0 + 1e-9));
    EXPECT_LE(mm.unstructured.alpha, mm.guaranteed.alpha * (1.0 + 1e-9));
    EXPECT_NEAR(mm.guaranteed.alpha, 1.0 / BruteForceTwoBlockMuPeak(P, Eigen::MatrixXd::Identity(2, 2), loop == &r.output),
                1e-5);
    EXPECT_NEAR(mm.alpha_upper_bound, mm.guaranteed.alpha, 1e-6);
  }
}

// MathWorks' diskmargin reference example: the spinning body with the static controller
// C = [1 -2; 0 1] in negative feedback (u = -C y). Printed there for the loop at the plant
// output: loop-at-a-time disk margins 2 and 2, multiloop DiskMargin 0.3754 (LowerBound 0.3754,
// UpperBound 0.3762) at frequency 0, GainMargin [0.6839 1.4621], PhaseMargin +-21.2607 deg.
TEST(Margins, MathWorksDiskMarginExample) {
  linearize::LinearModel P;
  P.A = (Eigen::MatrixXd(2, 2) << 0.0, 10.0, -10.0, 0.0).finished();
  P.B = Eigen::MatrixXd::Identity(2, 2);
  P.C = (Eigen::MatrixXd(2, 2) << 1.0, 10.0, -10.0, 1.0).finished();
  P.D = Eigen::MatrixXd::Zero(2, 2);
  P.states = Names("x", 2);
  P.inputs = Names("u", 2);
  P.outputs = Names("y", 2);
  const Eigen::MatrixXd C = (Eigen::MatrixXd(2, 2) << 1.0, -2.0, 0.0, 1.0).finished();
  const MarginAnalysis r = AnalyzeMargins(P, StaticGain(-C));
  ASSERT_TRUE(r.ok()) << r.message;
  for (const ChannelMargins& c : r.output.channels) EXPECT_NEAR(c.disk.alpha, 2.0, 1e-6);
  // Our bounds fall inside MathWorks' interval (they are tighter): alpha = 0.3762.
  const MultiloopDiskMargin& mm = r.output.multiloop;
  EXPECT_GE(mm.guaranteed.alpha, 0.3754 - 5e-5);
  EXPECT_LE(mm.alpha_upper_bound, 0.3762 + 5e-5);
  EXPECT_NEAR(mm.guaranteed.gain_min, 0.6839, 1e-3);
  EXPECT_NEAR(mm.guaranteed.gain_max, 1.4621, 2e-3);
  EXPECT_GE(mm.guaranteed.phase_deg, 21.2607 - 0.01);
  EXPECT_LE(mm.guaranteed.phase_deg, 2.0 * std::atan(0.3762 / 2.0) * 180.0 / kPi + 0.01);
  EXPECT_LT(mm.frequency_rad_s, 1e-3);
  EXPECT_NEAR(mm.guaranteed.alpha, 1.0 / BruteForceTwoBlockMuPeak(P, C, true), 1e-5);
}

// An LQ design realized from its gain point (kind "lq", u = Q K x read from the states) keeps
// Kalman's guarantees at the plant input (Safonov & Athans 1977): with R = rho I the return
// difference satisfies sigma_min(I + L_i(jw)) >= 1 at every w, so each loop has an infinite upper
// gain margin, a lower margin of at most -6.02 dB (k = 1/2) and at least 60 deg of phase margin.
// The plant is an unstable, lightly damped 4-state, 2-input model.
TEST(Margins, LqLoopKeepsKalmansGuarantees) {
  linearize::LinearModel model;
  model.A = (Eigen::MatrixXd(4, 4) << 0.0, 1.0, 0.0, 0.0, 2.0, -0.1, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.3, 0.0, -25.0, -0.2)
                .finished();
  model.B = (Eigen::MatrixXd(4, 2) << 0.0, 0.0, 1.0, 0.2, 0.0, 0.0, -0.5, 2.0).finished();
  model.C = Eigen::MatrixXd::Identity(4, 4);
  model.D = Eigen::MatrixXd::Zero(4, 2);
  model.states = Names("x", 4);
  model.inputs = Names("u", 2);
  model.outputs = model.states;
  DesignOptions options;
  options.kind = DesignKind::kLq;
  options.lq.state_weight = Eigen::Vector4d(10.0, 1.0, 3.0, 0.5).asDiagonal();
  options.lq.input_weight = 2.0 * Eigen::MatrixXd::Identity(2, 2);
  const PointDesign d = DesignPoint(model, options);
  ASSERT_TRUE(d.ok) << d.message;
  const DesignedLoop loop = RealizeDesignedLoop(model, DesignKindName(options.kind), d.controller, d.point);
  EXPECT_TRUE(loop.reads_states);
  const MarginAnalysis r = AnalyzeMargins(loop);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.input.min_singular_value, 1.0 - 1e-9);
  for (const ChannelMargins& c : r.input.channels) {
    EXPECT_TRUE(std::isinf(c.gain_margin_upper_db)) << c.channel;
    EXPECT_LE(c.gain_margin_lower_db, 20.0 * std::log10(0.5) + 1e-9) << c.channel;
    EXPECT_GE(std::abs(c.phase_margin_deg), 60.0 - 1e-6) << c.channel;
  }
  // sigma_max(S) <= 1 then gives ||S - I/2||_inf <= 3/2: an unstructured alpha of at least 2/3.
  EXPECT_GE(r.input.multiloop.unstructured.alpha, 2.0 / 3.0 - 1e-9);
}

TEST(Margins, DiskRangeAndOptions) {
  const DiskRange d = DiskFromAlpha(0.45);
  EXPECT_NEAR(d.gain_max, 2.45 / 1.55, 1e-12);
  EXPECT_NEAR(d.gain_min, 1.55 / 2.45, 1e-12);
  EXPECT_NEAR(d.phase_deg, 2.0 * std::atan(0.225) * 180.0 / kPi, 1e-12);  // 25.4 deg
  EXPECT_EQ(DiskFromAlpha(3.0).gain_min, 0.0);
  MarginOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.points_per_decade = 1;
  EXPECT_NE(options.Validate().find("points_per_decade"), std::string::npos);
  const MarginAnalysis bad = SisoLoop({1.0}, {1.0, 1.0}, options);
  EXPECT_EQ(bad.termination, MarginTermination::kInvalidOptions);
  // Infinite margins are null in JSON.
  const nlohmann::json j = MarginAnalysisToJson(SisoLoop({2.0}, {1.0, 0.0}));
  EXPECT_TRUE(j["plant_input"]["channels"][0]["gain_margin_upper_db"].is_null());
  EXPECT_TRUE(j["targets"]["delay_margin_s"]["met"].get<bool>());
}

}  // namespace
}  // namespace heliadapt::design
