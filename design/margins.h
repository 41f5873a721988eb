#pragma once
// Stability margins of a linear feedback loop: the classical loop-at-a-time gain, phase and
// delay margins, the smallest singular value of I + L, and the balanced disk margin of
// Seiler, Packard & Gahinet, "An Introduction to Disk Margins", IEEE Control Systems Magazine
// 40(5):78-95, 2020, loop at a time and multiloop. docs/margins.md has the derivations.
//
// Convention. The plant y = P(s) u and the controller u = K(s) y (the project's laws: the
// controller output is added, controller_realization.h) give the negative-feedback loop
// transfers
//   broken at the plant input:   L_i(s) = -K(s) P(s)   (m x m, at u)
//   broken at the plant output:  L_o(s) = -P(s) K(s)   (p x p, at y)
// with S = (I + L)^-1 and T = I - S. Both share the nominal closed loop, whose poles decide
// stability; an unstable (or ill-posed) nominal loop gets no margins.
//
// Loop at a time (channel j alone, every other channel closed): the SISO loop seen at j is
//   l_j(s) = e_j^T (I + L E_j)^-1 L e_j,  E_j = I - e_j e_j^T,   with 1/(1 + l_j) = S_jj.
//   Gain margins: the critical gains k = -1/l_j(jw) where l_j(jw) is real (phase crossovers,
//   w = 0 and w = inf included); upper = the smallest k > 1, lower = the largest k in (0, 1),
//   in dB (none: +inf, resp. -inf dB, i.e. the loop stays stable down to k -> 0).
//   Phase margin at each gain crossover |l_j(jw_c)| = 1: PM_c = 180 deg + arg l_j(jw_c),
//   wrapped to (-180, 180]; the smallest |PM_c| is reported.
//   Delay margin: tau = min_c mod(PM_c, 360 deg) / w_c (the extra input delay e^(-s tau) that
//   first puts a closed-loop pole on the imaginary axis).
//   The crossovers are the imaginary-axis zeros of l(s) - l(-s) and of l(s) l(-s) - 1 (SLICOT
//   AB08ND on their 2n-state realizations), joined by the sign changes of Im l and |l| - 1 on
//   the frequency grid, each refined to 1e-12 on the frequency response.
//   Disk margin: alpha_j = 1 / max_w |S_jj(jw) - 1/2| (the grid maximum refined by golden
//   section). l_j and S_jj are evaluated from the frequency response of the closed loop S
//   (stable, so finite everywhere), l_j = 1/S_jj - 1.
//
// All channels at once:
//   min_w sigma_min(I + L(jw)) = 1 / ||S||_inf (AB13DD);
//   multiloop disk margin (independent simultaneous factors F_j in every channel)
//     alpha_max = 1 / max_w mu_Delta(S(jw) - I/2),   Delta = diag(delta_1 .. delta_N) complex,
//   mu from above by D-scaling (SLICOT AB13MD, Fan-Tits-Doyle 1991: a guaranteed alpha) and
//   from below by a destabilizing Delta (the largest spectral radius of Q (S - I/2), Q
//   diagonal unitary, NLopt over the phases: no larger alpha is possible), maximised over a
//   frequency grid refined at its peaks; and the unstructured 1 / ||S - I/2||_inf <= alpha_max.
// A balanced disk of size alpha (sigma = 0) is the set of loop factors
//   F = (1 + alpha delta / 2) / (1 - alpha delta / 2),  |delta| <= 1,
// which contains the gains [(2 - alpha)/(2 + alpha), (2 + alpha)/(2 - alpha)] (no phase change)
// and the phases +-2 atan(alpha / 2) (no gain change); for alpha >= 2 every gain in (0, inf).
//
// Frequency grid: log-spaced (points_per_decade) from 1e-2 x the smallest to 1e2 x the largest
// nonzero pole modulus of the loop and its closed loop, plus w = 0, plus points around every
// lightly damped pole (spacing |Re p| / 2 about Im p) and the AB13DD peak frequencies; the
// peaks of the multiloop bound are refined by golden section.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/config.h"
#include "design/controller_realization.h"
#include "linearize/linear_model.h"

namespace heliadapt::design {

struct MarginOptions {
  int points_per_decade = 40;          ///< base grid density
  double min_frequency_rad_s = 0.0;    ///< grid start (0: automatic, see above), rad/s
  double max_frequency_rad_s = 0.0;    ///< grid end (0: automatic), rad/s
  /// Extra points on each side of every pole with damping below 0.7 (spacing |Re p| / 2).
  int resonance_points = 8;
  int refined_peaks = 3;               ///< local maxima of the multiloop bound refined
  double peak_tolerance = 1e-4;        ///< relative width at which a peak refinement stops
  /// A zero z of l(s) - l(-s) or l(s) l(-s) - 1 is a crossover candidate when |Re z| <= this
  /// times max(1, |z|); every candidate is then checked on the frequency response.
  double axis_tolerance = 1e-4;
  /// The nominal closed loop is stable when every pole has Re p < -stability_tolerance (1/s).
  double stability_tolerance = 1e-9;
  bool multiloop = true;               ///< compute the structured (mu) multiloop disk margin
  int lower_bound_starts = 4;          ///< local searches over the phases of Delta per peak
  /// Empty when valid, else "field: problem".
  std::string Validate() const;
};

/// Reads the optional `margins:` configuration section (keys as the fields above). Throws
/// InputError naming the key.
MarginOptions ReadMarginOptions(const ConfigNode& node);

/// A balanced disk of loop factors (sigma = 0) and the ranges it guarantees.
struct DiskRange {
  double alpha = 0.0;
  double gain_min = 1.0;   ///< (2 - alpha)/(2 + alpha), 0 for alpha >= 2
  double gain_max = 1.0;   ///< (2 + alpha)/(2 - alpha), +inf for alpha >= 2
  double gain_db = 0.0;    ///< 20 log10 gain_max (the range is +-gain_db)
  double phase_deg = 0.0;  ///< 2 atan(alpha / 2) (the range is +-phase_deg)
};
DiskRange DiskFromAlpha(double alpha);

/// One channel, alone, with the others closed. A margin with no critical point is infinite
/// (+inf; the lower gain margin -inf dB) and its frequency NaN.
struct ChannelMargins {
  std::string channel;
  double gain_margin_upper_db = std::numeric_limits<double>::infinity();
  double upper_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  double gain_margin_lower_db = -std::numeric_limits<double>::infinity();
  double lower_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  double phase_margin_deg = std::numeric_limits<double>::infinity();   ///< smallest |PM|, signed
  double phase_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  double delay_margin_s = std::numeric_limits<double>::infinity();
  double delay_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> phase_crossovers_rad_s;  ///< w >= 0 with l(jw) real (w = 0 when l(0) finite)
  std::vector<double> critical_gains;          ///< -1/l(jw) at each phase crossover
  std::vector<double> gain_crossovers_rad_s;   ///< |l(jw)| = 1
  std::vector<double> phase_margins_deg;       ///< at each gain crossover
  DiskRange disk;                              ///< loop-at-a-time disk margin
  double disk_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
};

/// Simultaneous, independent balanced-disk factors in every channel.
struct MultiloopDiskMargin {
  bool computed = false;       ///< false when MarginOptions::multiloop is off
  DiskRange guaranteed;        ///< from the mu upper bound: stable for every smaller disk
  double alpha_upper_bound = std::numeric_limits<double>::infinity();  ///< from the mu lower bound
  double mu_upper = 0.0, mu_lower = 0.0;  ///< at `frequency_rad_s`
  double frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  int mu_evaluations = 0;      ///< frequencies at which the D-scaled bound (AB13MD) was computed
  DiskRange unstructured;      ///< 1 / ||S - I/2||_inf (a full complex Delta; conservative)
  double unstructured_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
};

enum class LoopBreak { kPlantInput, kPlantOutput };
const char* LoopBreakName(LoopBreak where);  ///< "plant_input", "plant_output"

struct LoopMargins {
  LoopBreak where = LoopBreak::kPlantInput;
  std::vector<ChannelMargins> channels;
  double min_singular_value = 0.0;  ///< min_w sigma_min(I + L(jw))
  double min_singular_value_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  MultiloopDiskMargin multiloop;
  int grid_points = 0;              ///< frequencies evaluated (grid and refinement)
};

enum class MarginTermination {
  kOk,
  kUnstableClosedLoop,  ///< the nominal closed loop has a pole with Re >= -stability_tolerance
  kIllPosed,            ///< I + L(inf) singular (the loop has no proper closed loop)
  kNumericalFailure,    ///< a SLICOT routine failed (message says which)
  kInvalidOptions,
};
const char* MarginTerminationName(MarginTermination termination);

struct MarginAnalysis {
  MarginTermination termination = MarginTermination::kOk;
  std::string message;
  Eigen::VectorXcd closed_loop_poles;
  double max_closed_loop_real = 0.0;  ///< 1/s
  LoopMargins input, output;          ///< filled only when termination == kOk
  double time_s = 0.0;
  bool ok() const { return termination == MarginTermination::kOk; }
  std::string BriefReport() const;
};

/// The margins of u = K(s) y around y = P(s) u. Sizes: controller inputs = plant outputs,
/// controller outputs = plant inputs (HELIADAPT_CHECK); channel names are the plant's input
/// and output names. Never throws on a numerical failure (termination says).
MarginAnalysis AnalyzeMargins(const linearize::LinearModel& plant, const linearize::LinearModel& controller,
                              const MarginOptions& options = {});
inline MarginAnalysis AnalyzeMargins(const DesignedLoop& loop, const MarginOptions& options = {}) {
  return AnalyzeMargins(loop.plant, loop.controller, options);
}

/// The targets of flight-control practice (MIL-F-9490D / SAE AS94900 per loop, and the disk
/// and delay targets of the project) and whether `analysis` meets them, per check.
struct MarginTargets {
  double gain_margin_db = 6.0;
  double phase_margin_deg = 45.0;
  double disk_alpha = 0.45;      ///< multiloop, both breaks (+-25 deg, +-4 dB)
  double delay_margin_s = 0.020;
};

/// The worst channel of the plant-input loop on each target, and the multiloop disk.
struct TargetCheck {
  double gain_margin_db = std::numeric_limits<double>::infinity();  ///< min over channels of GM+ and -GM-
  double phase_margin_deg = std::numeric_limits<double>::infinity();  ///< min |PM|
  double delay_margin_s = std::numeric_limits<double>::infinity();
  double disk_alpha = std::numeric_limits<double>::infinity();  ///< multiloop (unstructured when mu is off)
  std::string gain_channel, phase_channel, delay_channel;     ///< where each worst value is
  bool gain_met = false, phase_met = false, delay_met = false, disk_met = false;
  bool all_met() const { return gain_met && phase_met && delay_met && disk_met; }
};
/// Needs analysis.ok().
TargetCheck CheckTargets(const MarginAnalysis& analysis, const MarginTargets& targets = {});

/// One line for design summaries: the worst plant-input channel on each target, the multiloop
/// disk and which targets are missed (or the termination when the analysis failed).
std::string MarginsOneLine(const MarginAnalysis& analysis, const MarginTargets& targets = {});

/// JSON (infinite margins as null, with the meaning in docs/margins.md). `targets` adds a
/// "targets" object: each target, the worst measured value and whether it is met.
nlohmann::json MarginAnalysisToJson(const MarginAnalysis& analysis, const MarginTargets& targets = {});

}  // namespace heliadapt::design
