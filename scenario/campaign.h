#pragma once
// Monte Carlo robustness campaigns: a scenario's controllers, designed once, flown on N draws of
// the uncertainty a vehicle sees, with how often each stays bounded and how its errors are
// distributed.
//
//   campaign:
//     parameters:                          # model parameters, each scaled by a draw
//       - {name: m_e, distribution: uniform, low: 0.8, high: 1.2}
//       - {name: Iyy, distribution: normal, mean: 1.0, std: 0.1}
//       - {names: [Ixx, Iyy], distribution: truncated_normal, mean: 1, std: 0.1, low: 0.7, high: 1.3}
//                                          # several names: one shared draw (correlated)
//       - {name: servo_omega_n, distribution: log_uniform, low: 0.5, high: 2.0}
//     input_delay: {distribution: uniform, low: 0, high: 0.02}     # s, at the plant input
//     noise_scale: {distribution: uniform, low: 0.5, high: 2.0}    # x simulation.noise.std
//     turbulence_scale: {distribution: uniform, low: 0, high: 2}   # x simulation.turbulence sigmas
//     initial_state: {w: {distribution: normal, mean: 0, std: 0.3}}  # offsets from the trim, SI
//     corners: {m_e: 0.2, Iyy: 0.2}        # instead of random draws: the 2^k box corners
//     scales: [0.5, 1, 2]                  # dispersion sizes (the bounded-fraction curve)
//     worst: 5                             # worst draws listed with their replay command
//
// Draw i of a campaign with seed S comes from a generator seeded by (S, i) alone, so the results
// do not depend on threads, shards or order (the draw's turbulence seed is drawn from it too,
// so its gusts depend on (S, i) alone); a scale s widens every dispersion about its centre
// (uniform and log-uniform bounds, the normal's standard deviation, the corners' half-widths).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/config.h"
#include "heli_model/parameters.h"
#include "heli_model/plant.h"

namespace heliadapt::scenario {

class Scenario;
struct Designs;

enum class Distribution { kUniform, kNormal, kTruncatedNormal, kLogUniform };

/// One scalar random variable.
struct RandomVariable {
  Distribution distribution = Distribution::kUniform;
  double low = 0.0, high = 0.0;   ///< uniform, log-uniform, truncated normal bounds
  double mean = 0.0, std = 0.0;   ///< normal and truncated normal
  /// The value at scale 0 (the centre every dispersion shrinks to).
  double Centre() const;
  /// A draw at dispersion scale `scale` from `uniform01` values in [0, 1) (as many as needed).
  double Draw(double scale, const std::function<double()>& uniform01, const std::function<double()>& normal) const;
};

/// A model parameter dispersion: every named parameter is multiplied by the same draw.
struct ParameterDispersion {
  std::vector<std::string> names;
  RandomVariable factor;
};

struct CampaignSpec {
  std::vector<ParameterDispersion> parameters;
  std::optional<RandomVariable> input_delay_s;
  std::optional<RandomVariable> noise_scale;
  std::optional<RandomVariable> turbulence_scale;  ///< factor on every turbulence intensity
  std::vector<std::pair<int, RandomVariable>> initial_offsets;  ///< simulated-plant state index -> offset
  /// Box corners instead of random draws: parameter -> relative half-width (2^k samples).
  std::vector<std::pair<std::string, double>> corners;
  std::vector<double> scales = {1.0};
  int worst = 5;
  /// Samples a campaign has: 2^k for corners, else as asked.
  long SamplesFor(long requested) const { return corners.empty() ? requested : 1L << corners.size(); }
};

/// Reads `campaign:` for a scenario whose simulated plant is `plant` (parameter and state names
/// are checked there). Throws InputError.
CampaignSpec ReadCampaignSpec(const ConfigNode& node, const model::Plant& plant);

/// The dispersed quantities of one sample.
struct Draw {
  long index = 0;
  double scale = 1.0;
  std::vector<model::ParameterPerturbation> perturbations;
  double input_delay_s = 0.0;
  double noise_scale = 1.0;
  std::vector<std::pair<int, double>> initial_offsets;  ///< state index -> offset
  double turbulence_scale = 1.0;     ///< factor on simulation.turbulence's intensities
  std::uint64_t turbulence_seed = 0; ///< seed of the draw's gusts (from the draw's generator)
  std::uint64_t noise_seed = 0;      ///< seed of the draw's sensor noise (from the draw's generator)
  nlohmann::json ToJson(const model::Plant& plant) const;
};

/// Draw `index` of the campaign seeded `seed` at dispersion scale `scale`.
Draw DrawSample(const CampaignSpec& spec, std::uint64_t seed, long index, double scale);

/// The figures a campaign keeps of one controller on one draw (no trace).
struct Outcome {
  std::string controller;
  bool designed = true;
  bool bounded = false;                ///< ran to the end without diverging
  double divergence_time_s = 0.0;      ///< when not bounded
  std::string divergence_reason;
  /// "OUTPUT.metric" (whole run) and "OUTPUT.metric@PHASE" -> value (NaN where undefined).
  std::vector<std::pair<std::string, double>> metrics;
  double control_effort = 0.0;
};

struct SampleResult {
  Draw draw;
  std::vector<Outcome> outcomes;  ///< one per controller, configuration order
};

struct CampaignOptions {
  long samples = 100;         ///< per scale (corners: ignored, 2^k)
  std::uint64_t seed = 1;
  int shard = 0, shards = 1;  ///< fly the samples with index mod shards == shard
  int threads = 0;            ///< 0: every core
  /// Called (from the calling thread) with the results done so far and the total, at least
  /// every `checkpoint_every` results and at the end: progress and atomic shard checkpoints.
  std::function<void(const std::vector<SampleResult>&, long total)> on_progress;
  long checkpoint_every = 20;
  /// Results already done (a resumed shard): their (scale, index) are not flown again.
  std::vector<SampleResult> done;
  std::string Validate() const;
};

/// Flies every designed controller of `scenario` on this shard's draws, with `threads` workers
/// (each with its own plants, controllers and traces). The results are sorted by (scale, index)
/// and do not depend on the number of threads. Throws std::invalid_argument for bad options.
std::vector<SampleResult> RunCampaign(const Scenario& scenario, const Designs& designs, const CampaignSpec& spec,
                                      const CampaignOptions& options);

/// Flies one draw (every controller; traces kept), e.g. to replay a sample. `quiet`: no
/// progress lines and no position-reference flights.
struct Flown;
Flown FlyDraw(const Scenario& scenario, const Designs& designs, const Draw& draw, bool quiet = false);

/// The simulated plant of a draw (the configuration's plant with the draw's perturbations).
std::unique_ptr<model::Plant> DrawPlant(const Scenario& scenario, const Draw& draw);

}  // namespace heliadapt::scenario
