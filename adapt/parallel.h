#pragma once
// Several controllers side by side on disjoint plant inputs, as one adapt::Controller: seed 004
// runs one law per channel (heading on tau_r, depth on tau_w), each designed on its own
// decoupled model. Every child receives the plant outputs and its own slice of the commands;
// the plant input is u0 with each child's inputs taken from that child's output.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "adapt/controller.h"

namespace heliadapt::adapt {

class ParallelController final : public Controller {
 public:
  struct Channel {
    std::unique_ptr<Controller> controller;
    std::vector<int> inputs;  ///< the plant inputs this child drives (disjoint from the others')
  };
  /// `u0`: every plant input's value when no child drives it. Throws InputError when two
  /// children drive the same input or an index is outside u0.
  ParallelController(std::string name, std::vector<Channel> channels, Eigen::VectorXd u0);

  std::string name() const override { return name_; }
  /// The children's commanded outputs, in order.
  const SignalLayout& commanded_outputs() const override { return commanded_; }
  int num_parameters() const override;
  int num_filter_states() const override;
  void Reset() override;
  void Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
              Eigen::VectorXd* u) override;
  /// Forwarded to every child (each reads its own inputs' entries).
  void SetInputLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) override;
  void ObserveAppliedInput(const Eigen::VectorXd& commanded, const Eigen::VectorXd& applied) override;
  void SetAdaptation(bool enabled) override;
  void SetAdaptationWeight(double weight) override;
  bool adaptive() const override;
  /// Concatenated in command order; empty when a child reports none.
  Eigen::VectorXd ReferenceOutputs() const override;
  Eigen::VectorXd TrackedOutputs() const override;
  double ParameterNorm() const override;
  nlohmann::json ParametersJson() const override;

  Controller& child(int i) { return *channels_[i].controller; }

 private:
  Eigen::VectorXd Concatenate(Eigen::VectorXd (Controller::*signal)() const) const;

  std::string name_;
  std::vector<Channel> channels_;
  Eigen::VectorXd u0_;
  SignalLayout commanded_;
  std::vector<int> offsets_;
  std::vector<Eigen::VectorXd> commands_, outputs_;
};

}  // namespace heliadapt::adapt
