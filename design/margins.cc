#include "design/margins.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "core/error.h"
#include "design/margins_numerics.h"

namespace heliadapt::design {

using margins_internal::FrequencyResponse;
using margins_internal::System;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / M_PI;

// ---- Frequency grid -------------------------------------------------------------------------

/// Moduli below this fraction of the largest are taken as poles at the origin.
double NonzeroFloor(const Eigen::VectorXcd& poles) {
  double largest = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) largest = std::max(largest, std::abs(poles[i]));
  return 1e-9 * std::max(1.0, largest);
}

/// Grid range from the poles (or the options).
void GridRange(const Eigen::VectorXcd& poles, const MarginOptions& options, double* low, double* high) {
  const double floor = NonzeroFloor(poles);
  double smallest = kInf, largest = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const double r = std::abs(poles[i]);
    if (r <= floor) continue;
    smallest = std::min(smallest, r);
    largest = std::max(largest, r);
  }
  if (!std::isfinite(smallest)) smallest = largest = 1.0;
  *low = options.min_frequency_rad_s > 0.0 ? options.min_frequency_rad_s : 1e-2 * smallest;
  *high = options.max_frequency_rad_s > 0.0 ? options.max_frequency_rad_s : 1e2 * largest;
}

/// Points around every lightly damped pole p (damping < 0.7): Im p + k |Re p| / 2.
void AddResonances(const Eigen::VectorXcd& poles, const MarginOptions& options, double low, double high,
                   std::vector<double>* grid) {
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const double wd = poles[i].imag(), sigma = std::abs(poles[i].real());
    if (wd <= 0.0 || sigma > 0.7 * std::abs(poles[i]) || wd < low || wd > high) continue;
    const double spacing = std::max(0.5 * sigma, 1e-9 * wd);
    for (int k = -options.resonance_points; k <= options.resonance_points; ++k) {
      const double w = wd + k * spacing;
      if (w > 0.0) grid->push_back(w);
    }
  }
}

std::vector<double> BuildGrid(const Eigen::VectorXcd& poles, const MarginOptions& options,
                              const std::vector<double>& extra) {
  double low = 0.0, high = 0.0;
  GridRange(poles, options, &low, &high);
  std::vector<double> grid{0.0};
  const int count = std::max(2, static_cast<int>(std::ceil(options.points_per_decade * std::log10(high / low))) + 1);
  for (int k = 0; k < count; ++k) grid.push_back(low * std::pow(high / low, static_cast<double>(k) / (count - 1)));
  AddResonances(poles, options, low, high, &grid);
  for (double w : extra)
    if (std::isfinite(w) && w >= 0.0) grid.push_back(w);
  std::sort(grid.begin(), grid.end());
  std::vector<double> unique;
  for (double w : grid)
    if (unique.empty() || w > unique.back() * (1.0 + 1e-12) + 1e-300) unique.push_back(w);
  return unique;
}

// ---- Loop at a time -------------------------------------------------------------------------

/// l_j = e_j^T (I + L E_j)^-1 L e_j with E_j = I - e_j e_j^T: inject w at channel j, close the
/// others (u_k = -z_k), return z_j. False when I + D E_j is singular.
bool ChannelLoop(const System& L, int j, System* l) {
  const int m = L.inputs();
  Eigen::MatrixXd E = Eigen::MatrixXd::Identity(m, m);
  E(j, j) = 0.0;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(m, m) + L.D * E);
  if (!lu.isInvertible()) return false;
  const Eigen::MatrixXd N = lu.inverse();  // z = N (C x + D e_j w)
  const Eigen::VectorXd e = Eigen::VectorXd::Unit(m, j);
  l->A = L.A - L.B * E * N * L.C;
  l->B = L.B * e - L.B * E * N * L.D * e;
  l->C = (N * L.C).row(j);
  l->D = Eigen::MatrixXd::Constant(1, 1, (N * L.D * e)(j));
  return true;
}

/// Crossover candidates from the imaginary-axis zeros of g(s) = l(s) - l(-s) (phase) and
/// h(s) = l(s) l(-s) - 1 (gain); l(-s) has the realization (-A, b, -c, d).
void AxisZeroCandidates(const System& l, double tolerance, std::vector<double>* phase, std::vector<double>* gain) {
  const int n = l.states();
  if (n == 0) return;
  System g;
  g.A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  g.A.topLeftCorner(n, n) = l.A;
  g.A.bottomRightCorner(n, n) = -l.A;
  g.B = Eigen::MatrixXd(2 * n, 1);
  g.B << l.B, l.B;
  g.C = Eigen::MatrixXd(1, 2 * n);
  g.C << l.C, l.C;
  g.D = Eigen::MatrixXd::Zero(1, 1);
  System mirror{-l.A, l.B, -l.C, l.D};
  System h = margins_internal::Series(mirror, l);
  h.D(0, 0) -= 1.0;
  auto collect = [tolerance](const Eigen::VectorXcd& zeros, std::vector<double>* out) {
    for (Eigen::Index i = 0; i < zeros.size(); ++i)
      if (zeros[i].imag() > 0.0 && std::abs(zeros[i].real()) <= tolerance * std::max(1.0, std::abs(zeros[i])))
        out->push_back(zeros[i].imag());
  };
  collect(margins_internal::Zeros(g), phase);
  // With D_h = d^2 - 1 invertible the zeros of h are the eigenvalues of A_h - B_h D_h^-1 C_h
  // (a Hamiltonian matrix), cheaper than the pencil reduction.
  if (std::abs(h.D(0, 0)) > 1e-8)
    collect((h.A - h.B * h.C / h.D(0, 0)).eigenvalues(), gain);
  else
    collect(margins_internal::Zeros(h), gain);
}

/// Roots of f on (0, inf): sign changes on the grid, plus candidates confirmed by a sign
/// change within a small bracket or by |f| below `flat`, each refined; sorted and unique.
std::vector<double> Crossings(const std::function<double(double)>& f, const std::vector<double>& grid,
                              const std::vector<double>& values, const std::vector<double>& candidates, double flat) {
  std::vector<double> roots;
  for (std::size_t k = 1; k < grid.size(); ++k) {
    if (grid[k - 1] <= 0.0 || !std::isfinite(values[k - 1]) || !std::isfinite(values[k])) continue;
    if (values[k - 1] * values[k] <= 0.0 && values[k - 1] != values[k])
      roots.push_back(margins_internal::RefineRoot(f, grid[k - 1], values[k - 1], grid[k], values[k], 1e-13 * grid[k]));
  }
  for (double w : candidates) {
    bool found = false;
    for (double width : {1e-9, 1e-7, 1e-5, 1e-3}) {
      const double a = w * (1.0 - width), b = w * (1.0 + width), fa = f(a), fb = f(b);
      if (std::isfinite(fa) && std::isfinite(fb) && fa * fb <= 0.0 && fa != fb) {
        roots.push_back(margins_internal::RefineRoot(f, a, fa, b, fb, 1e-13 * w));
        found = true;
        break;
      }
    }
    if (!found && std::abs(f(w)) < flat) roots.push_back(w);
  }
  std::sort(roots.begin(), roots.end());
  std::vector<double> unique;
  // A sign change through a pole leaves |f| near 1 at the refined point; a root leaves the
  // rounding of the frequency response, 1e-5 of |l| on the helicopter loops (their
  // realizations are far from minimal), so roots are accepted up to 1e-3.
  for (double w : roots) {
    if (!(std::abs(f(w)) < 1e-3)) continue;
    if (unique.empty() || w > unique.back() * (1.0 + 1e-8)) unique.push_back(w);
  }
  return unique;
}

/// Golden-section maximisation of f on [a, b] to a relative width `tolerance`; returns the best
/// (w, f(w)) seen.
std::pair<double, double> GoldenMax(const std::function<double(double)>& f, double a, double b, double tolerance) {
  constexpr double kRatio = 0.6180339887498949;
  double x1 = b - kRatio * (b - a), x2 = a + kRatio * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int iteration = 0; iteration < 100 && (b - a) > tolerance * std::max(b, 1e-12); ++iteration) {
    if (f1 > f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - kRatio * (b - a);
      f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + kRatio * (b - a);
      f2 = f(x2);
    }
  }
  return f1 > f2 ? std::make_pair(x1, f1) : std::make_pair(x2, f2);
}

/// The S(jw) of a break point on its grid (one TB05AD sweep), and S at any other frequency.
struct Sweep {
  FrequencyResponse response;
  std::vector<double> grid;
  std::vector<Eigen::MatrixXcd> values;  ///< S(j grid[k])
  Eigen::MatrixXd D;                     ///< S(inf)
};

/// Gain, phase and delay margins of channel j from l_j = 1/S_jj - 1 (the frequency response of
/// the whole closed loop, whose poles are stable, so l_j is evaluated without its own
/// realization) with the axis-zero candidates of l_j's realization and its direct term d.
void ClassicalMargins(Sweep& sweep, int j, const std::vector<double>& phase_candidates,
                      const std::vector<double>& gain_candidates, double d, ChannelMargins* out) {
  auto l_of = [](std::complex<double> s_jj) {
    return std::abs(s_jj) > 0.0 ? 1.0 / s_jj - 1.0 : std::complex<double>(kInf, 0.0);
  };
  auto value = [&](double w) { return l_of(sweep.response.At(w)(j, j)); };
  // Where |l| < 1e-8, 1/S_jj - 1 is rounding: no phase crossover is sought there.
  auto phase_of = [](std::complex<double> v) { return std::abs(v) > 1e-8 ? v.imag() / std::abs(v) : kNaN; };
  auto phase_f = [&](double w) { return phase_of(value(w)); };
  auto gain_f = [&](double w) { return std::log(std::abs(value(w))); };
  const std::vector<double>& grid = sweep.grid;
  std::vector<double> phase_values(grid.size()), gain_values(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const std::complex<double> v = l_of(sweep.values[k](j, j));
    phase_values[k] = grid[k] > 0.0 ? phase_of(v) : kNaN;
    gain_values[k] = grid[k] > 0.0 ? std::log(std::abs(v)) : kNaN;
  }
  out->phase_crossovers_rad_s = Crossings(phase_f, grid, phase_values, phase_candidates, 1e-9);
  out->gain_crossovers_rad_s = Crossings(gain_f, grid, gain_values, gain_candidates, 1e-9);

  // Critical gains: -1/l at w = 0 (l(0) finite), at each phase crossover, at w = inf (d != 0).
  std::vector<std::pair<double, double>> critical;  // (k, w)
  // l(0) beyond 1e10 is a pole at the origin up to rounding (an integrator): no critical gain.
  const std::complex<double> l0 = l_of(sweep.values.front()(j, j));  // grid[0] = 0
  if (std::abs(l0) < 1e10 && std::abs(l0) > 1e-300) {
    critical.emplace_back(-1.0 / l0.real(), 0.0);
    out->phase_crossovers_rad_s.insert(out->phase_crossovers_rad_s.begin(), 0.0);
  }
  for (double w : out->phase_crossovers_rad_s)
    if (w > 0.0) critical.emplace_back(-1.0 / value(w).real(), w);
  if (d != 0.0) critical.emplace_back(-1.0 / d, kInf);
  for (const auto& [k, w] : critical) {
    out->critical_gains.push_back(k);
    if (k > 1.0 && 20.0 * std::log10(k) < out->gain_margin_upper_db) {
      out->gain_margin_upper_db = 20.0 * std::log10(k);
      out->upper_frequency_rad_s = w;
    }
    if (k > 0.0 && k < 1.0 && 20.0 * std::log10(k) > out->gain_margin_lower_db) {
      out->gain_margin_lower_db = 20.0 * std::log10(k);
      out->lower_frequency_rad_s = w;
    }
  }
  for (double w : out->gain_crossovers_rad_s) {
    double pm = 180.0 + std::arg(value(w)) * kDeg;  // (0, 360]
    if (pm > 180.0) pm -= 360.0;
    out->phase_margins_deg.push_back(pm);
    if (std::abs(pm) < std::abs(out->phase_margin_deg)) out->phase_margin_deg = pm, out->phase_frequency_rad_s = w;
    const double delay = (pm < 0.0 ? pm + 360.0 : pm) / kDeg / w;
    if (delay < out->delay_margin_s) out->delay_margin_s = delay, out->delay_frequency_rad_s = w;
  }
  if (std::abs(d) > 1.0) out->delay_margin_s = 0.0, out->delay_frequency_rad_s = kInf;
}

/// Loop-at-a-time disk margin of channel j: 1 / max_w |S_jj(jw) - 1/2|, the grid maximum
/// (w = 0 and inf included) refined at its largest local maxima.
void ChannelDisk(Sweep& sweep, int j, const MarginOptions& options, ChannelMargins* out) {
  const std::vector<double>& grid = sweep.grid;
  std::vector<double> values(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) values[k] = std::abs(sweep.values[k](j, j) - 0.5);
  double best = std::abs(sweep.D(j, j) - 0.5), best_w = kInf;
  std::vector<std::size_t> maxima;
  for (std::size_t k = 0; k < grid.size(); ++k)
    if ((k == 0 || values[k] >= values[k - 1]) && (k + 1 == grid.size() || values[k] >= values[k + 1]))
      maxima.push_back(k);
  std::sort(maxima.begin(), maxima.end(), [&values](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  if (static_cast<int>(maxima.size()) > options.refined_peaks) maxima.resize(static_cast<std::size_t>(options.refined_peaks));
  auto f = [&sweep, j](double w) { return std::abs(sweep.response.At(w)(j, j) - 0.5); };
  for (std::size_t k : maxima) {
    if (values[k] > best) best = values[k], best_w = grid[k];
    const auto [w, value] = GoldenMax(f, grid[k == 0 ? 0 : k - 1], grid[std::min(k + 1, grid.size() - 1)],
                                      options.peak_tolerance);
    if (value > best) best = value, best_w = w;
  }
  out->disk = DiskFromAlpha(best > 0.0 ? 1.0 / best : kInf);
  out->disk_frequency_rad_s = best_w;
}

// ---- Multiloop disk margin ------------------------------------------------------------------

/// The mu upper bound of Z = S(jw) - I/2: min(AB13MD's certificate, the balanced sigma);
/// `x` is AB13MD's warm start (cleared between unrelated frequencies).
double MuOf(const Eigen::MatrixXcd& Z, double w, std::vector<double>* x, Eigen::VectorXd* d, std::string* failure) {
  double bound = kNaN;
  std::string message;
  if (!margins_internal::MuUpperBound(Z, &bound, d, x, &message)) {
    *failure = message + " at " + std::to_string(w) + " rad/s";
    return kNaN;
  }
  return std::min(bound, margins_internal::BalancedSigmaBound(Z));
}

/// max_w mu(S(jw) - I/2) from above and below. The balanced sigma bound is taken on every grid
/// point; AB13MD only where that bound exceeds the best AB13MD value so far (in decreasing
/// order of the cheap bound: the grid maximum is the same as with AB13MD everywhere). The
/// largest peaks are then refined, and the lower bound is taken at the maximiser.
void Multiloop(Sweep& sweep, const MarginOptions& options, MultiloopDiskMargin* out, int* evaluated,
               std::string* failure) {
  const std::vector<double>& grid = sweep.grid;
  const int n = static_cast<int>(sweep.D.rows());
  const Eigen::MatrixXcd half = 0.5 * Eigen::MatrixXcd::Identity(n, n);
  std::vector<double> cheap(grid.size()), upper(grid.size(), kNaN);
  for (std::size_t k = 0; k < grid.size(); ++k) cheap[k] = margins_internal::BalancedSigmaBound(sweep.values[k] - half);
  std::vector<std::size_t> order(grid.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&cheap](std::size_t a, std::size_t b) { return cheap[a] > cheap[b]; });
  double best = -kInf, best_w = kNaN;
  std::vector<double> x;
  Eigen::VectorXd d;
  for (std::size_t k : order) {
    if (!(cheap[k] > best)) break;
    x.clear();
    upper[k] = MuOf(sweep.values[k] - half, grid[k], &x, &d, failure);
    ++out->mu_evaluations;
    if (upper[k] > best) best = upper[k], best_w = grid[k];
  }
  // The largest evaluated peaks, refined between their grid neighbours (AB13MD warm along the
  // shrinking bracket).
  std::vector<std::size_t> peaks;
  for (std::size_t k : order) {
    if (std::isnan(upper[k]) || static_cast<int>(peaks.size()) >= options.refined_peaks) continue;
    bool near = false;
    for (std::size_t p : peaks) near = near || (k > p ? k - p : p - k) <= 2;
    if (!near) peaks.push_back(k);
  }
  for (std::size_t k : peaks) {
    x.clear();
    auto f = [&](double w) {
      ++out->mu_evaluations;
      return MuOf(sweep.response.At(w) - half, w, &x, &d, failure);
    };
    const auto [w, value] = GoldenMax(f, grid[k == 0 ? 0 : k - 1], grid[std::min(k + 1, grid.size() - 1)],
                                      options.peak_tolerance);
    if (value > best) best = value, best_w = w;
  }
  *evaluated += out->mu_evaluations;
  // At w = inf: S(inf) - I/2.
  const Eigen::MatrixXcd Z_inf = sweep.D.cast<std::complex<double>>() - half;
  double bound_inf = 0.0;
  std::string ignored;
  x.clear();
  if (margins_internal::MuUpperBound(Z_inf, &bound_inf, &d, &x, &ignored) && bound_inf > best)
    best = bound_inf, best_w = kInf;
  out->computed = true;
  out->mu_upper = best;
  out->frequency_rad_s = best_w;
  // Lower bound at the maximiser (any frequency gives a lower bound of the peak).
  const Eigen::MatrixXcd Z =
      (std::isfinite(best_w) ? sweep.response.At(best_w) : Eigen::MatrixXcd(sweep.D.cast<std::complex<double>>())) - half;
  double check = 0.0;
  x.clear();
  margins_internal::MuUpperBound(Z, &check, &d, &x, &ignored);
  out->mu_lower = std::min(out->mu_upper, margins_internal::MuLowerBound(Z, d, options.lower_bound_starts));
  out->guaranteed = DiskFromAlpha(out->mu_upper > 0.0 ? 1.0 / out->mu_upper : kInf);
  out->alpha_upper_bound = out->mu_lower > 0.0 ? 1.0 / out->mu_lower : kInf;
}

// ---- One break point ------------------------------------------------------------------------

/// Margins of the loop L (negative-feedback convention) at one break point; `names` per channel.
bool AnalyzeBreak(const System& L, LoopBreak where, const std::vector<std::string>& names,
                  const MarginOptions& options, LoopMargins* out, std::string* failure) {
  out->where = where;
  System S;
  if (!margins_internal::Sensitivity(L, &S)) {
    *failure = "I + L(inf) is singular";
    return false;
  }
  const int m = L.inputs();
  // Exact peaks (AB13DD): ||S|| and ||S - I/2||.
  std::vector<double> extra;
  double norm = 0.0, peak = 0.0;
  if (!margins_internal::LinfNorm(S, &norm, &peak, failure)) return false;
  out->min_singular_value = 1.0 / norm;
  out->min_singular_value_frequency_rad_s = peak;
  extra.push_back(peak);
  System balanced = S;
  balanced.D -= 0.5 * Eigen::MatrixXd::Identity(m, m);
  if (!margins_internal::LinfNorm(balanced, &norm, &peak, failure)) return false;
  out->multiloop.unstructured = DiskFromAlpha(1.0 / norm);
  out->multiloop.unstructured_frequency_rad_s = peak;
  extra.push_back(peak);
  // Each channel's loop l_j: its poles join the grid, its axis zeros are crossover candidates.
  std::vector<Eigen::VectorXcd> pole_sets{L.A.eigenvalues(), S.A.eigenvalues()};
  std::vector<std::vector<double>> phase_candidates(static_cast<std::size_t>(m)), gain_candidates(phase_candidates);
  std::vector<double> directs(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) {
    System l;
    if (!ChannelLoop(L, j, &l)) {
      *failure = "channel " + names[static_cast<std::size_t>(j)] + " opened alone leaves an ill-posed loop";
      return false;
    }
    pole_sets.push_back(l.A.eigenvalues());
    directs[static_cast<std::size_t>(j)] = l.D(0, 0);
    AxisZeroCandidates(l, options.axis_tolerance, &phase_candidates[static_cast<std::size_t>(j)],
                       &gain_candidates[static_cast<std::size_t>(j)]);
  }
  Eigen::Index total = 0;
  for (const auto& set : pole_sets) total += set.size();
  Eigen::VectorXcd poles(total);
  total = 0;
  for (const auto& set : pole_sets) poles.segment(total, set.size()) = set, total += set.size();
  Sweep sweep{FrequencyResponse(S), BuildGrid(poles, options, extra), {}, S.D};
  for (double w : sweep.grid) sweep.values.push_back(sweep.response.At(w));
  out->grid_points = static_cast<int>(sweep.grid.size());
  out->channels.resize(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) {
    ChannelMargins& c = out->channels[static_cast<std::size_t>(j)];
    c.channel = names[static_cast<std::size_t>(j)];
    ClassicalMargins(sweep, j, phase_candidates[static_cast<std::size_t>(j)], gain_candidates[static_cast<std::size_t>(j)],
                     directs[static_cast<std::size_t>(j)], &c);
    ChannelDisk(sweep, j, options, &c);
  }
  if (options.multiloop) {
    std::string mu_failure;
    Multiloop(sweep, options, &out->multiloop, &out->grid_points, &mu_failure);
    if (!mu_failure.empty()) {
      *failure = mu_failure;
      return false;
    }
  }
  return true;
}

System ToSystem(const linearize::LinearModel& model) {
  System s{model.A, model.B, model.C, model.D};
  if (s.D.size() == 0) s.D = Eigen::MatrixXd::Zero(model.num_outputs(), model.num_inputs());
  return s;
}

std::string Format(double value, int precision = 3) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out << std::setprecision(precision) << value;
  return out.str();
}

nlohmann::json Number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

nlohmann::json NumberList(const std::vector<double>& values) {
  nlohmann::json list = nlohmann::json::array();
  for (double v : values) list.push_back(Number(v));
  return list;
}

nlohmann::json DiskJson(const DiskRange& disk) {
  return {{"alpha", Number(disk.alpha)},       {"gain_min", Number(disk.gain_min)},
          {"gain_max", Number(disk.gain_max)}, {"gain_db", Number(disk.gain_db)},
          {"phase_deg", Number(disk.phase_deg)}};
}

nlohmann::json LoopJson(const LoopMargins& loop) {
  nlohmann::json channels = nlohmann::json::array();
  for (const ChannelMargins& c : loop.channels)
    channels.push_back({{"channel", c.channel},
                        {"gain_margin_upper_db", Number(c.gain_margin_upper_db)},
                        {"upper_frequency_rad_s", Number(c.upper_frequency_rad_s)},
                        {"gain_margin_lower_db", Number(c.gain_margin_lower_db)},
                        {"lower_frequency_rad_s", Number(c.lower_frequency_rad_s)},
                        {"phase_margin_deg", Number(c.phase_margin_deg)},
                        {"phase_frequency_rad_s", Number(c.phase_frequency_rad_s)},
                        {"delay_margin_s", Number(c.delay_margin_s)},
                        {"delay_frequency_rad_s", Number(c.delay_frequency_rad_s)},
                        {"phase_crossovers_rad_s", NumberList(c.phase_crossovers_rad_s)},
                        {"critical_gains", NumberList(c.critical_gains)},
                        {"gain_crossovers_rad_s", NumberList(c.gain_crossovers_rad_s)},
                        {"phase_margins_deg", NumberList(c.phase_margins_deg)},
                        {"disk", DiskJson(c.disk)},
                        {"disk_frequency_rad_s", Number(c.disk_frequency_rad_s)}});
  const MultiloopDiskMargin& mm = loop.multiloop;
  nlohmann::json multiloop = {{"computed", mm.computed},
                              {"unstructured", DiskJson(mm.unstructured)},
                              {"unstructured_frequency_rad_s", Number(mm.unstructured_frequency_rad_s)}};
  if (mm.computed) {
    multiloop["guaranteed"] = DiskJson(mm.guaranteed);
    multiloop["alpha_lower_bound"] = Number(mm.guaranteed.alpha);
    multiloop["alpha_upper_bound"] = Number(mm.alpha_upper_bound);
    multiloop["mu_upper"] = Number(mm.mu_upper);
    multiloop["mu_lower"] = Number(mm.mu_lower);
    multiloop["frequency_rad_s"] = Number(mm.frequency_rad_s);
    multiloop["mu_evaluations"] = mm.mu_evaluations;
  }
  return {{"where", LoopBreakName(loop.where)},
          {"channels", channels},
          {"min_singular_value_I_plus_L", Number(loop.min_singular_value)},
          {"min_singular_value_frequency_rad_s", Number(loop.min_singular_value_frequency_rad_s)},
          {"multiloop", multiloop},
          {"frequencies_evaluated", loop.grid_points}};
}

void LoopReport(const LoopMargins& loop, std::ostream& out) {
  out << (loop.where == LoopBreak::kPlantInput ? "loop broken at the plant input" : "loop broken at the plant output")
      << " (each channel alone, the others closed):\n";
  out << "  channel        GM+ dB (rad/s)    GM- dB (rad/s)    PM deg (rad/s)    delay ms   disk alpha (+-dB, +-deg)\n";
  for (const ChannelMargins& c : loop.channels) {
    std::ostringstream row;
    row << "  " << std::left << std::setw(14) << c.channel << " " << std::setw(17)
        << (Format(c.gain_margin_upper_db) + " (" + Format(c.upper_frequency_rad_s) + ")") << " " << std::setw(17)
        << (Format(c.gain_margin_lower_db) + " (" + Format(c.lower_frequency_rad_s) + ")") << " " << std::setw(17)
        << (Format(c.phase_margin_deg) + " (" + Format(c.phase_frequency_rad_s) + ")") << " " << std::setw(10)
        << Format(1e3 * c.delay_margin_s) << " " << Format(c.disk.alpha) << " (" << Format(c.disk.gain_db) << ", "
        << Format(c.disk.phase_deg) << ")";
    out << row.str() << "\n";
  }
  out << "  all at once: min sigma(I + L) " << Format(loop.min_singular_value) << " at "
      << Format(loop.min_singular_value_frequency_rad_s) << " rad/s";
  const MultiloopDiskMargin& mm = loop.multiloop;
  if (mm.computed)
    out << "; disk alpha in [" << Format(mm.guaranteed.alpha) << ", " << Format(mm.alpha_upper_bound)
        << "]: gain [" << Format(mm.guaranteed.gain_min) << ", " << Format(mm.guaranteed.gain_max) << "] (+-"
        << Format(mm.guaranteed.gain_db) << " dB), phase +-" << Format(mm.guaranteed.phase_deg) << " deg at "
        << Format(mm.frequency_rad_s) << " rad/s";
  out << "; unstructured alpha " << Format(mm.unstructured.alpha) << "\n";
}

}  // namespace

// ---- Public API -----------------------------------------------------------------------------

DiskRange DiskFromAlpha(double alpha) {
  DiskRange disk;
  disk.alpha = alpha;
  if (!(alpha < 2.0)) {
    disk.gain_min = 0.0;
    disk.gain_max = kInf;
    disk.gain_db = kInf;
  } else {
    disk.gain_min = (2.0 - alpha) / (2.0 + alpha);
    disk.gain_max = (2.0 + alpha) / (2.0 - alpha);
    disk.gain_db = 20.0 * std::log10(disk.gain_max);
  }
  disk.phase_deg = std::isfinite(alpha) ? 2.0 * std::atan(alpha / 2.0) * kDeg : 180.0;
  return disk;
}

const char* LoopBreakName(LoopBreak where) {
  return where == LoopBreak::kPlantInput ? "plant_input" : "plant_output";
}

const char* MarginTerminationName(MarginTermination termination) {
  switch (termination) {
    case MarginTermination::kOk: return "ok";
    case MarginTermination::kUnstableClosedLoop: return "unstable_closed_loop";
    case MarginTermination::kIllPosed: return "ill_posed";
    case MarginTermination::kNumericalFailure: return "numerical_failure";
    case MarginTermination::kInvalidOptions: return "invalid_options";
  }
  return "unknown";
}

std::string MarginOptions::Validate() const {
  if (points_per_decade < 2 || points_per_decade > 10000) return "points_per_decade: must be in [2, 10000]";
  if (!(min_frequency_rad_s >= 0.0) || !(max_frequency_rad_s >= 0.0)) return "min/max_frequency: must be >= 0";
  if (min_frequency_rad_s > 0.0 && max_frequency_rad_s > 0.0 && !(max_frequency_rad_s > min_frequency_rad_s))
    return "max_frequency: must exceed min_frequency";
  if (resonance_points < 0 || resonance_points > 1000) return "resonance_points: must be in [0, 1000]";
  if (refined_peaks < 0 || refined_peaks > 100) return "refined_peaks: must be in [0, 100]";
  if (!(peak_tolerance > 0.0 && peak_tolerance < 1.0)) return "peak_tolerance: must be in (0, 1)";
  if (!(axis_tolerance > 0.0 && axis_tolerance < 1.0)) return "axis_tolerance: must be in (0, 1)";
  if (!(stability_tolerance >= 0.0)) return "stability_tolerance: must be >= 0";
  if (lower_bound_starts < 1 || lower_bound_starts > 100) return "lower_bound_starts: must be in [1, 100]";
  return {};
}

MarginOptions ReadMarginOptions(const ConfigNode& node) {
  MarginOptions o;
  o.points_per_decade =
      static_cast<int>(node.GetInRange("points_per_decade", o.points_per_decade, 2, 10000, "an integer in [2, 10000]"));
  o.min_frequency_rad_s = node.GetInRange("min_frequency", o.min_frequency_rad_s, 0.0, 1e9, "rad/s, >= 0 (0: automatic)");
  o.max_frequency_rad_s = node.GetInRange("max_frequency", o.max_frequency_rad_s, 0.0, 1e9, "rad/s, >= 0 (0: automatic)");
  o.resonance_points =
      static_cast<int>(node.GetInRange("resonance_points", o.resonance_points, 0, 1000, "an integer in [0, 1000]"));
  o.refined_peaks = static_cast<int>(node.GetInRange("refined_peaks", o.refined_peaks, 0, 100, "an integer in [0, 100]"));
  o.peak_tolerance = node.GetInRange("peak_tolerance", o.peak_tolerance, 1e-15, 0.5, "relative, (0, 0.5]");
  o.axis_tolerance = node.GetInRange("axis_tolerance", o.axis_tolerance, 1e-15, 0.5, "relative, (0, 0.5]");
  o.stability_tolerance = node.GetInRange("stability_tolerance", o.stability_tolerance, 0.0, 1e3, "1/s, >= 0");
  o.multiloop = node.Get<bool>("multiloop", o.multiloop);
  o.lower_bound_starts =
      static_cast<int>(node.GetInRange("lower_bound_starts", o.lower_bound_starts, 1, 100, "an integer in [1, 100]"));
  if (const std::string problem = o.Validate(); !problem.empty()) throw node.Error("", problem);
  return o;
}

MarginAnalysis AnalyzeMargins(const linearize::LinearModel& plant, const linearize::LinearModel& controller,
                              const MarginOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MarginAnalysis result;
  auto finish = [&](MarginTermination termination, std::string message) {
    result.termination = termination;
    result.message = std::move(message);
    result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  if (const std::string problem = options.Validate(); !problem.empty())
    return finish(MarginTermination::kInvalidOptions, problem);
  HELIADAPT_CHECK(controller.num_inputs() == plant.num_outputs() && controller.num_outputs() == plant.num_inputs(),
                  "AnalyzeMargins: the controller must map the plant outputs to the plant inputs");
  const System P = ToSystem(plant), K = ToSystem(controller);
  const System L_in = margins_internal::Negated(margins_internal::Series(P, K));   // -K P
  const System L_out = margins_internal::Negated(margins_internal::Series(K, P));  // -P K
  System S;
  if (!margins_internal::Sensitivity(L_in, &S))
    return finish(MarginTermination::kIllPosed, "I - K(inf) P(inf) is singular: the closed loop is not proper");
  result.closed_loop_poles = S.A.eigenvalues();
  result.max_closed_loop_real = result.closed_loop_poles.size() ? result.closed_loop_poles.real().maxCoeff() : -kInf;
  if (!(result.max_closed_loop_real < -options.stability_tolerance)) {
    std::ostringstream message;
    message << "the nominal closed loop is unstable: a pole at real part " << result.max_closed_loop_real
            << " 1/s (no margins)";
    return finish(MarginTermination::kUnstableClosedLoop, message.str());
  }
  std::string failure;
  if (!AnalyzeBreak(L_in, LoopBreak::kPlantInput, plant.inputs.Names(), options, &result.input, &failure) ||
      !AnalyzeBreak(L_out, LoopBreak::kPlantOutput, plant.outputs.Names(), options, &result.output, &failure))
    return finish(MarginTermination::kNumericalFailure, failure);
  return finish(MarginTermination::kOk, "");
}

std::string MarginAnalysis::BriefReport() const {
  std::ostringstream out;
  out << "margins: " << MarginTerminationName(termination);
  if (!message.empty()) out << ": " << message;
  out << " (closed-loop max Re " << Format(max_closed_loop_real) << " 1/s, " << Format(time_s, 2) << " s)\n";
  if (!ok()) return out.str();
  LoopReport(input, out);
  LoopReport(output, out);
  return out.str();
}

TargetCheck CheckTargets(const MarginAnalysis& analysis, const MarginTargets& targets) {
  HELIADAPT_CHECK(analysis.ok(), "CheckTargets: the analysis failed");
  TargetCheck check;
  for (const ChannelMargins& c : analysis.input.channels) {
    const double gm = std::min(c.gain_margin_upper_db, -c.gain_margin_lower_db);
    if (gm < check.gain_margin_db) check.gain_margin_db = gm, check.gain_channel = c.channel;
    if (std::abs(c.phase_margin_deg) < check.phase_margin_deg)
      check.phase_margin_deg = std::abs(c.phase_margin_deg), check.phase_channel = c.channel;
    if (c.delay_margin_s < check.delay_margin_s) check.delay_margin_s = c.delay_margin_s, check.delay_channel = c.channel;
  }
  const MultiloopDiskMargin& mm = analysis.input.multiloop;
  check.disk_alpha = mm.computed ? mm.guaranteed.alpha : mm.unstructured.alpha;
  check.gain_met = check.gain_margin_db >= targets.gain_margin_db;
  check.phase_met = check.phase_margin_deg >= targets.phase_margin_deg;
  check.delay_met = check.delay_margin_s >= targets.delay_margin_s;
  check.disk_met = check.disk_alpha >= targets.disk_alpha;
  return check;
}

std::string MarginsOneLine(const MarginAnalysis& analysis, const MarginTargets& targets) {
  std::ostringstream out;
  if (!analysis.ok()) {
    out << "margins: " << MarginTerminationName(analysis.termination) << (analysis.message.empty() ? "" : ": ")
        << analysis.message;
    return out.str();
  }
  const TargetCheck c = CheckTargets(analysis, targets);
  const DiskRange disk = DiskFromAlpha(c.disk_alpha);
  // A channel name only where a finite worst value has one.
  auto at = [](const std::string& channel) { return channel.empty() ? std::string() : " (" + channel + ")"; };
  out << "margins at the plant input: worst GM " << Format(c.gain_margin_db) << " dB" << at(c.gain_channel) << ", PM "
      << Format(c.phase_margin_deg) << " deg" << at(c.phase_channel) << ", delay " << Format(1e3 * c.delay_margin_s)
      << " ms" << at(c.delay_channel) << "; all inputs at once disk alpha "
      << Format(c.disk_alpha) << " (+-" << Format(disk.gain_db) << " dB, +-" << Format(disk.phase_deg) << " deg)";
  std::vector<std::string> missed;
  if (!c.gain_met) missed.push_back("gain " + Format(targets.gain_margin_db) + " dB");
  if (!c.phase_met) missed.push_back("phase " + Format(targets.phase_margin_deg) + " deg");
  if (!c.delay_met) missed.push_back("delay " + Format(1e3 * targets.delay_margin_s) + " ms");
  if (!c.disk_met) missed.push_back("disk alpha " + Format(targets.disk_alpha));
  if (missed.empty()) {
    out << "; every target met";
  } else {
    out << "; targets missed:";
    for (std::size_t k = 0; k < missed.size(); ++k) out << (k ? ", " : " ") << missed[k];
  }
  return out.str();
}

nlohmann::json MarginAnalysisToJson(const MarginAnalysis& analysis, const MarginTargets& targets) {
  nlohmann::json j = {{"termination", MarginTerminationName(analysis.termination)},
                      {"message", analysis.message},
                      {"max_closed_loop_real", Number(analysis.max_closed_loop_real)},
                      {"time_s", analysis.time_s}};
  nlohmann::json poles = nlohmann::json::array();
  for (Eigen::Index i = 0; i < analysis.closed_loop_poles.size(); ++i)
    poles.push_back({analysis.closed_loop_poles[i].real(), analysis.closed_loop_poles[i].imag()});
  j["closed_loop_poles"] = poles;
  if (!analysis.ok()) return j;
  j["plant_input"] = LoopJson(analysis.input);
  j["plant_output"] = LoopJson(analysis.output);
  // Targets on the plant-input loop: the worst channel and the multiloop disk.
  const TargetCheck check = CheckTargets(analysis, targets);
  auto target = [](double required, double measured, bool met) {
    return nlohmann::json{{"required", required}, {"measured", Number(measured)}, {"met", met}};
  };
  j["targets"] = {{"where", "plant_input"},
                  {"gain_margin_db", target(targets.gain_margin_db, check.gain_margin_db, check.gain_met)},
                  {"phase_margin_deg", target(targets.phase_margin_deg, check.phase_margin_deg, check.phase_met)},
                  {"disk_alpha", target(targets.disk_alpha, check.disk_alpha, check.disk_met)},
                  {"delay_margin_s", target(targets.delay_margin_s, check.delay_margin_s, check.delay_met)}};
  return j;
}

}  // namespace heliadapt::design
