#include "adapt/parallel.h"

#include <cmath>
#include <utility>

#include "core/error.h"

namespace heliadapt::adapt {

ParallelController::ParallelController(std::string name, std::vector<Channel> channels, Eigen::VectorXd u0)
    : name_(std::move(name)), channels_(std::move(channels)), u0_(std::move(u0)) {
  std::vector<bool> driven(u0_.size(), false);
  std::vector<SignalInfo> commanded;
  int offset = 0;
  for (const Channel& channel : channels_) {
    HELIADAPT_CHECK(channel.controller != nullptr, "ParallelController: a channel without a controller");
    for (int index : channel.inputs) {
      if (index < 0 || index >= u0_.size()) throw InputError("", 0, name_, "an input index outside the plant's inputs");
      if (driven[index]) throw InputError("", 0, name_, "two channels drive the same plant input");
      driven[index] = true;
    }
    const SignalLayout& layout = channel.controller->commanded_outputs();
    for (std::size_t i = 0; i < layout.size(); ++i) commanded.push_back(layout[i]);
    offsets_.push_back(offset);
    offset += static_cast<int>(layout.size());
    commands_.push_back(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(layout.size())));
    outputs_.push_back(u0_);
  }
  commanded_ = SignalLayout(commanded);
}

int ParallelController::num_parameters() const {
  int sum = 0;
  for (const Channel& channel : channels_) sum += channel.controller->num_parameters();
  return sum;
}

int ParallelController::num_filter_states() const {
  int sum = 0;
  for (const Channel& channel : channels_) sum += channel.controller->num_filter_states();
  return sum;
}

void ParallelController::Reset() {
  for (Channel& channel : channels_) channel.controller->Reset();
}

void ParallelController::Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
                                Eigen::VectorXd* u) {
  HELIADAPT_CHECK(command.size() == static_cast<Eigen::Index>(commanded_.size()), "ParallelController: commands");
  if (u->size() != u0_.size()) u->resize(u0_.size());
  *u = u0_;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    commands_[c] = command.segment(offsets_[c], commands_[c].size());
    channels_[c].controller->Update(t_s, dt_s, y, commands_[c], &outputs_[c]);
    for (int index : channels_[c].inputs) (*u)[index] = outputs_[c][index];
  }
}

void ParallelController::SetInputLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  for (Channel& channel : channels_) channel.controller->SetInputLimits(lower, upper);
}

void ParallelController::ObserveAppliedInput(const Eigen::VectorXd& commanded, const Eigen::VectorXd& applied) {
  for (Channel& channel : channels_) channel.controller->ObserveAppliedInput(commanded, applied);
}

void ParallelController::SetAdaptation(bool enabled) {
  for (Channel& channel : channels_) channel.controller->SetAdaptation(enabled);
}

void ParallelController::SetAdaptationWeight(double weight) {
  for (Channel& channel : channels_) channel.controller->SetAdaptationWeight(weight);
}

bool ParallelController::adaptive() const {
  for (const Channel& channel : channels_) {
    if (channel.controller->adaptive()) return true;
  }
  return false;
}

Eigen::VectorXd ParallelController::Concatenate(Eigen::VectorXd (Controller::*signal)() const) const {
  Eigen::VectorXd out(static_cast<Eigen::Index>(commanded_.size()));
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    const Eigen::VectorXd part = ((*channels_[c].controller).*signal)();
    if (part.size() != commands_[c].size()) return {};
    out.segment(offsets_[c], part.size()) = part;
  }
  return out;
}

Eigen::VectorXd ParallelController::ReferenceOutputs() const { return Concatenate(&Controller::ReferenceOutputs); }

Eigen::VectorXd ParallelController::TrackedOutputs() const { return Concatenate(&Controller::TrackedOutputs); }

double ParallelController::ParameterNorm() const {
  double sum = 0.0;
  for (const Channel& channel : channels_) sum += std::pow(channel.controller->ParameterNorm(), 2);
  return std::sqrt(sum);
}

nlohmann::json ParallelController::ParametersJson() const {
  nlohmann::json channels = nlohmann::json::array();
  for (const Channel& channel : channels_) channels.push_back(channel.controller->ParametersJson());
  return {{"kind", name_}, {"channels", channels}};
}

}  // namespace heliadapt::adapt
