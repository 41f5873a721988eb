#pragma once
// Readers of the adaptive laws' configuration sections (`adaptation:` of a controller entry):
// every key, its range and its default are stated here once, next to the options they fill
// (adapt/pole_placement.h, adapt/full_state.h). Choices are parsed into the options' enums.

#include "adapt/full_state.h"
#include "adapt/pole_placement.h"
#include "core/config.h"

namespace heliadapt::adapt {

/// The pole placement's `adaptation:` keys (docs/adapt.md): relative_degree, w_a_pole, gain,
/// trim_estimate_gain, normalization, sigma, sigma_toward, projection_bound, projection
/// (clamp | lavretsky_gibson), projection_tolerance, e_modification, dead_zone,
/// saturation_aware_error, deficit_gain_rate, deficit_gain_initial (design | zero),
/// reference_initial (z_m(0), one value per tracked output), adapt_trim_estimate, stop_time, stop_error_threshold, stop_error_hold, lyapunov_q0,
/// high_frequency_gain_signs. `node` nullptr: every default. `adaptive` false: the fixed
/// controller (then `node` must be nullptr). The filters are discretized for `rate_hz`.
PolePlacementOptions ReadPolePlacementOptions(const ConfigNode* node, bool adaptive, double rate_hz);

/// The full-state law's `adaptation:` keys (eqs. 45-47): gamma_K, gamma_Q, gamma_d, sigma_K,
/// sigma_Q, sigma_d, adapt_trim_estimate, stop_time, lyapunov_weight, e_modification, dead_zone,
/// projection_bound_K, projection_bound_Q, projection_bound_d, projection_tolerance,
/// saturation_aware_error, deficit_gain_rate, deficit_gain_initial (design | zero), and the
/// CMRAC option's composite (default false), gamma_c, lambda_f (ReadFullStateCompositeOptions).
FullStateOptions ReadFullStateOptions(const ConfigNode* node, bool adaptive, double rate_hz);

}  // namespace heliadapt::adapt
