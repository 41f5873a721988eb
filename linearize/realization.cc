#include "linearize/realization.h"

#include <algorithm>
#include <complex>
#include <cstddef>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "core/error.h"

// SLICOT (Fortran 77, no C header in Debian's libslicot-dev): arguments by reference,
// column-major arrays, one hidden length argument per CHARACTER argument at the end (gfortran).
extern "C" {
void tb01pd_(const char* job, const char* equil, const int* n, const int* m, const int* p, double* a,
             const int* lda, double* b, const int* ldb, double* c, const int* ldc, int* nr, const double* tol,
             int* iwork, double* dwork, const int* ldwork, int* info, std::size_t job_len, std::size_t equil_len);
void tb01id_(const char* job, const int* n, const int* m, const int* p, double* maxred, double* a, const int* lda,
             double* b, const int* ldb, double* c, const int* ldc, double* scale, int* info, std::size_t job_len);
// LAPACK (linked with SLICOT): singular values of a complex matrix.
void zgesvd_(const char* jobu, const char* jobvt, const int* m, const int* n, std::complex<double>* a, const int* lda,
             double* s, std::complex<double>* u, const int* ldu, std::complex<double>* vt, const int* ldvt,
             std::complex<double>* work, const int* lwork, double* rwork, int* info, std::size_t jobu_len,
             std::size_t jobvt_len);
}

namespace heliadapt::linearize {

ReducedRealization ReduceRealization(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& C, RealizationPart part, double tol,
                                     bool balance) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  const int p = static_cast<int>(C.rows());
  HELIADAPT_CHECK(A.cols() == n && B.rows() == n && C.cols() == n, "inconsistent (A, B, C) sizes");
  const int maxmp = std::max(m, p);
  const int lda = std::max(1, n), ldb = std::max(1, n), ldc = std::max({1, m, p});
  // B and C need max(m, p) columns / rows of room (TB01PD workspace for the dual step).
  Eigen::MatrixXd a = A;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(ldb, std::max(1, maxmp));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(ldc, std::max(1, n));
  if (n > 0) {
    b.topLeftCorner(n, m) = B;
    c.topLeftCorner(p, n) = C;
  }
  if (n == 0) a.resize(1, 1);
  const char job = part == RealizationPart::kControllable ? 'C' : part == RealizationPart::kObservable ? 'O' : 'M';
  const char equil = balance ? 'S' : 'N';
  int nr = 0, info = 0;
  const int ldwork = std::max(1, n + std::max({n, 3 * m, 3 * p})) * 4;
  std::vector<int> iwork(n + maxmp + 1);
  std::vector<double> dwork(ldwork);
  tb01pd_(&job, &equil, &n, &m, &p, a.data(), &lda, b.data(), &ldb, c.data(), &ldc, &nr, &tol, iwork.data(),
          dwork.data(), &ldwork, &info, 1, 1);
  HELIADAPT_CHECK(info == 0, "TB01PD rejected argument " + std::to_string(-info));
  ReducedRealization result;
  result.order = nr;
  result.A = a.topLeftCorner(nr, nr);
  result.B = b.topLeftCorner(nr, m);
  result.C = c.topLeftCorner(p, nr);
  return result;
}

Eigen::VectorXd BalanceTriplet(Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& C) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  const int p = static_cast<int>(C.rows());
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  if (n == 0) return scale;
  const int lda = n, ldb = n, ldc = std::max(1, p);
  Eigen::MatrixXd b = B.cols() > 0 ? B : Eigen::MatrixXd::Zero(n, 1);
  Eigen::MatrixXd c = C.rows() > 0 ? C : Eigen::MatrixXd::Zero(1, n);
  double maxred = 0.0;  // SLICOT's default bound on the norm reduction (10)
  int info = 0;
  const char job = 'A';
  tb01id_(&job, &n, &m, &p, &maxred, A.data(), &lda, b.data(), &ldb, c.data(), &ldc, scale.data(), &info, 1);
  HELIADAPT_CHECK(info == 0, "TB01ID rejected argument " + std::to_string(-info));
  if (B.cols() > 0) B = b;
  if (C.rows() > 0) C = c;
  return scale;
}

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& A) {
  std::vector<std::complex<double>> values;
  if (A.rows() == 0) return values;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, false);
  for (long i = 0; i < A.rows(); ++i) values.push_back(solver.eigenvalues()[i]);
  std::sort(values.begin(), values.end(), [](const auto& l, const auto& r) {
    return l.real() != r.real() ? l.real() < r.real() : l.imag() < r.imag();
  });
  return values;
}

nlohmann::json ComplexListToJson(const std::vector<std::complex<double>>& values) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& v : values) list.push_back({v.real(), v.imag()});
  return list;
}

namespace {

// The smallest of min(rows, cols) singular values, by LAPACK's zgesvd (values only). Eigen's
// complex JacobiSVD did the same job at 80 % of Linearize()'s time on the hover model (28 PBH
// matrices of 14 x 19); the bidiagonal QR of LAPACK is accurate to eps times the largest
// singular value, which is the scale the margins are measured against.
double SmallestSingularValue(const Eigen::MatrixXcd& matrix) {
  Eigen::MatrixXcd a = matrix;  // zgesvd overwrites its argument
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(a.cols());
  const int k = std::min(m, n);
  if (k == 0) return 0.0;
  Eigen::VectorXd s(k), rwork(5 * k);
  std::complex<double> dummy(0.0, 0.0);
  const int one = 1, lda = std::max(1, m);
  int info = 0, lwork = -1;
  std::complex<double> query;
  zgesvd_("N", "N", &m, &n, a.data(), &lda, s.data(), &dummy, &one, &dummy, &one, &query, &lwork, rwork.data(), &info,
          1, 1);
  lwork = std::max(1, static_cast<int>(query.real()));
  Eigen::VectorXcd work(lwork);
  zgesvd_("N", "N", &m, &n, a.data(), &lda, s.data(), &dummy, &one, &dummy, &one, work.data(), &lwork, rwork.data(),
          &info, 1, 1);
  HELIADAPT_CHECK(info >= 0, "ZGESVD rejected argument " + std::to_string(-info));
  if (info > 0) return Eigen::JacobiSVD<Eigen::MatrixXcd>(matrix).singularValues()[k - 1];  // no convergence
  return s[k - 1];
}

}  // namespace

ModeMargins ComputeModeMargins(const Eigen::MatrixXd& A_in, const Eigen::MatrixXd& B_in, const Eigen::MatrixXd& C_in) {
  Eigen::MatrixXd A = A_in, B = B_in, C = C_in;
  BalanceTriplet(A, B, C);
  const long n = A.rows();
  ModeMargins margins;
  if (n == 0) return margins;
  margins.eigenvalues = SortedEigenvalues(A);
  Eigen::MatrixXd AB(n, n + B.cols());
  AB << A, B;
  Eigen::MatrixXd AC(n + C.rows(), n);
  AC << A, C;
  const double norm_ab = std::max(1e-300, Eigen::JacobiSVD<Eigen::MatrixXd>(AB).singularValues()[0]);
  const double norm_ac = std::max(1e-300, Eigen::JacobiSVD<Eigen::MatrixXd>(AC).singularValues()[0]);
  margins.min_controllability = margins.min_observability = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < margins.eigenvalues.size(); ++k) {
    const std::complex<double> lambda = margins.eigenvalues[k];
    Eigen::MatrixXcd shifted = -A.cast<std::complex<double>>();
    shifted.diagonal().array() += lambda;
    Eigen::MatrixXcd pc(n, n + B.cols());
    pc << shifted, B.cast<std::complex<double>>();
    Eigen::MatrixXcd po(n + C.rows(), n);
    po << shifted, C.cast<std::complex<double>>();
    // sigma_min of a wide matrix: the n-th singular value.
    const double sc = SmallestSingularValue(pc);
    const double so = SmallestSingularValue(po);
    margins.controllability.push_back(sc / norm_ab);
    margins.observability.push_back(so / norm_ac);
    if (sc / norm_ab < margins.min_controllability) {
      margins.min_controllability = sc / norm_ab;
      margins.least_controllable = static_cast<int>(k);
    }
    if (so / norm_ac < margins.min_observability) {
      margins.min_observability = so / norm_ac;
      margins.least_observable = static_cast<int>(k);
    }
  }
  return margins;
}

RealizationCheck CheckRealization(const LinearModel& model, double tol, bool balance) {
  RealizationCheck check;
  check.n = model.num_states();
  check.tol = tol;
  check.balanced = balance;
  check.controllable_order =
      ReduceRealization(model.A, model.B, model.C, RealizationPart::kControllable, tol, balance).order;
  check.observable_order = ReduceRealization(model.A, model.B, model.C, RealizationPart::kObservable, tol, balance).order;
  check.minimal_order = ReduceRealization(model.A, model.B, model.C, RealizationPart::kMinimal, tol, balance).order;
  check.controllable_order_unbalanced =
      ReduceRealization(model.A, model.B, model.C, RealizationPart::kControllable, tol, false).order;
  check.observable_order_unbalanced =
      ReduceRealization(model.A, model.B, model.C, RealizationPart::kObservable, tol, false).order;
  if (check.n > 0) check.margins = ComputeModeMargins(model.A, model.B, model.C);
  return check;
}

nlohmann::json RealizationCheck::ToJson() const {
  nlohmann::json j = {{"n", n},
                      {"tol", tol},
                      {"tol_meaning", tol > 0 ? "TB01PD TOL (lower bound on reciprocal condition numbers)"
                                              : "TB01PD default tolerance (n^2 eps based)"},
                      {"balanced", balanced},
                      {"controllable_order", controllable_order},
                      {"observable_order", observable_order},
                      {"minimal_order", minimal_order},
                      {"controllable_order_unbalanced", controllable_order_unbalanced},
                      {"observable_order_unbalanced", observable_order_unbalanced}};
  if (n > 0) {
    j["pbh_min_controllability_margin"] = margins.min_controllability;
    j["pbh_min_observability_margin"] = margins.min_observability;
    j["least_controllable_mode"] = ComplexListToJson({margins.eigenvalues[margins.least_controllable]})[0];
    j["least_observable_mode"] = ComplexListToJson({margins.eigenvalues[margins.least_observable]})[0];
    nlohmann::json modes = nlohmann::json::array();
    for (std::size_t k = 0; k < margins.eigenvalues.size(); ++k) {
      modes.push_back({{"eigenvalue", {margins.eigenvalues[k].real(), margins.eigenvalues[k].imag()}},
                       {"controllability_margin", margins.controllability[k]},
                       {"observability_margin", margins.observability[k]}});
    }
    j["modes"] = modes;
  }
  return j;
}

LinearModel MinimalRealization(const LinearModel& model, double tol, bool balance) {
  const ReducedRealization minimal =
      ReduceRealization(model.A, model.B, model.C, RealizationPart::kMinimal, tol, balance);
  LinearModel result;
  result.A = minimal.A;
  result.B = minimal.B;
  result.C = minimal.C;
  result.D = model.D;
  std::vector<SignalInfo> states;
  for (int i = 0; i < minimal.order; ++i) {
    states.push_back({"xm" + std::to_string(i + 1), "mixed", "state of the minimal realization (TB01PD coordinates)"});
  }
  result.states = SignalLayout(std::move(states));
  result.inputs = model.inputs;
  result.outputs = model.outputs;
  result.u0 = model.u0;
  return result;
}

}  // namespace heliadapt::linearize
