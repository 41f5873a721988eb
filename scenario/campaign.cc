#include "scenario/campaign.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/suggest.h"
#include "heli_model/held_states_plant.h"
#include "heli_model/model_factory.h"
#include "scenario/evaluation.h"
#include "scenario/internal.h"
#include "scenario/scenario.h"

namespace heliadapt::scenario {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RandomVariable ReadVariable(const ConfigNode& node, bool positive) {
  RandomVariable v;
  v.distribution = node.GetEnum<Distribution>("distribution", {{"uniform", Distribution::kUniform},
                                                               {"normal", Distribution::kNormal},
                                                               {"truncated_normal", Distribution::kTruncatedNormal},
                                                               {"log_uniform", Distribution::kLogUniform}});
  const bool bounded = v.distribution != Distribution::kNormal;
  const bool gaussian = v.distribution == Distribution::kNormal || v.distribution == Distribution::kTruncatedNormal;
  if (bounded) {
    v.low = node.Get<double>("low");
    v.high = node.Get<double>("high");
    if (!(v.high > v.low)) throw node.Error("high", "above low");
    if (v.distribution == Distribution::kLogUniform && !(v.low > 0.0)) throw node.Error("low", "> 0 for log_uniform");
  }
  if (gaussian) {
    v.mean = node.Get<double>("mean");
    v.std = node.GetInRange("std", 0.0, 1e9, "a standard deviation >= 0");
    if (v.distribution == Distribution::kTruncatedNormal && !(v.mean >= v.low && v.mean <= v.high))
      throw node.Error("mean", "inside [low, high]");
  }
  if (positive && v.distribution != Distribution::kNormal && !(v.low >= 0.0)) {
    throw node.Error("low", ">= 0 (a factor, a delay or a noise scale is never negative)");
  }
  return v;
}

// A uniform double in [0, 1) from the 53 high bits of a 64-bit draw: the same on every platform.
double Uniform01(std::mt19937_64& generator) { return static_cast<double>(generator() >> 11) * 0x1.0p-53; }

// A standard normal by Box-Muller from two uniforms (deterministic, no cached second value).
double StandardNormal(std::mt19937_64& generator) {
  const double u1 = 1.0 - Uniform01(generator), u2 = Uniform01(generator);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace

double RandomVariable::Centre() const {
  switch (distribution) {
    case Distribution::kUniform: return 0.5 * (low + high);
    case Distribution::kLogUniform: return std::sqrt(low * high);
    case Distribution::kNormal:
    case Distribution::kTruncatedNormal: return mean;
  }
  return mean;
}

double RandomVariable::Draw(double scale, const std::function<double()>& uniform01,
                            const std::function<double()>& normal) const {
  switch (distribution) {
    case Distribution::kUniform: {
      const double c = 0.5 * (low + high), half = 0.5 * (high - low) * scale;
      return c + half * (2.0 * uniform01() - 1.0);
    }
    case Distribution::kLogUniform: {
      const double c = 0.5 * (std::log(low) + std::log(high)), half = 0.5 * (std::log(high) - std::log(low)) * scale;
      return std::exp(c + half * (2.0 * uniform01() - 1.0));
    }
    case Distribution::kNormal: return mean + std * scale * normal();
    case Distribution::kTruncatedNormal: {
      const double lo = mean + (low - mean) * scale, hi = mean + (high - mean) * scale;
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const double value = mean + std * scale * normal();
        if (value >= lo && value <= hi) return value;
      }
      return std::clamp(mean, lo, hi);  // bounds that are almost never reached: the mean
    }
  }
  return Centre();
}

CampaignSpec ReadCampaignSpec(const ConfigNode& node, const model::Plant& plant) {
  CampaignSpec spec;
  const nlohmann::json parameters = plant.ParametersJson();
  std::vector<std::string> parameter_names;
  for (const auto& [name, value] : parameters.items()) parameter_names.push_back(name);
  auto check_parameter = [&](const ConfigNode& where, const std::string& key, const std::string& name) {
    if (!parameters.contains(name)) {
      throw where.Error(key, "no model parameter named '" + name + "'" + DidYouMean(name, parameter_names));
    }
  };
  if (const auto list = node.OptionalChild("parameters")) {
    for (const ConfigNode& entry : list->Elements()) {
      ParameterDispersion dispersion;
      if (entry.Has("names")) {
        dispersion.names = entry.Get<std::vector<std::string>>("names");
        for (const auto& name : dispersion.names) check_parameter(entry, "names", name);
      } else {
        dispersion.names = {entry.Get<std::string>("name")};
        check_parameter(entry, "name", dispersion.names.front());
      }
      dispersion.factor = ReadVariable(entry, true);
      spec.parameters.push_back(std::move(dispersion));
    }
  }
  if (const auto delay = node.OptionalChild("input_delay")) spec.input_delay_s = ReadVariable(*delay, true);
  if (const auto noise = node.OptionalChild("noise_scale")) spec.noise_scale = ReadVariable(*noise, true);
  if (const auto turbulence = node.OptionalChild("turbulence_scale")) {
    spec.turbulence_scale = ReadVariable(*turbulence, true);
  }
  if (const auto initial = node.OptionalChild("initial_state")) {
    for (const auto& key : initial->Keys()) {
      const int state = plant.states().Find(key);
      if (state < 0) {
        throw initial->Error(key, "no state named '" + key + "'" + DidYouMean(key, plant.states().Names()));
      }
      spec.initial_offsets.emplace_back(state, ReadVariable(initial->Child(key), false));
    }
  }
  if (const auto corners = node.OptionalChild("corners")) {
    for (const auto& key : corners->Keys()) {
      check_parameter(*corners, key, key);
      spec.corners.emplace_back(key, corners->GetInRange(key, 0.0, 0.95, "a relative half-width in [0, 0.95]"));
    }
    if (spec.corners.size() > 12) throw corners->Error("", "at most 12 parameters (4096 corners)");
    if (!spec.parameters.empty()) throw node.Error("corners", "give either corners or random parameters, not both");
  }
  if (node.Has("scales")) {
    spec.scales = node.Get<std::vector<double>>("scales");
    if (spec.scales.empty()) throw node.Error("scales", "at least one dispersion scale");
    for (double s : spec.scales) {
      if (!(s >= 0.0 && s <= 100.0)) throw node.Error("scales", "scale factors in [0, 100]");
    }
  }
  spec.worst = node.Get<int>("worst", spec.worst);
  if (spec.worst < 0 || spec.worst > 1000) throw node.Error("worst", "in [0, 1000]");
  if (spec.parameters.empty() && spec.corners.empty() && !spec.input_delay_s && !spec.noise_scale &&
      !spec.turbulence_scale && spec.initial_offsets.empty()) {
    throw node.Error("", "nothing to disperse: give parameters, corners, input_delay, noise_scale, turbulence_scale "
                         "or initial_state");
  }
  return spec;
}

Draw DrawSample(const CampaignSpec& spec, std::uint64_t seed, long index, double scale) {
  Draw draw;
  draw.index = index;
  draw.scale = scale;
  if (!spec.corners.empty()) {
    for (std::size_t b = 0; b < spec.corners.size(); ++b) {
      const double half = spec.corners[b].second * scale;
      draw.perturbations.push_back({spec.corners[b].first, 1.0 + ((index >> b) & 1 ? half : -half), 0.0});
    }
  }
  const std::uint64_t i = static_cast<std::uint64_t>(index);
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i >> 32)};
  std::mt19937_64 generator(sequence);
  const std::function<double()> uniform = [&generator] { return Uniform01(generator); };
  const std::function<double()> normal = [&generator] { return StandardNormal(generator); };
  for (const ParameterDispersion& dispersion : spec.parameters) {
    const double factor = std::max(0.0, dispersion.factor.Draw(scale, uniform, normal));
    for (const auto& name : dispersion.names) draw.perturbations.push_back({name, factor, 0.0});
  }
  if (spec.input_delay_s) draw.input_delay_s = std::max(0.0, spec.input_delay_s->Draw(scale, uniform, normal));
  if (spec.noise_scale) draw.noise_scale = std::max(0.0, spec.noise_scale->Draw(scale, uniform, normal));
  for (const auto& [state, offset] : spec.initial_offsets) {
    draw.initial_offsets.emplace_back(state, offset.Draw(scale, uniform, normal));
  }
  // Drawn after every dispersion above, so adding these leaves their values unchanged.
  if (spec.turbulence_scale) {
    draw.turbulence_scale = std::max(0.0, spec.turbulence_scale->Draw(scale, uniform, normal));
  }
  draw.turbulence_seed = generator();
  draw.noise_seed = generator();
  return draw;
}

nlohmann::json Draw::ToJson(const model::Plant& plant) const {
  nlohmann::json j = {{"index", index}, {"scale", scale}};
  nlohmann::json factors = nlohmann::json::object();
  for (const auto& p : perturbations) factors[p.name] = p.scale;
  j["parameter_scales"] = factors;
  j["input_delay_s"] = input_delay_s;
  j["noise_scale"] = noise_scale;
  nlohmann::json offsets = nlohmann::json::object();
  for (const auto& [state, value] : initial_offsets) offsets[plant.states()[static_cast<std::size_t>(state)].name] = value;
  j["initial_offsets"] = offsets;
  j["turbulence_scale"] = turbulence_scale;
  j["turbulence_seed"] = turbulence_seed;
  j["noise_seed"] = noise_seed;
  return j;
}

std::unique_ptr<model::Plant> DrawPlant(const Scenario& scenario, const Draw& draw) {
  const ScenarioConfig& config = scenario.config();
  model::ModelSpec spec = config.plant ? *config.plant : config.model;
  for (const auto& p : draw.perturbations) spec.options.perturbations.push_back(p);
  std::unique_ptr<model::Plant> plant = model::MakePlant(spec);
  const auto& held = config.scenario->hold_states;
  if (!held.empty()) plant = std::make_unique<model::HeldStatesPlant>(std::move(plant), held);
  return plant;
}

namespace {

sim::SimulationOptions DrawOptions(const ScenarioConfig& config, const Draw& draw) {
  sim::SimulationOptions options = config.scenario->options;
  options.input_delay_s = draw.input_delay_s;
  for (double& sigma : options.output_noise_std) sigma *= draw.noise_scale;
  // The draw's own noise: from the (seed, index) generator like every other random figure of
  // the draw, combined with the scenario's noise seed.
  options.noise_seed = options.noise_seed ^ static_cast<unsigned>(draw.noise_seed ^ (draw.noise_seed >> 32));
  if (options.turbulence) {
    options.turbulence = options.turbulence->Scaled(draw.turbulence_scale);
    options.turbulence_seed = draw.turbulence_seed;
  }
  return options;
}

Eigen::VectorXd DrawInitialState(const Scenario& scenario, const Draw& draw) {
  Eigen::VectorXd x0 = scenario.sim_x0();
  for (const auto& [state, offset] : draw.initial_offsets) x0[state] += offset;
  return x0;
}

// The figures kept of one draw: bounded or not, every commanded output's rms, max and
// steady-state error over the whole run and each phase, and how often each limited input's
// demand left its limits.
SampleResult Outcomes(const Flown& flown, const ScenarioConfig& config, const Draw& draw) {
  SampleResult result;
  result.draw = draw;
  const Verdict verdict = Evaluate(flown, config);
  for (const ControllerFigures& c : verdict.controllers) {
    Outcome outcome;
    outcome.controller = c.name;
    outcome.designed = c.design && c.design->ok;
    if (c.flight) {
      const sim::SimulationResult& r = c.flight->result;
      outcome.bounded = !r.diverged;
      outcome.divergence_time_s = r.diverged ? r.divergence_time_s : kNaN;
      outcome.divergence_reason = r.divergence_reason;
      outcome.control_effort = c.whole.control_effort.value_or(kNaN);
      auto add = [&outcome](const WindowFigures& w, const std::string& suffix) {
        for (const OutputFigures& o : w.outputs) {
          outcome.metrics.emplace_back(o.output + ".rms_error" + suffix, o.metrics.rms_error);
          outcome.metrics.emplace_back(o.output + ".max_error" + suffix, o.metrics.max_error);
          outcome.metrics.emplace_back(o.output + ".steady_state_error" + suffix, o.metrics.steady_state_error);
        }
      };
      add(c.whole, "");
      for (const WindowFigures& p : c.phases) add(p, "@" + p.window.name);
      // Actuator use: the fraction of the controller samples whose demand left the limits, per
      // limited input (sim::InputUsage).
      for (const sim::InputUsage& u : r.input_usage) {
        if (std::isfinite(u.lower_limit) || std::isfinite(u.upper_limit)) {
          outcome.metrics.emplace_back(u.name + ".beyond_limits", u.fraction_beyond());
        }
        if (std::isfinite(u.rate_limit)) outcome.metrics.emplace_back(u.name + ".rate_limited", u.fraction_rate_limited());
      }
    }
    result.outcomes.push_back(std::move(outcome));
  }
  return result;
}

}  // namespace

Flown FlyDraw(const Scenario& scenario, const Designs& designs, const Draw& draw, bool quiet) {
  const std::unique_ptr<model::Plant> plant = DrawPlant(scenario, draw);
  return scenario.FlyOn(designs, *plant, DrawOptions(scenario.config(), draw), DrawInitialState(scenario, draw), quiet);
}

std::string CampaignOptions::Validate() const {
  if (samples < 1 || samples > 100000000) return "samples: in [1, 1e8]";
  if (shards < 1 || shard < 0 || shard >= shards) return "shard: K/M with 0 <= K < M";
  if (threads < 0 || threads > 1024) return "threads: in [0, 1024]";
  if (checkpoint_every < 1) return "checkpoint_every: >= 1";
  return {};
}

std::vector<SampleResult> RunCampaign(const Scenario& scenario, const Designs& designs, const CampaignSpec& spec,
                                      const CampaignOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw std::invalid_argument("RunCampaign: " + problem);
  }
  const ScenarioConfig& config = scenario.config();
  std::set<std::pair<double, long>> done;
  for (const SampleResult& r : options.done) done.insert({r.draw.scale, r.draw.index});
  std::vector<std::pair<double, long>> jobs;
  const long samples = spec.SamplesFor(options.samples);
  for (double scale : spec.scales) {
    for (long i = options.shard; i < samples; i += options.shards) {
      if (!done.count({scale, i})) jobs.emplace_back(scale, i);
    }
  }
  std::vector<SampleResult> results = options.done;
  const long total = static_cast<long>(jobs.size() + options.done.size());
  std::mutex mutex;
  std::condition_variable changed;
  std::atomic<std::size_t> next{0};
  std::size_t finished_workers = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < jobs.size();) {
      try {
        const Draw draw = DrawSample(spec, options.seed, jobs[k].second, jobs[k].first);
        // The plant lives only for this draw: Evaluate reads the traces before it goes.
        const std::unique_ptr<model::Plant> plant = DrawPlant(scenario, draw);
        const Flown flown = scenario.FlyOn(designs, *plant, DrawOptions(config, draw), DrawInitialState(scenario, draw), true);
        SampleResult result = Outcomes(flown, config, draw);
        std::lock_guard<std::mutex> lock(mutex);
        results.push_back(std::move(result));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = jobs.size();
      }
      changed.notify_one();
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++finished_workers;
    changed.notify_one();
  };
  const int threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<long>(threads, std::max<long>(1, static_cast<long>(jobs.size()))); ++t) {
    pool.emplace_back(worker);
  }
  std::size_t reported = results.size();
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (finished_workers < pool.size()) {
      changed.wait_for(lock, std::chrono::milliseconds(200));
      if (options.on_progress && results.size() >= reported + static_cast<std::size_t>(options.checkpoint_every)) {
        reported = results.size();
        const std::vector<SampleResult> snapshot = results;
        lock.unlock();
        options.on_progress(snapshot, total);
        lock.lock();
      }
    }
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  std::sort(results.begin(), results.end(), [](const SampleResult& a, const SampleResult& b) {
    return a.draw.scale != b.draw.scale ? a.draw.scale < b.draw.scale : a.draw.index < b.draw.index;
  });
  if (options.on_progress) options.on_progress(results, total);
  return results;
}

}  // namespace heliadapt::scenario
