#include "mfd/mfd.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "core/error.h"
#include "mfd/internal.h"

namespace heliadapt::mfd {

using internal::AddFailure;
using internal::Balance;
using internal::Balanced;
using internal::Clock;
using internal::SecondsSince;
using internal::ZeroIfEmpty;

std::string PostcompensatorProblem(int num_outputs, int num_inputs, const Eigen::MatrixXd& postcompensator) {
  const std::string inputs = std::to_string(num_inputs) + " inputs";
  if (postcompensator.size() == 0) {
    if (num_outputs == num_inputs) return "";
    return std::to_string(num_outputs) + " outputs for " + inputs +
           " and no postcompensator T: give one row of T (a postcompensator entry) per input, or as many outputs as "
           "inputs";
  }
  if (postcompensator.cols() != num_outputs) {
    return "T has " + std::to_string(postcompensator.cols()) + " columns for " + std::to_string(num_outputs) +
           " outputs";
  }
  if (postcompensator.rows() != num_inputs) {
    return "T has " + std::to_string(postcompensator.rows()) + " rows for " + inputs + ": z = T y must have one " +
           "entry per input";
  }
  return "";
}

MfdAnalysis AnalyzeLinearModel(const linearize::LinearModel& model, const Eigen::MatrixXd& postcompensator,
                               const MfdOptions& options) {
  MfdAnalysis analysis;
  MfdSummary& summary = analysis.summary;
  const std::string invalid = options.Validate();
  if (!invalid.empty()) {
    AddFailure(&summary, MfdTermination::kInvalidOptions, invalid);
    return analysis;
  }
  const int m = model.num_inputs();
  const int p = model.num_outputs();
  const Eigen::MatrixXd D = ZeroIfEmpty(model.D, p, m);
  analysis.mfd = ComputeRightCoprimeMfd(model.A, model.B, model.C, D, options, &summary);
  summary.checks = CheckMfd(analysis.mfd, model.A, model.B, model.C, D, options);
  if (!summary.checks.coprime) {
    std::ostringstream message;
    message << "[R_p; Z_p] loses rank at a root of det R_p (margin " << summary.checks.coprimeness_margin << ")";
    AddFailure(&summary, MfdTermination::kNotCoprime, message.str());
  }

  const auto start = Clock::now();
  if (postcompensator.size() != 0) {
    HELIADAPT_CHECK(postcompensator.cols() == p, "postcompensator T needs one column per output");
  }
  if (const std::string problem = PostcompensatorProblem(p, m, postcompensator); !problem.empty()) {
    AddFailure(&summary, MfdTermination::kNotSquare, problem);
    return analysis;
  }
  analysis.postcompensator = postcompensator.size() == 0 ? Eigen::MatrixXd::Identity(p, p) : postcompensator;
  const Eigen::MatrixXd& T = analysis.postcompensator;
  const Eigen::MatrixXd TC = T * model.C;
  const Eigen::MatrixXd TD = T * D;
  analysis.TZp = T * analysis.mfd.Zp;
  const Balanced bal = Balance(model.A, model.B, TC, options.balance);
  analysis.relative_degrees = ComputeRelativeDegrees(bal.A, bal.B, bal.C, TD, options.markov_zero_tolerance);
  const std::vector<Eigen::MatrixXd> markov = MarkovParameters(bal.A, bal.B, bal.C, TD, model.num_states() + 2);
  analysis.interactor = ComputeInteractor(markov, options.rank_tolerance);
  if (!analysis.interactor.exists) {
    AddFailure(&summary, MfdTermination::kInteractorMissing, "T W_p is singular: no interactor exists");
  } else if (analysis.interactor.min_kept_singular_value < options.rank_tolerance * options.rank_margin_factor ||
             analysis.interactor.max_rejected_singular_value > options.rank_tolerance / options.rank_margin_factor) {
    std::ostringstream message;
    message << "interactor rank decision near tolerance (smallest kept " << analysis.interactor.min_kept_singular_value
            << ", largest rejected " << analysis.interactor.max_rejected_singular_value << ")";
    AddFailure(&summary, MfdTermination::kRankDecisionNearTolerance, message.str());
  }
  analysis.precompensator = ComputePrecompensator(analysis.relative_degrees, markov, options);
  if (analysis.precompensator.singular) {
    std::ostringstream message;
    message << "K_p-bar of T W_p W_c has reciprocal condition " << analysis.precompensator.rcond_Kp_bar << " < "
            << options.singular_gain_rcond << " (det " << analysis.precompensator.det_Kp_bar << ")";
    AddFailure(&summary, MfdTermination::kSingularKpBar, message.str());
  }
  analysis.compensated_hermite_form_diagonal = !analysis.precompensator.singular;
  analysis.transmission_zeros = TransmissionZeros(model.A, model.B, TC, TD);
  if (analysis.transmission_zeros.zeros.size() > 0 &&
      analysis.transmission_zeros.max_real_part > -options.minimum_phase_margin_rad_s) {
    std::ostringstream message;
    message << "T Z_p has a transmission zero with real part " << analysis.transmission_zeros.max_real_part
            << " > " << -options.minimum_phase_margin_rad_s;
    AddFailure(&summary, MfdTermination::kNonMinimumPhase, message.str());
  }
  summary.time_compensators_s = SecondsSince(start);
  return analysis;
}

}  // namespace heliadapt::mfd
