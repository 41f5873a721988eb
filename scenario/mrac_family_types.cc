// The MRAC family of seeds 002-004 as controller types (docs/mrac_family.md):
//   mrac, cmrac        adapt/cmrac.h           state-feedback MRAC, composite MRAC (Lavretsky 2009)
//   vs_mrac, uv_mrac   adapt/sliding_mrac.h    variable-structure / unit-vector MRAC (Hsu)
//   smooth_sliding     adapt/sliding_mrac.h    the same with the averaging filter (SSC)
//   b_mrac, uvc        adapt/binary_mrac.h     binary MRAC, and its relay limit
// Each law is built on a linear design model taken from the scenario's linearization: the whole
// linear model, or, with `channels:`, one sub-model per channel (a subset of its states, inputs
// and outputs, as seed 004 designs heading and depth separately), flown side by side
// (adapt/parallel.h). Every law checks its assumptions when the scenario is checked, so a plant
// they do not hold for is refused (exit 2) with the assumption named, before anything flies.
//
//   controllers:
//     cmrac:
//       channels:                    # optional; default: one channel, the whole linear model
//         heading: {states: [psi, r], inputs: [tau_r], outputs: [psi],
//                   reference: {omega_n: 0.3, zeta: 1}, adaptation: {learning_rate: 10}}
//     vs:
//       type: vs_mrac
//       reference: [{num: [1], den: [1, 1]}]   # W_M per tracked output
//       adaptation: {delta: 0.1}
#include <algorithm>
#include <cmath>
#include <functional>

#include "adapt/binary_mrac.h"
#include "adapt/cmrac.h"
#include "adapt/parallel.h"
#include "adapt/sliding_mrac.h"
#include "core/error.h"
#include "scenario/builtin_types.h"
#include "scenario/internal.h"

namespace heliadapt::scenario {
namespace {

enum class FamilyLaw { kMrac, kCmrac, kSliding, kSmoothSliding, kBinary, kRelayLimit };

bool StateFeedback(FamilyLaw law) { return law == FamilyLaw::kMrac || law == FamilyLaw::kCmrac; }

/// `reference:` of a channel, read before the design model exists.
struct ReferenceSpec {
  double omega_n_rad_s = 0.0, zeta = 0.0;  ///< seed 004 eqs. 31-32 when omega_n > 0
  std::vector<std::vector<double>> A_r, B_r;  ///< else the matrices
  adapt::OutputReferenceModel output;         ///< W_M for the output-feedback laws
  ConfigLocation where;
};

struct ChannelSpec {
  std::string name;
  std::vector<std::string> states, inputs, outputs;  ///< empty: all of the linear model's
  ReferenceSpec reference;
  adapt::CmracOptions cmrac;
  adapt::SlidingMracOptions sliding;
  adapt::BinaryMracOptions binary;
  ConfigLocation where;
};

struct FamilyOptions : ControllerOptions {
  std::vector<ChannelSpec> channels;
};

const FamilyOptions& Options(const ControllerEntry& entry) { return static_cast<const FamilyOptions&>(*entry.options); }

std::vector<std::string> ReadNames(const ConfigNode& node, const std::string& key) {
  return node.Has(key) ? node.Get<std::vector<std::string>>(key) : std::vector<std::string>{};
}

std::vector<std::vector<double>> ReadRows(const ConfigNode& node, const std::string& key) {
  std::vector<std::vector<double>> rows;
  for (const ConfigNode& row : node.Child(key).Elements()) rows.push_back(row.As<std::vector<double>>());
  return rows;
}

Eigen::MatrixXd RowsToMatrix(const std::vector<std::vector<double>>& rows, int r, int c, const ConfigLocation& where,
                             const std::string& key) {
  if (static_cast<int>(rows.size()) != r) throw where.Error(key + " needs " + std::to_string(r) + " rows");
  Eigen::MatrixXd M(r, c);
  for (int i = 0; i < r; ++i) {
    if (static_cast<int>(rows[i].size()) != c) throw where.Error(key + " needs " + std::to_string(c) + " columns");
    for (int j = 0; j < c; ++j) M(i, j) = rows[i][j];
  }
  return M;
}

/// The sub-model of `full` on the channel's states, inputs and outputs. An output must be a
/// model output that does not depend on the states left out, or one of the kept states. The
/// coupling left out (A from the other states, B from the other inputs) is returned in *note.
linearize::LinearModel ChannelModel(const linearize::LinearModel& full, const ChannelSpec& channel, std::string* note) {
  auto indices = [&](const SignalLayout& layout, const std::vector<std::string>& names, const char* what) {
    std::vector<int> out;
    if (names.empty()) {
      for (std::size_t i = 0; i < layout.size(); ++i) out.push_back(static_cast<int>(i));
      return out;
    }
    for (const std::string& name : names) {
      const int index = layout.Find(name);
      if (index < 0) {
        throw channel.where.Error(std::string(what) + " '" + name + "' is not one of the linear model's (" +
                                  JoinNames(layout.Names()) + ")");
      }
      out.push_back(index);
    }
    return out;
  };
  const std::vector<int> xs = indices(full.states, channel.states, "state");
  const std::vector<int> us = indices(full.inputs, channel.inputs, "input");
  linearize::LinearModel model;
  const int n = static_cast<int>(xs.size()), m = static_cast<int>(us.size());
  model.states = full.states.Subset(xs);
  model.inputs = full.inputs.Subset(us);
  model.A.resize(n, n);
  model.B.resize(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) model.A(i, j) = full.A(xs[i], xs[j]);
    for (int j = 0; j < m; ++j) model.B(i, j) = full.B(xs[i], us[j]);
  }
  model.x0 = full.x0.size() == full.num_states() ? Eigen::VectorXd(full.x0(xs)) : Eigen::VectorXd::Zero(n);
  model.u0 = full.u0.size() == full.num_inputs() ? Eigen::VectorXd(full.u0(us)) : Eigen::VectorXd::Zero(m);
  const std::vector<std::string> outputs = channel.outputs.empty() ? full.outputs.Names() : channel.outputs;
  std::vector<SignalInfo> output_info;
  model.C = Eigen::MatrixXd::Zero(static_cast<int>(outputs.size()), n);
  model.D = Eigen::MatrixXd::Zero(static_cast<int>(outputs.size()), m);
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const int row = full.outputs.Find(outputs[k]);
    if (row >= 0) {
      Eigen::RowVectorXd rest = full.C.row(row);
      for (int j = 0; j < n; ++j) model.C(static_cast<int>(k), j) = full.C(row, xs[j]), rest[xs[j]] = 0.0;
      if (rest.norm() > 1e-12 * (1.0 + full.C.row(row).norm())) {
        throw channel.where.Error("output '" + outputs[k] + "' depends on states outside the channel's states");
      }
      output_info.push_back(full.outputs[static_cast<std::size_t>(row)]);
    } else if (const int state = model.states.Find(outputs[k]); state >= 0) {
      model.C(static_cast<int>(k), state) = 1.0;
      output_info.push_back(model.states[static_cast<std::size_t>(state)]);
    } else {
      throw channel.where.Error("output '" + outputs[k] + "' is neither a linear-model output nor a channel state");
    }
  }
  model.outputs = SignalLayout(output_info);
  double coupling = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < full.num_states(); ++j)
      if (std::find(xs.begin(), xs.end(), j) == xs.end()) coupling = std::max(coupling, std::abs(full.A(xs[i], j)));
    for (int j = 0; j < full.num_inputs(); ++j)
      if (std::find(us.begin(), us.end(), j) == us.end()) coupling = std::max(coupling, std::abs(full.B(xs[i], j)));
  }
  *note = "n = " + std::to_string(n) + ", m = " + std::to_string(m) + ", largest coupling left out " +
          (coupling == 0.0 ? std::string("0") : Fixed(coupling, 6));
  return model;
}

adapt::StateReferenceModel ResolveStateReference(const ReferenceSpec& spec, const linearize::LinearModel& model) {
  if (spec.omega_n_rad_s > 0.0) {
    try {
      return adapt::SecondOrderChainReference(model, spec.omega_n_rad_s, spec.zeta);
    } catch (const InputError& error) {
      throw spec.where.Error(error.problem());
    }
  }
  const int n = model.num_states(), m = model.num_inputs();
  adapt::StateReferenceModel ref{RowsToMatrix(spec.A_r, n, n, spec.where, "A_r"),
                                 RowsToMatrix(spec.B_r, n, m, spec.where, "B_r")};
  if (const std::string problem = ref.Validate(n, m); !problem.empty()) throw spec.where.Error(problem);
  return ref;
}

/// Re-raises an InputError of a law's constructor at the configuration entry it was built from.
template <typename Make>
auto AtLocation(const ConfigLocation& where, Make make) {
  try {
    return make();
  } catch (const InputError& error) {
    throw where.Error(error.key().empty() ? error.problem() : error.key() + ": " + error.problem());
  }
}

class MracFamilyType final : public ControllerType {
 public:
  MracFamilyType(std::string name, std::string description, FamilyLaw law)
      : name_(std::move(name)), description_(std::move(description)), law_(law) {}
  std::string name() const override { return name_; }
  std::string description() const override { return description_; }

  std::shared_ptr<const ControllerOptions> ReadOptions(const ConfigNode& node, const ReadContext& context,
                                                       ControllerEntry* entry) const override {
    auto options = std::make_shared<FamilyOptions>();
    if (const auto channels = node.OptionalChild("channels")) {
      for (const std::string& name : channels->Keys())
        options->channels.push_back(ReadChannel(channels->Child(name), name, context));
      if (options->channels.empty()) throw node.Error("channels", "needs at least one channel");
    } else {
      options->channels.push_back(ReadChannel(node, entry->name, context));
    }
    return options;
  }

  std::vector<std::string> TrackedOutputs(const ControllerEntry& entry, const ReadContext& context) const override {
    std::vector<std::string> tracked;
    for (const ChannelSpec& channel : Options(entry).channels) {
      const auto& names = channel.outputs.empty() ? context.linear_output_names : channel.outputs;
      tracked.insert(tracked.end(), names.begin(), names.end());
    }
    return tracked;
  }

  std::vector<std::string> Check(const ControllerEntry& entry, const DesignContext& context) const override {
    if (context.points.size() > 1) {
      throw entry.location.Error("'" + name_ + "' flies one design point: a trim schedule is not supported");
    }
    std::vector<std::string> tracked;
    for (const ChannelSpec& channel : Options(entry).channels) {
      std::string note;
      const linearize::LinearModel model = ChannelModel(context.operating().linear.model, channel, &note);
      MakeLaw(channel, model, context);  // the law's assumptions, refused here with exit 2
      for (const std::string& name : model.outputs.Names()) tracked.push_back(name);
    }
    return tracked;
  }

  ControllerDesign Design(const ControllerEntry& entry, const DesignContext& context) const override {
    ControllerDesign design;
    design.name = entry.name;
    design.ok = true;
    design.summary = entry.name + ": " + name_ + " on the linear design model";
    for (const ChannelSpec& channel : Options(entry).channels) {
      std::string note;
      ChannelModel(context.operating().linear.model, channel, &note);
      design.summary += "; " + channel.name + " (" + note + ")";
    }
    return design;
  }

  void CheckGainFile(const ControllerEntry& entry, const design::GainFile& /*file*/, const DesignContext& /*context*/,
                     const std::string& label) const override {
    throw InputError(label, 0, "", "controller '" + entry.name + "' (type " + name_ +
                                       ") has no gain file: it adapts from its options");
  }

  BuiltController Build(const ControllerEntry& entry, const ControllerDesign& /*design*/,
                        const DesignContext& context) const override {
    const FamilyOptions& options = Options(entry);
    BuiltController built;
    std::vector<adapt::ParallelController::Channel> channels;
    for (const ChannelSpec& channel : options.channels) {
      std::string note;
      const linearize::LinearModel model = ChannelModel(context.operating().linear.model, channel, &note);
      adapt::ParallelController::Channel c;
      c.controller = MakeLaw(channel, model, context);
      for (const std::string& input : model.inputs.Names()) c.inputs.push_back(context.design_plant->inputs().Find(input));
      channels.push_back(std::move(c));
    }
    if (channels.size() == 1) {
      built.controller = std::move(channels.front().controller);
    } else {
      built.controller = AtLocation(entry.location, [&]() -> std::unique_ptr<adapt::Controller> {
        return std::make_unique<adapt::ParallelController>(name_, std::move(channels), context.operating().u0);
      });
    }
    return built;
  }

 private:
  ChannelSpec ReadChannel(const ConfigNode& node, const std::string& name, const ReadContext& context) const {
    ChannelSpec channel;
    channel.name = name;
    channel.where = node.Location();
    channel.states = ReadNames(node, "states");
    channel.inputs = ReadNames(node, "inputs");
    channel.outputs = ReadNames(node, "outputs");
    const ConfigNode reference = node.Child("reference");
    channel.reference.where = reference.Location();
    if (StateFeedback(law_)) {
      if (reference.Has("omega_n") || reference.Has("zeta")) {
        channel.reference.omega_n_rad_s = reference.GetInRange("omega_n", 1e-9, 1e9, "natural frequency, rad/s");
        channel.reference.zeta = reference.GetInRange("zeta", 1e-9, 1e3, "damping ratio");
      } else {
        channel.reference.A_r = ReadRows(reference, "A_r");
        channel.reference.B_r = ReadRows(reference, "B_r");
      }
    } else {
      const std::size_t m = channel.outputs.empty() ? context.linear_output_names.size() : channel.outputs.size();
      channel.reference.output = adapt::ReadOutputReferenceModel(reference, static_cast<int>(m));
    }
    const ConfigNode adaptation = node.Child("adaptation");
    const double rate = context.controller_rate_hz;
    switch (law_) {
      case FamilyLaw::kMrac: channel.cmrac = adapt::ReadCmracOptions(adaptation, adapt::CmracLaw::kMrac, rate); break;
      case FamilyLaw::kCmrac:
        channel.cmrac = adapt::ReadCmracOptions(adaptation, adapt::CmracLaw::kComposite, rate);
        break;
      case FamilyLaw::kSliding:
      case FamilyLaw::kSmoothSliding:
        channel.sliding = adapt::ReadSlidingMracOptions(adaptation, rate);
        if (law_ == FamilyLaw::kSmoothSliding) channel.sliding.smooth = true;
        break;
      case FamilyLaw::kBinary:
      case FamilyLaw::kRelayLimit:
        channel.binary = adapt::ReadBinaryMracOptions(adaptation, rate);
        if (law_ == FamilyLaw::kRelayLimit) channel.binary.relay_limit = true;
        break;
    }
    return channel;
  }

  std::unique_ptr<adapt::Controller> MakeLaw(const ChannelSpec& channel, const linearize::LinearModel& model,
                                             const DesignContext& context) const {
    // What Update() receives is what the simulated plant measures (its outputs, or every state
    // with simulation.measure: states), not necessarily the design plant's outputs.
    const adapt::PlantInterface plant{context.measured, context.design_plant->inputs(), context.operating().u0};
    return AtLocation(channel.where, [&]() -> std::unique_ptr<adapt::Controller> {
      switch (law_) {
        case FamilyLaw::kMrac:
        case FamilyLaw::kCmrac:
          return std::make_unique<adapt::CmracController>(channel.cmrac, model,
                                                          ResolveStateReference(channel.reference, model), plant);
        case FamilyLaw::kSliding:
        case FamilyLaw::kSmoothSliding:
          return std::make_unique<adapt::SlidingMracController>(channel.sliding, model, channel.reference.output, plant);
        case FamilyLaw::kBinary:
        case FamilyLaw::kRelayLimit:
          return std::make_unique<adapt::BinaryMracController>(channel.binary, model, channel.reference.output, plant);
      }
      HELIADAPT_CHECK(false, "MakeLaw: unknown law");
      return nullptr;
    });
  }

  std::string name_, description_;
  FamilyLaw law_;
};

}  // namespace

void RegisterMracFamilyControllerTypes(const std::function<void(std::shared_ptr<const ControllerType>)>& add) {
  add(std::make_shared<MracFamilyType>("mrac", "seed 004: state-feedback MRAC (eq. 20)", FamilyLaw::kMrac));
  add(std::make_shared<MracFamilyType>("cmrac", "seed 004: composite MRAC (Lavretsky 2009)", FamilyLaw::kCmrac));
  add(std::make_shared<MracFamilyType>("vs_mrac", "seeds 002-003: variable-structure MRAC (unit-vector when MIMO)",
                                       FamilyLaw::kSliding));
  add(std::make_shared<MracFamilyType>("uv_mrac", "seed 003: unit-vector MRAC (MIMO VS-MRAC)", FamilyLaw::kSliding));
  add(std::make_shared<MracFamilyType>("smooth_sliding", "seed 003: VS-MRAC with the averaging filter (SSC)",
                                       FamilyLaw::kSmoothSliding));
  add(std::make_shared<MracFamilyType>("b_mrac", "seed 003: binary MRAC (projection onto a sphere)", FamilyLaw::kBinary));
  add(std::make_shared<MracFamilyType>("uvc", "seed 003: the relay limit of B-MRAC", FamilyLaw::kRelayLimit));
}

}  // namespace heliadapt::scenario
