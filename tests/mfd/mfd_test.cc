// Known-solution tests of the right coprime MFD and the compensators (hand-derived examples,
// random systems checked against their state-space frequency response).
#include "mfd/mfd.h"

#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "tests/support/matrix_compare.h"

namespace heliadapt::mfd {
namespace {

struct System {
  Eigen::MatrixXd A, B, C, D;
};

// A well-scaled random system: Gaussian entries, A / sqrt(n) (spectral radius about 1).
System RandomSystem(int n, int m, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  auto random = [&](int r, int c) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&]() { return normal(rng); }));
  };
  return {random(n, n) / std::sqrt(double(n)), random(n, m), random(p, n), Eigen::MatrixXd::Zero(p, m)};
}

linearize::LinearModel ToModel(const System& s) {
  linearize::LinearModel model;
  model.A = s.A;
  model.B = s.B;
  model.C = s.C;
  model.D = s.D;
  std::vector<SignalInfo> inputs;
  for (int j = 0; j < s.B.cols(); ++j) inputs.push_back({"u" + std::to_string(j + 1), "1", ""});
  model.inputs = SignalLayout(inputs);
  return model;
}

// W = [1/(s+1) 1/(s+2); 1/(s+3) 1/(s+4)] (a minimal realisation of order 4).
System TextbookPlant() {
  System s;
  s.A = Eigen::Vector4d(-1, -2, -3, -4).asDiagonal();
  s.B = Eigen::MatrixXd(4, 2);
  s.B << 1, 0, 0, 1, 1, 0, 0, 1;
  s.C = Eigen::MatrixXd(2, 4);
  s.C << 1, 1, 0, 0, 0, 0, 1, 1;
  s.D = Eigen::MatrixXd::Zero(2, 2);
  return s;
}

TEST(MfdTest, TextbookPlantInteractorAndGain) {
  const System s = TextbookPlant();
  const MfdAnalysis analysis = AnalyzeLinearModel(ToModel(s), Eigen::MatrixXd(), MfdOptions{});
  EXPECT_EQ(analysis.mfd.controllability_indices, (std::vector<int>{2, 2}));
  EXPECT_EQ(analysis.mfd.observability_index, 2);
  EXPECT_LE(analysis.summary.checks.reconstruction_residual, 1e-12);
  EXPECT_LE(analysis.summary.checks.det_Rp_vs_charpoly_rel_err, 1e-10);
  EXPECT_TRUE(analysis.summary.checks.coprime);
  EXPECT_EQ(analysis.relative_degrees.column, (std::vector<int>{1, 1}));
  EXPECT_EQ(analysis.relative_degrees.row, (std::vector<int>{1, 1}));

  // Hand computation (Wolovich-Falb): row 1: s W_1 -> [1 1]. Row 2: s W_2 -> [1 1] = k_1, so
  // xi_2 = s (s e_2 - xi_1) = [-s^2, s^2]; s^2 (W_2 - W_1) -> [-2 -2] = -2 k_1, so
  // xi_2 = s (xi_2 + 2 xi_1) = [-s^3 + 2 s^2, s^3], whose gain is [6 8].
  const Interactor& xi = analysis.interactor;
  ASSERT_TRUE(xi.exists);
  Eigen::Matrix2d Kp;
  Kp << 1, 1, 6, 8;
  EXPECT_MATRIX_NEAR(xi.Kp, Kp, 1e-12, 1e-12);
  EXPECT_NEAR(xi.det_Kp, 2.0, 1e-11);
  EXPECT_EQ(xi.degrees, (std::vector<int>{1, 3}));
  EXPECT_FALSE(xi.diagonal);
  ASSERT_EQ(xi.xi.degree(), 3);
  Eigen::Matrix2d xi1, xi2, xi3;
  xi1 << 1, 0, 0, 0;
  xi2 << 0, 0, 2, 0;
  xi3 << 0, 0, -1, 1;
  EXPECT_MATRIX_NEAR(xi.xi.coefficient(0), Eigen::Matrix2d::Zero(), 1e-12, 0.0);
  EXPECT_MATRIX_NEAR(xi.xi.coefficient(1), xi1, 1e-12, 0.0);
  EXPECT_MATRIX_NEAR(xi.xi.coefficient(2), xi2, 1e-12, 0.0);
  EXPECT_MATRIX_NEAR(xi.xi.coefficient(3), xi3, 1e-12, 0.0);

  // Both columns have relative degree 1: W_c = I and K_p-bar = C B = [1 1; 1 1] is singular.
  EXPECT_EQ(analysis.precompensator.k, (std::vector<int>{0, 0}));
  Eigen::Matrix2d ones = Eigen::Matrix2d::Ones();
  EXPECT_MATRIX_NEAR(analysis.precompensator.Kp_bar, ones, 1e-12, 0.0);
  EXPECT_TRUE(analysis.precompensator.singular);
  EXPECT_FALSE(analysis.summary.ok());
  EXPECT_EQ(analysis.summary.termination, MfdTermination::kSingularKpBar);
  // det W = 2 / ((s+1)(s+2)(s+3)(s+4)): no finite transmission zeros.
  EXPECT_EQ(analysis.transmission_zeros.zeros.size(), 0);
}

// Worst checks of one construction over random systems n <= 20, m = 1..5, p in {1, m, 5},
// three seeds each, with the structural properties every construction must have.
struct RandomSweep {
  double worst_residual = 0.0, worst_det = 0.0;
  double worst_single_input_residual = 0.0, worst_single_input_det = 0.0;  // m = 1, n >= 10
  int systems = 0;
};

RandomSweep SweepRandomSystems(MfdConstruction construction) {
  RandomSweep sweep;
  MfdOptions options;
  options.construction = construction;
  unsigned seed = 1;
  for (int n : {1, 3, 6, 10, 14, 15, 20}) {
    for (int m : {1, 2, 3, 4, 5}) {
      for (int p : {1, m, 5}) {
        for (int repeat = 0; repeat < 3; ++repeat) {
          if (m > n) continue;
          const System s = RandomSystem(n, m, p, seed++);
          MfdSummary summary;
          const RightCoprimeMfd mfd = ComputeRightCoprimeMfd(s.A, s.B, s.C, s.D, options, &summary);
          const MfdChecks checks = CheckMfd(mfd, s.A, s.B, s.C, s.D, options);
          SCOPED_TRACE("n = " + std::to_string(n) + ", m = " + std::to_string(m) + ", p = " + std::to_string(p) +
                       ", seed " + std::to_string(seed - 1));
          ++sweep.systems;
          int sum = 0;
          for (int mu : mfd.controllability_indices) sum += mu;
          EXPECT_EQ(sum, n);
          EXPECT_EQ(mfd.Rp.ColumnDegrees(), mfd.controllability_indices);
          // Gamma_c is unit upper triangular, so det R_p is monic.
          const Eigen::MatrixXd gamma = mfd.Rp.HighestColumnDegreeCoefficient();
          EXPECT_MATRIX_NEAR(gamma.diagonal(), Eigen::VectorXd::Ones(m), 1e-13, 0.0);
          EXPECT_MATRIX_NEAR(Eigen::MatrixXd(gamma.triangularView<Eigen::StrictlyLower>()),
                             Eigen::MatrixXd::Zero(m, m), 1e-10, 0.0);
          const std::vector<int> z_degrees = mfd.Zp.ColumnDegrees();
          for (int j = 0; j < m; ++j) EXPECT_LT(z_degrees[j], mfd.controllability_indices[j]);
          // A random system is minimal with probability one: coprime and observable.
          EXPECT_TRUE(checks.coprime) << checks.coprimeness_margin;
          EXPECT_EQ(mfd.observable_rank, n);
          if (m == 1 && n >= 10) {
            sweep.worst_single_input_residual =
                std::max(sweep.worst_single_input_residual, checks.reconstruction_residual);
            sweep.worst_single_input_det =
                std::max(sweep.worst_single_input_det, checks.det_Rp_vs_charpoly_rel_err);
          } else {
            sweep.worst_residual = std::max(sweep.worst_residual, checks.reconstruction_residual);
            sweep.worst_det = std::max(sweep.worst_det, checks.det_Rp_vs_charpoly_rel_err);
          }
        }
      }
    }
  }
  return sweep;
}

void PrintSweep(const char* construction, const RandomSweep& sweep) {
  std::printf("%s, %d random systems n <= 20, m <= 5: worst residual %.3g (m = 1, n >= 10: %.3g), worst det rel err "
              "%.3g (m = 1, n >= 10: %.3g)\n",
              construction, sweep.systems, sweep.worst_residual, sweep.worst_single_input_residual, sweep.worst_det,
              sweep.worst_single_input_det);
}

TEST(MfdTest, RandomSystemsReconstructToRoundOff) {
  // The default (orthogonal) construction meets issue 5's targets (1e-12, 1e-10) everywhere,
  // single input included (measured worst over 261 systems: residual 1.0e-13, det 7.3e-13).
  const RandomSweep sweep = SweepRandomSystems(MfdConstruction::kOrthogonal);
  PrintSweep("orthogonal", sweep);
  EXPECT_LE(std::max(sweep.worst_residual, sweep.worst_single_input_residual), 5e-13);
  EXPECT_LE(std::max(sweep.worst_det, sweep.worst_single_input_det), 5e-12);
}

TEST(MfdTest, StructureTheoremConstructionIsKeptAsAnOption) {
  // The structure-theorem construction: a single chain of length n >= 10 is a Krylov
  // (companion-form) basis whose condition grows geometrically with n, so it is held to a
  // looser bound there (measured up to 3.9e-9 at n = 20); elsewhere its residual meets the
  // target (3.5e-13) but its det R_p does not always (9.2e-10).
  const RandomSweep sweep = SweepRandomSystems(MfdConstruction::kStructureTheorem);
  PrintSweep("structure theorem", sweep);
  EXPECT_LE(sweep.worst_residual, 2e-12);
  EXPECT_LE(sweep.worst_det, 5e-9);
  EXPECT_LE(sweep.worst_single_input_residual, 2e-8);
  EXPECT_LE(sweep.worst_single_input_det, 2e-8);
}

TEST(MfdTest, OrthogonalConstructionSolvesTheKernelEquationCoefficientwise) {
  // With C = I the numerator is X(s) itself: (sI - A) X(s) = B R_p(s) holds power by power,
  // X_(k-1) - A X_k - B R_k = 0 (checked in the balanced coordinates, balance = false).
  for (const auto& [n, m] : std::vector<std::pair<int, int>>{{7, 3}, {20, 1}, {20, 5}, {12, 4}}) {
    SCOPED_TRACE("n = " + std::to_string(n) + ", m = " + std::to_string(m));
    const System s = RandomSystem(n, m, 1, 500 + n + m);
    MfdOptions options;
    options.balance = false;
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    const RightCoprimeMfd mfd = ComputeRightCoprimeMfd(s.A, s.B, I, Eigen::MatrixXd::Zero(n, m), options);
    ASSERT_EQ(mfd.construction, MfdConstruction::kOrthogonal);
    const int K = mfd.Rp.degree();
    double scale = 0.0;
    for (int k = 0; k <= K; ++k) scale = std::max({scale, mfd.Rp.coefficient(k).norm(), mfd.Zp.coefficient(k).norm()});
    for (int k = 0; k <= K + 1; ++k) {
      const Eigen::MatrixXd previous = k > 0 ? mfd.Zp.coefficient(k - 1) : Eigen::MatrixXd::Zero(n, m);
      const Eigen::MatrixXd residual = previous - s.A * mfd.Zp.coefficient(k) - s.B * mfd.Rp.coefficient(k);
      EXPECT_LE(residual.norm(), 1e-13 * scale) << "power " << k;
    }
    // The basis: orthonormal, A Q = Q H (controllable: Q square), B = Q_m B1 with B1 upper
    // triangular, and every subdiagonal pivot a relative distance in (0, 1].
    const OrthogonalBasisData& ob = mfd.orthogonal;
    EXPECT_MATRIX_NEAR(ob.Q.transpose() * ob.Q, Eigen::MatrixXd::Identity(n, n), 1e-14, 0.0);
    EXPECT_MATRIX_NEAR(s.A * ob.Q, ob.Q * ob.H, 1e-13, 0.0);
    EXPECT_MATRIX_NEAR(ob.Q.leftCols(m) * ob.B1, s.B, 1e-13, 0.0);
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(ob.B1.triangularView<Eigen::StrictlyLower>()), Eigen::MatrixXd::Zero(m, m), 0.0,
                       0.0);
    EXPECT_GT(ob.min_relative_pivot, 0.0);
    EXPECT_LE(ob.min_relative_pivot, 1.0);
    // Single input: H is upper Hessenberg (entries below the subdiagonal at round-off).
    if (m == 1) {
      for (int i = 2; i < n; ++i)
        for (int j = 0; j < i - 1; ++j) EXPECT_LE(std::abs(ob.H(i, j)), 1e-14) << i << ", " << j;
    }
  }
}

TEST(MfdTest, BothConstructionsGiveTheSameTransferFunction) {
  const System s = RandomSystem(9, 3, 2, 77);
  MfdOptions structure;
  structure.construction = MfdConstruction::kStructureTheorem;
  const RightCoprimeMfd a = ComputeRightCoprimeMfd(s.A, s.B, s.C, s.D);
  const RightCoprimeMfd b = ComputeRightCoprimeMfd(s.A, s.B, s.C, s.D, structure);
  EXPECT_EQ(a.controllability_indices, b.controllability_indices);
  EXPECT_EQ(b.construction, MfdConstruction::kStructureTheorem);
  EXPECT_EQ(a.structure.T.size(), 0);  // the structure-theorem pieces only with that option
  for (const double omega : {0.1, 1.0, 10.0}) {
    const std::complex<double> s0(0.2, omega);
    const Eigen::MatrixXcd wa = a.Zp.Evaluate(s0) * a.Rp.Evaluate(s0).partialPivLu().inverse();
    const Eigen::MatrixXcd wb = b.Zp.Evaluate(s0) * b.Rp.Evaluate(s0).partialPivLu().inverse();
    EXPECT_LT((wa - wb).norm(), 1e-12 * wb.norm());
    const std::complex<double> da = a.Rp.Evaluate(s0).partialPivLu().determinant();
    const std::complex<double> db = b.Rp.Evaluate(s0).partialPivLu().determinant();
    EXPECT_LT(std::abs(da - db), 1e-12 * std::abs(db));
  }
}

TEST(MfdTest, StructureTheoremMatricesSatisfyTheirDefinitions) {
  const System s = RandomSystem(7, 3, 2, 42);
  MfdOptions options;
  options.balance = false;  // so that T is in the given coordinates
  options.construction = MfdConstruction::kStructureTheorem;
  const RightCoprimeMfd mfd = ComputeRightCoprimeMfd(s.A, s.B, s.C, s.D, options);
  const StructureTheoremData& st = mfd.structure;
  EXPECT_EQ(mfd.controllability_indices, (std::vector<int>{3, 2, 2}));  // generic indices for n = 7, m = 3
  EXPECT_MATRIX_NEAR(st.T * st.Ac, s.A * st.T, 1e-12, 0.0);
  EXPECT_MATRIX_NEAR(st.T * st.Bc, s.B, 1e-12, 0.0);
  // B_c has a unit vector at the start of each chain.
  Eigen::MatrixXd Bc = Eigen::MatrixXd::Zero(7, 3);
  Bc(0, 0) = Bc(3, 1) = Bc(5, 2) = 1.0;
  EXPECT_MATRIX_NEAR(st.Bc, Bc, 1e-12, 0.0);
  // Structure theorem: B R_p(s) = (sI - A) X(s) with X(s) = T S(s); equivalently
  // A^mu_j b_j = sum of the chain vectors with the coefficients -R_k(i, j).
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd v = s.B.col(j);
    for (int k = 0; k < mfd.controllability_indices[j]; ++k) v = s.A * v;
    Eigen::VectorXd combination = Eigen::VectorXd::Zero(7);
    for (int i = 0; i < 3; ++i) {
      Eigen::VectorXd chain = s.B.col(i);
      for (int k = 0; k < mfd.controllability_indices[i]; ++k) {
        combination -= mfd.Rp.coefficient(k)(i, j) * chain;
        chain = s.A * chain;
      }
    }
    EXPECT_MATRIX_NEAR(combination, v, 1e-11, 1e-11);
  }
}

TEST(MfdTest, BalancingRescuesBadlyScaledStates) {
  // x = D x_b with D over 16 decades: without balancing the Krylov vectors lose the small
  // states; TB01ID restores the indices and the accuracy.
  const System s = RandomSystem(10, 3, 3, 7);
  Eigen::VectorXd d(10);
  for (int i = 0; i < 10; ++i) d[i] = std::pow(10.0, -8.0 + 16.0 * i / 9.0);
  System scaled{d.cwiseInverse().asDiagonal() * s.A * d.asDiagonal(), d.cwiseInverse().asDiagonal() * s.B,
                s.C * d.asDiagonal(), s.D};
  const RightCoprimeMfd reference = ComputeRightCoprimeMfd(s.A, s.B, s.C, s.D);
  const RightCoprimeMfd balanced = ComputeRightCoprimeMfd(scaled.A, scaled.B, scaled.C, scaled.D);
  EXPECT_EQ(balanced.controllability_indices, reference.controllability_indices);
  const MfdChecks checks = CheckMfd(balanced, scaled.A, scaled.B, scaled.C, scaled.D);
  EXPECT_LE(checks.reconstruction_residual, 1e-12);
  MfdOptions no_balance;
  no_balance.balance = false;
  MfdSummary summary;
  const RightCoprimeMfd raw = ComputeRightCoprimeMfd(scaled.A, scaled.B, scaled.C, scaled.D, no_balance, &summary);
  const MfdChecks raw_checks = CheckMfd(raw, scaled.A, scaled.B, scaled.C, scaled.D);
  std::printf("badly scaled n = 10: residual %.3g balanced, %.3g unbalanced (indices %s)\n",
              checks.reconstruction_residual, raw_checks.reconstruction_residual,
              raw.controllability_indices == reference.controllability_indices ? "right" : "WRONG");
  EXPECT_TRUE(raw.controllability_indices != reference.controllability_indices ||
              raw_checks.reconstruction_residual > 100 * checks.reconstruction_residual ||
              !summary.ok());
}

TEST(MfdTest, UncontrollableAndUnobservableAreReported) {
  System s = RandomSystem(5, 2, 2, 11);
  // Make state 5 unreachable: decouple it from the others and from B.
  s.A.row(4).setZero();
  s.A(4, 4) = -0.5;
  s.B.row(4).setZero();
  MfdSummary summary;
  const RightCoprimeMfd mfd = ComputeRightCoprimeMfd(s.A, s.B, s.C, s.D, MfdOptions{}, &summary);
  EXPECT_EQ(mfd.controllable_rank, 4);
  EXPECT_EQ(summary.termination, MfdTermination::kNotControllable);
  const MfdChecks checks = CheckMfd(mfd, s.A, s.B, s.C, s.D);
  EXPECT_LE(checks.reconstruction_residual, 1e-12);  // still W = Z R^-1 (controllable part)

  System t = RandomSystem(5, 2, 2, 12);
  t.A.col(4).setZero();
  t.A(4, 4) = -0.5;
  t.C.col(4).setZero();
  const MfdAnalysis analysis = AnalyzeLinearModel(ToModel(t), Eigen::MatrixXd(), MfdOptions{});
  EXPECT_FALSE(analysis.summary.checks.coprime);
  EXPECT_LT(analysis.summary.checks.coprimeness_margin, 1e-10);
  EXPECT_NE(std::find(analysis.summary.failures.begin(), analysis.summary.failures.end(),
                      MfdTermination::kNotCoprime),
            analysis.summary.failures.end());
  EXPECT_NE(analysis.summary.BriefReport().find("not_coprime"), std::string::npos);
}

TEST(MfdTest, TransmissionZerosOfKnownSystems) {
  // W = (s + 2) / ((s + 1)(s + 3)) in controllable canonical form: zero at -2.
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D = Eigen::MatrixXd::Zero(1, 1);
  A << 0, 1, -3, -4;
  B << 0, 1;
  C << 2, 1;
  ZeroSet zeros = TransmissionZeros(A, B, C, D);
  ASSERT_EQ(zeros.zeros.size(), 1);
  EXPECT_NEAR(zeros.zeros[0].real(), -2.0, 1e-12);
  EXPECT_NEAR(zeros.zeros[0].imag(), 0.0, 1e-12);
  EXPECT_EQ(zeros.num_infinite_zeros, 1);
  // (s - 1) / ((s + 1)(s + 3)): non-minimum phase, reported by name.
  C << -1, 1;
  linearize::LinearModel model = ToModel({A, B, C, D});
  const MfdAnalysis analysis = AnalyzeLinearModel(model, Eigen::MatrixXd(), MfdOptions{});
  EXPECT_NEAR(analysis.transmission_zeros.max_real_part, 1.0, 1e-12);
  EXPECT_EQ(analysis.summary.termination, MfdTermination::kNonMinimumPhase);
  EXPECT_STREQ(TerminationName(analysis.summary.termination), "non_minimum_phase");
}

TEST(MfdTest, TransmissionZerosAreRootsOfDetZp) {
  // For a coprime right MFD of a square plant the transmission zeros are the roots of det Z_p.
  for (unsigned seed : {21u, 22u, 23u}) {
    const System s = RandomSystem(6, 2, 2, seed);
    const RightCoprimeMfd mfd = ComputeRightCoprimeMfd(s.A, s.B, s.C, s.D);
    const Eigen::VectorXcd from_det = mfd.Zp.Determinant().Trimmed(1e-12).Roots();
    const ZeroSet zeros = TransmissionZeros(s.A, s.B, s.C, s.D);
    ASSERT_EQ(from_det.size(), zeros.zeros.size());
    for (Eigen::Index i = 0; i < zeros.zeros.size(); ++i) {
      double best = 1e9;
      for (Eigen::Index j = 0; j < from_det.size(); ++j) best = std::min(best, std::abs(from_det[j] - zeros.zeros[i]));
      EXPECT_LT(best, 1e-7 * std::max(1.0, std::abs(zeros.zeros[i])));
    }
  }
}

// Input 1 reaches the outputs with relative degree 1, input 2 with relative degree 2, so
// K_p (column gains of the lowest Markov parameters) has a zero column unless W_c delays input 1.
System MixedRelativeDegreePlant() {
  System s;
  s.A = Eigen::MatrixXd(4, 4);
  s.A << -1, 0, 0.5, 0,  //
      0, -2, 0, 1,       //
      0, 0, -3, 0,       //
      0, 0, 0.2, -4;
  s.B = Eigen::MatrixXd(4, 2);
  s.B << 1, 0, 0.5, 0, 0, 1, 0, 0;
  s.C = Eigen::MatrixXd(2, 4);
  s.C << 1, 0, 0, 0, 0, 0, 0, 1;
  s.D = Eigen::MatrixXd::Zero(2, 2);
  return s;
}

TEST(MfdTest, PrecompensatorEqualisesColumnRelativeDegrees) {
  const System s = MixedRelativeDegreePlant();
  const linearize::LinearModel model = ToModel(s);
  const MfdAnalysis analysis = AnalyzeLinearModel(model, Eigen::MatrixXd(), MfdOptions{});
  // Column 1: C b_1 = [1; 0] != 0 -> degree 1. Column 2: C b_2 = 0, C A b_2 = [0.5; 0.2] -> 2.
  EXPECT_EQ(analysis.relative_degrees.column, (std::vector<int>{1, 2}));
  EXPECT_EQ(analysis.precompensator.k, (std::vector<int>{1, 0}));
  EXPECT_EQ(analysis.precompensator.common_relative_degree, 2);
  Eigen::Matrix2d Kp_bar;
  Kp_bar << 1, 0.5, 0, 0.2;
  EXPECT_MATRIX_NEAR(analysis.precompensator.Kp_bar, Kp_bar, 1e-12, 0.0);
  EXPECT_NEAR(analysis.precompensator.det_Kp_bar, 0.2, 1e-12);
  EXPECT_FALSE(analysis.precompensator.singular);
  EXPECT_TRUE(analysis.compensated_hermite_form_diagonal);

  // The compensated model's Markov parameters: M_1 = 0 and M_2 = K_p-bar, and its interactor
  // is s^2 I (diagonal), with gain K_p-bar.
  const linearize::LinearModel compensated = CompensatedModel(model, Eigen::MatrixXd(), analysis.precompensator);
  EXPECT_EQ(compensated.num_states(), 5);
  const auto markov = MarkovParameters(compensated.A, compensated.B, compensated.C, compensated.D, 8);
  EXPECT_MATRIX_NEAR(markov[1], Eigen::Matrix2d::Zero(), 1e-14, 0.0);
  EXPECT_MATRIX_NEAR(markov[2], Kp_bar, 1e-12, 0.0);
  const Interactor xi = ComputeInteractor(markov, 1e-9);
  ASSERT_TRUE(xi.exists);
  EXPECT_TRUE(xi.diagonal);
  EXPECT_EQ(xi.degrees, (std::vector<int>{2, 2}));
  EXPECT_MATRIX_NEAR(xi.Kp, Kp_bar, 1e-12, 0.0);
  // The frequency response of the compensated model is W(s) diag(1/(s + a), 1).
  const std::complex<double> s0(0.3, 2.0);
  const Eigen::MatrixXcd W = s.C.cast<std::complex<double>>() *
                             (s0 * Eigen::MatrixXcd::Identity(4, 4) - s.A.cast<std::complex<double>>())
                                 .partialPivLu()
                                 .solve(s.B.cast<std::complex<double>>());
  Eigen::MatrixXcd Wc = Eigen::MatrixXcd::Identity(2, 2);
  Wc(0, 0) = 1.0 / (s0 + analysis.precompensator.pole_rad_s);
  const Eigen::MatrixXcd Wbar =
      compensated.C.cast<std::complex<double>>() *
      (s0 * Eigen::MatrixXcd::Identity(5, 5) - compensated.A.cast<std::complex<double>>())
          .partialPivLu()
          .solve(compensated.B.cast<std::complex<double>>());
  EXPECT_LT((Wbar - W * Wc).norm(), 1e-13);
  const PolynomialMatrix denominator = PrecompensatorDenominator(analysis.precompensator);
  EXPECT_EQ(denominator.ColumnDegrees(), (std::vector<int>{1, 0}));
  EXPECT_EQ(compensated.inputs[0].name, "v_u1");
}

TEST(MfdTest, PostcompensatorSquaresThePlant) {
  // Three outputs, two inputs: not square without T; T = [1 0 0; 0 1 1] makes it square.
  const System s = RandomSystem(6, 2, 3, 31);
  const linearize::LinearModel model = ToModel(s);
  const MfdAnalysis without = AnalyzeLinearModel(model, Eigen::MatrixXd(), MfdOptions{});
  EXPECT_EQ(without.summary.termination, MfdTermination::kNotSquare);
  Eigen::MatrixXd T(2, 3);
  T << 1, 0, 0, 0, 1, 1;
  const MfdAnalysis with = AnalyzeLinearModel(model, T, MfdOptions{});
  EXPECT_EQ(with.TZp.rows(), 2);
  const ZeroSet expected = TransmissionZeros(s.A, s.B, T * s.C, T * s.D);
  EXPECT_EQ(with.transmission_zeros.zeros.size(), expected.zeros.size());
  const std::complex<double> s0(0.0, 1.5);
  const Eigen::MatrixXcd W = (T * s.C).cast<std::complex<double>>() *
                             (s0 * Eigen::MatrixXcd::Identity(6, 6) - s.A.cast<std::complex<double>>())
                                 .partialPivLu()
                                 .solve(s.B.cast<std::complex<double>>());
  const Eigen::MatrixXcd reconstructed =
      with.TZp.Evaluate(s0) * with.mfd.Rp.Evaluate(s0).partialPivLu().inverse();
  EXPECT_LT((reconstructed - W).norm(), 1e-12 * W.norm());
}

TEST(MfdTest, OptionsValidateNamesTheField) {
  MfdOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.rank_tolerance = 0.0;
  EXPECT_EQ(options.Validate().rfind("rank_tolerance", 0), 0u);
  options = MfdOptions{};
  options.precompensator_pole_rad_s = -1.0;
  EXPECT_EQ(options.Validate().rfind("precompensator_pole_rad_s", 0), 0u);
  options = MfdOptions{};
  options.construction = static_cast<MfdConstruction>(7);
  EXPECT_EQ(options.Validate().rfind("construction", 0), 0u);
  const MfdAnalysis analysis = AnalyzeLinearModel(ToModel(TextbookPlant()), Eigen::MatrixXd(), options);
  EXPECT_EQ(analysis.summary.termination, MfdTermination::kInvalidOptions);
}

TEST(MfdTest, JsonListsCoefficientsLowestPowerFirst) {
  PolynomialMatrix P(1, 2);
  P.SetEntry(0, 0, Polynomial(Eigen::Vector2d(3, 4)));
  const nlohmann::json json = PolynomialMatrixToJson(P);
  ASSERT_EQ(json.size(), 2u);
  EXPECT_EQ(json[0][0][0].get<double>(), 3.0);
  EXPECT_EQ(json[1][0][0].get<double>(), 4.0);
  EXPECT_EQ(json[1][0][1].get<double>(), 0.0);
}

TEST(MfdTest, PostcompensatorProblemNamesTheCounts) {
  EXPECT_EQ(PostcompensatorProblem(5, 5, Eigen::MatrixXd()), "");
  EXPECT_EQ(PostcompensatorProblem(10, 5, Eigen::MatrixXd::Zero(5, 10)), "");
  const std::string more = PostcompensatorProblem(10, 5, Eigen::MatrixXd());
  EXPECT_NE(more.find("10 outputs for 5 inputs"), std::string::npos) << more;
  EXPECT_NE(more.find("postcompensator"), std::string::npos) << more;
  const std::string rows = PostcompensatorProblem(10, 5, Eigen::MatrixXd::Zero(3, 10));
  EXPECT_NE(rows.find("3 rows for 5 inputs"), std::string::npos) << rows;
  // The analysis reports the same words as its not_square failure.
  const System s = RandomSystem(4, 2, 3, 7);
  const MfdAnalysis analysis = AnalyzeLinearModel(ToModel(s), Eigen::MatrixXd());
  ASSERT_FALSE(analysis.summary.failures.empty());
  EXPECT_EQ(analysis.summary.failures.front(), MfdTermination::kNotSquare);
  EXPECT_NE(analysis.summary.message.find(PostcompensatorProblem(3, 2, Eigen::MatrixXd())), std::string::npos)
      << analysis.summary.message;
}

}  // namespace
}  // namespace heliadapt::mfd
