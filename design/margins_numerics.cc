#include "design/margins_numerics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlopt.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "core/error.h"
#include "mfd/mfd.h"

// SLICOT (Debian libslicot-dev) has no C header: Fortran entry points, arguments by pointer,
// arrays column-major, COMPLEX*16 laid out as std::complex<double>, one hidden length
// argument per CHARACTER argument (gfortran).
extern "C" {
// Frequency response C (freq I - A)^-1 B with A reduced to Hessenberg form on the first call.
void tb05ad_(const char* baleig, const char* inita, const int* n, const int* m, const int* p,
             const std::complex<double>* freq, double* a, const int* lda, double* b, const int* ldb, double* c,
             const int* ldc, double* rcond, std::complex<double>* g, const int* ldg, double* evre, double* evim,
             std::complex<double>* hinvb, const int* ldhinv, int* iwork, double* dwork, const int* ldwork,
             std::complex<double>* zwork, const int* lzwork, int* info, long baleig_len, long inita_len);
// L-infinity norm of a state-space system (Bruinsma-Steinbuch).
void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd, const int* n, const int* m,
             const int* p, double* fpeak, const double* a, const int* lda, const double* e, const int* lde,
             const double* b, const int* ldb, const double* c, const int* ldc, const double* d, const int* ldd,
             double* gpeak, const double* tol, int* iwork, double* dwork, const int* ldwork,
             std::complex<double>* cwork, const int* lcwork, int* info, long dico_len, long jobe_len,
             long equil_len, long jobd_len);
// Upper bound of the structured singular value (Fan, Tits & Doyle 1991).
void ab13md_(const char* fact, const int* n, const std::complex<double>* z, const int* ldz, const int* m,
             const int* nblock, const int* itype, double* x, double* bound, double* d, double* g, int* iwork,
             double* dwork, const int* ldwork, std::complex<double>* zwork, const int* lzwork, int* info,
             long fact_len);
}

namespace heliadapt::design::margins_internal {

System Series(const System& first, const System& second) {
  HELIADAPT_CHECK(first.outputs() == second.inputs(), "Series: sizes");
  const int n1 = first.states(), n2 = second.states();
  System s;
  s.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  s.A.topLeftCorner(n1, n1) = first.A;
  s.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  s.A.bottomRightCorner(n2, n2) = second.A;
  s.B = Eigen::MatrixXd(n1 + n2, first.inputs());
  s.B.topRows(n1) = first.B;
  s.B.bottomRows(n2) = second.B * first.D;
  s.C = Eigen::MatrixXd(second.outputs(), n1 + n2);
  s.C.leftCols(n1) = second.D * first.C;
  s.C.rightCols(n2) = second.C;
  s.D = second.D * first.D;
  return s;
}

System Negated(System system) {
  system.C = -system.C;
  system.D = -system.D;
  return system;
}

System Select(const System& system, const std::vector<int>& rows, const std::vector<int>& cols) {
  System s;
  s.A = system.A;
  s.B = Eigen::MatrixXd(system.states(), static_cast<Eigen::Index>(cols.size()));
  s.C = Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), system.states());
  s.D = Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t j = 0; j < cols.size(); ++j) s.B.col(static_cast<Eigen::Index>(j)) = system.B.col(cols[j]);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s.C.row(static_cast<Eigen::Index>(i)) = system.C.row(rows[i]);
    for (std::size_t j = 0; j < cols.size(); ++j)
      s.D(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = system.D(rows[i], cols[j]);
  }
  return s;
}

bool Sensitivity(const System& L, System* S) {
  const int m = L.inputs();
  HELIADAPT_CHECK(L.outputs() == m, "Sensitivity: L must be square");
  const Eigen::MatrixXd I_D = Eigen::MatrixXd::Identity(m, m) + L.D;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(I_D);
  if (!lu.isInvertible() || lu.rcond() < 1e-12) return false;
  const Eigen::MatrixXd inverse = lu.inverse();
  // u = e - z, z = C x + D u: u = (I + D)^-1 (e - C x).
  S->A = L.A - L.B * inverse * L.C;
  S->B = L.B * inverse;
  S->C = -inverse * L.C;
  S->D = inverse;
  return true;
}

FrequencyResponse::FrequencyResponse(const System& system) : hessenberg_(system) {
  const int n = system.states(), m = system.inputs(), p = system.outputs();
  g_ = Eigen::MatrixXcd::Zero(p, m);
  hinvb_ = Eigen::MatrixXcd::Zero(std::max(1, n), m);
  dwork_.assign(static_cast<std::size_t>(std::max(1, 2 * n + std::max({n, m, p}) + 64 * std::max(1, n))), 0.0);
  zwork_.assign(static_cast<std::size_t>(std::max(1, n * n + 2 * n)), 0.0);
  iwork_.assign(static_cast<std::size_t>(std::max(1, n)), 0);
  if (n == 0) return;
  // First call: balance, reduce A to Hessenberg form (B and C transformed alike) and return
  // the eigenvalues; the frequency of this call is irrelevant.
  std::vector<double> re(static_cast<std::size_t>(n)), im(static_cast<std::size_t>(n));
  const int lda = n, ldc = std::max(1, p), ldg = std::max(1, p);
  const int ldwork = static_cast<int>(dwork_.size()), lzwork = static_cast<int>(zwork_.size());
  const std::complex<double> freq(0.0, 1.0);
  double rcond = 0.0;
  int info = 0;
  tb05ad_("B", "G", &n, &m, &p, &freq, hessenberg_.A.data(), &lda, hessenberg_.B.data(), &lda,
          hessenberg_.C.data(), &ldc, &rcond, g_.data(), &ldg, re.data(), im.data(), hinvb_.data(), &lda,
          iwork_.data(), dwork_.data(), &ldwork, zwork_.data(), &lzwork, &info, 1, 1);
  HELIADAPT_CHECK(info >= 0, "TB05AD rejected its arguments");
  poles_.resize(n);
  for (int i = 0; i < n; ++i) poles_[i] = {re[static_cast<std::size_t>(i)], im[static_cast<std::size_t>(i)]};
}

Eigen::MatrixXcd FrequencyResponse::At(double w_rad_s) {
  const int n = hessenberg_.states(), m = hessenberg_.inputs(), p = hessenberg_.outputs();
  if (n == 0) return hessenberg_.D.cast<std::complex<double>>();
  const int lda = n, ldc = std::max(1, p), ldg = std::max(1, p);
  const int ldwork = static_cast<int>(dwork_.size()), lzwork = static_cast<int>(zwork_.size());
  const std::complex<double> freq(0.0, w_rad_s);
  double rcond = 0.0, unused = 0.0;
  int info = 0;
  tb05ad_("N", "H", &n, &m, &p, &freq, hessenberg_.A.data(), &lda, hessenberg_.B.data(), &lda,
          hessenberg_.C.data(), &ldc, &rcond, g_.data(), &ldg, &unused, &unused, hinvb_.data(), &lda,
          iwork_.data(), dwork_.data(), &ldwork, zwork_.data(), &lzwork, &info, 1, 1);
  HELIADAPT_CHECK(info >= 0, "TB05AD rejected its arguments");
  if (info == 2 || !g_.allFinite())
    return Eigen::MatrixXcd::Constant(p, m, std::numeric_limits<double>::infinity());
  return g_ + hessenberg_.D.cast<std::complex<double>>();
}

bool LinfNorm(const System& system, double* norm, double* peak_rad_s, std::string* message) {
  const int n = system.states(), m = system.inputs(), p = system.outputs();
  if (n == 0 || m == 0 || p == 0) {
    *norm = p && m ? Eigen::JacobiSVD<Eigen::MatrixXd>(system.D).singularValues()(0) : 0.0;
    *peak_rad_s = std::numeric_limits<double>::infinity();
    return true;
  }
  const int lda = n, ldc = std::max(1, p), ldd = std::max(1, p), lde = 1;
  const int minpm = std::min(p, m), maxpm = std::max(p, m);
  const int ldwork = std::max(1, 15 * n * n + p * p + m * m + (6 * n + 3) * (p + m) + 4 * p * m + n * m + 22 * n +
                                     7 * minpm) * 2;
  const int lcwork = std::max(1, (n + m) * (n + p) + 2 * minpm + maxpm) * 2;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<std::complex<double>> cwork(static_cast<std::size_t>(lcwork));
  std::vector<int> iwork(static_cast<std::size_t>(n));
  double fpeak[2] = {0.0, 1.0}, gpeak[2] = {0.0, 0.0};
  const double tol = 1e-9, e = 0.0;  // relative accuracy of the norm
  int info = 0;
  ab13dd_("C", "I", "S", "D", &n, &m, &p, fpeak, system.A.data(), &lda, &e, &lde, system.B.data(), &lda,
          system.C.data(), &ldc, system.D.data(), &ldd, gpeak, &tol, iwork.data(), dwork.data(), &ldwork,
          cwork.data(), &lcwork, &info, 1, 1, 1, 1);
  HELIADAPT_CHECK(info >= 0, "AB13DD rejected its arguments");
  if (info > 0) {
    *message = "AB13DD failed (info " + std::to_string(info) + ")";
    return false;
  }
  *norm = gpeak[1] > 0.0 ? gpeak[0] : std::numeric_limits<double>::infinity();
  *peak_rad_s = fpeak[1] > 0.0 ? fpeak[0] : std::numeric_limits<double>::infinity();
  return true;
}

double BalancedSigmaBound(const Eigen::MatrixXcd& Z) {
  const int n = static_cast<int>(Z.rows());
  const double plain = Eigen::JacobiSVD<Eigen::MatrixXcd>(Z).singularValues()(0);
  if (n <= 1) return plain;
  // Osborne's iteration: with M = D Z D^-1, M_ki = d_k z_ki / d_i, equal off-diagonal 2-norms of
  // column and row i need d_i^4 = sum_k |z_ki|^2 d_k^2 / sum_k |z_ik|^2 / d_k^2; the sweeps
  // converge to the D minimising ||D Z D^-1||_F. LAPACK's ZGEBAL balances 1-norms in powers of
  // 2 only, which leaves the bound up to a factor sqrt 2 loose.
  const Eigen::MatrixXd magnitude = Z.cwiseAbs2();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < 20; ++sweep) {
    double change = 0.0;
    for (int i = 0; i < n; ++i) {
      double col = 0.0, row = 0.0;
      for (int k = 0; k < n; ++k) {
        if (k == i) continue;
        col += magnitude(k, i) * d[k] * d[k];
        row += magnitude(i, k) / (d[k] * d[k]);
      }
      if (!(col > 0.0) || !(row > 0.0)) continue;
      const double balanced_d = std::pow(col / row, 0.25);
      change = std::max(change, std::abs(std::log(balanced_d / d[i])));
      d[i] = balanced_d;
    }
    if (change < 1e-3) break;
  }
  const Eigen::MatrixXcd balanced = d.asDiagonal() * Z * d.cwiseInverse().asDiagonal();
  if (!balanced.allFinite()) return plain;
  return std::min(plain, Eigen::JacobiSVD<Eigen::MatrixXcd>(balanced).singularValues()(0));
}

bool MuUpperBound(const Eigen::MatrixXcd& Z, double* bound, Eigen::VectorXd* d, std::vector<double>* x,
                  std::string* message) {
  const int n = static_cast<int>(Z.rows());
  d->setOnes(n);
  if (n == 1) {
    *bound = std::abs(Z(0, 0));
    return true;
  }
  const int blocks = n;
  const std::vector<int> nblock(static_cast<std::size_t>(n), 1), itype(static_cast<std::size_t>(n), 2);
  const int ldwork = 2 * n * n * blocks - n * n + 9 * blocks * blocks + n * blocks + 11 * n + 33 * blocks - 11 +
                     std::max(5 * n, 2 * n * 64);
  const int lzwork = 6 * n * n * blocks + 12 * n * n + 6 * blocks + 6 * n - 3 + std::max(3 * n, n * 64);
  std::vector<double> dwork(static_cast<std::size_t>(ldwork)), g(static_cast<std::size_t>(n));
  std::vector<std::complex<double>> zwork(static_cast<std::size_t>(lzwork));
  std::vector<int> iwork(static_cast<std::size_t>(std::max(4 * blocks - 2, n)));
  const bool warm = x->size() == static_cast<std::size_t>(n - 1);
  if (!warm) x->assign(static_cast<std::size_t>(n - 1), 1.0);
  const int ldz = n;
  int info = 0;
  ab13md_(warm ? "F" : "N", &n, Z.data(), &ldz, &blocks, nblock.data(), itype.data(), x->data(), bound, d->data(),
          g.data(), iwork.data(), dwork.data(), &ldwork, zwork.data(), &lzwork, &info, 1);
  HELIADAPT_CHECK(info >= 0, "AB13MD rejected its arguments");
  if (info > 0 || !std::isfinite(*bound) || !d->allFinite() || !(d->minCoeff() > 0.0)) {
    *message = "AB13MD failed (info " + std::to_string(info) + ")";
    x->clear();
    return false;
  }
  // The certificate, recomputed: any positive diagonal D bounds mu by sigma_max(D Z D^-1), and
  // so does D = I; the smallest of these is the bound (AB13MD's own figure is not trusted, an
  // iteration that stopped early from a poor warm start can report more than sigma_max(Z)).
  const Eigen::MatrixXcd M = d->asDiagonal() * Z * d->cwiseInverse().asDiagonal();
  const double scaled = Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues()(0);
  const double plain = Eigen::JacobiSVD<Eigen::MatrixXcd>(Z).singularValues()(0);
  *bound = std::min(scaled, plain);
  if (plain < scaled) d->setOnes();
  return true;
}

namespace {

double SpectralRadiusWithPhases(const Eigen::MatrixXcd& Z, const std::vector<double>& phases) {
  Eigen::MatrixXcd QZ = Z;
  for (std::size_t i = 0; i < phases.size(); ++i)
    QZ.row(static_cast<Eigen::Index>(i + 1)) *= std::polar(1.0, phases[i]);
  return QZ.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

double MuLowerBound(const Eigen::MatrixXcd& Z, const Eigen::VectorXd& d, int starts) {
  const int n = static_cast<int>(Z.rows());
  if (n == 1) return std::abs(Z(0, 0));
  // Seed: for M = D Z D^-1 with M v = sigma u, Q = diag(v_i / u_i normalised) gives
  // Q Z (D^-1 v) = sigma (D^-1 v) when |u_i| = |v_i| (a tight bound), so rho(Q Z) = sigma.
  const Eigen::MatrixXcd M = d.asDiagonal() * Z * d.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXcd u = svd.matrixU().col(0), v = svd.matrixV().col(0);
  std::vector<double> seed(static_cast<std::size_t>(n - 1));
  const double phase0 = std::arg(v[0]) - std::arg(u[0]);
  for (int i = 1; i < n; ++i) seed[static_cast<std::size_t>(i - 1)] = std::arg(v[i]) - std::arg(u[i]) - phase0;
  double best = std::max(SpectralRadiusWithPhases(Z, seed), SpectralRadiusWithPhases(Z, std::vector<double>(n - 1)));
  for (int start = 0; start < std::max(1, starts); ++start) {
    std::vector<double> phases = seed;
    // Deterministic spread of the other starting points over the torus.
    for (int i = 0; i < n - 1 && start > 0; ++i)
      phases[static_cast<std::size_t>(i)] += 2.0 * M_PI * std::fmod(0.6180339887 * (start * (n - 1) + i + 1), 1.0);
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n - 1));
    auto objective = [](unsigned, const double* x, double*, void* data) {
      const auto* z = static_cast<const Eigen::MatrixXcd*>(data);
      return SpectralRadiusWithPhases(*z, std::vector<double>(x, x + z->rows() - 1));
    };
    opt.set_max_objective(+objective, const_cast<Eigen::MatrixXcd*>(&Z));
    std::vector<double> lower(phases), upper(phases);
    for (auto& value : lower) value -= 2.0 * M_PI;
    for (auto& value : upper) value += 2.0 * M_PI;
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_initial_step(0.3);
    opt.set_xtol_abs(1e-9);
    opt.set_maxeval(100 * n);
    double value = 0.0;
    try {
      opt.optimize(phases, value);
    } catch (const std::exception&) {
      value = SpectralRadiusWithPhases(Z, phases);  // NLopt's roundoff stops keep the point reached
    }
    best = std::max(best, value);
  }
  return best;
}

double RefineRoot(const std::function<double(double)>& f, double a, double fa, double b, double fb, double tol) {
  HELIADAPT_CHECK(fa * fb <= 0.0, "RefineRoot needs a sign change");
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  int side = 0;
  for (int iteration = 0; iteration < 200 && std::abs(b - a) > tol; ++iteration) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    const double fc = f(c);
    if (fc == 0.0) return c;
    if (fc * fb < 0.0) {
      a = b, fa = fb;
      b = c, fb = fc;
      side = 0;
    } else {
      b = c, fb = fc;
      if (side == 1) fa *= 0.5;  // Illinois: halve the retained end's value after two repeats
      side = 1;
    }
  }
  return std::abs(fa) < std::abs(fb) ? a : b;
}

Eigen::VectorXcd Zeros(const System& system) {
  return mfd::TransmissionZeros(system.A, system.B, system.C, system.D).zeros;
}

}  // namespace heliadapt::design::margins_internal
