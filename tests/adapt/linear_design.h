#pragma once
// A linearize::LinearModel from (A, B, C) with generated names (states x1.., inputs u1..,
// outputs y1..) and a zero operating point, and the PlantInterface that measures exactly the
// outputs: the design side of the output-feedback law tests.

#include <string>

#include <Eigen/Core>

#include "adapt/model_reference.h"
#include "linearize/linear_model.h"

namespace heliadapt::adapt::testing {

inline linearize::LinearModel LinearDesign(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C) {
  linearize::LinearModel model;
  model.A = A;
  model.B = B;
  model.C = C;
  model.D = Eigen::MatrixXd::Zero(C.rows(), B.cols());
  std::vector<SignalInfo> states, inputs, outputs;
  for (Eigen::Index i = 0; i < A.rows(); ++i) states.push_back({"x" + std::to_string(i + 1), "1", "state"});
  for (Eigen::Index i = 0; i < B.cols(); ++i) inputs.push_back({"u" + std::to_string(i + 1), "1", "input"});
  for (Eigen::Index i = 0; i < C.rows(); ++i) outputs.push_back({"y" + std::to_string(i + 1), "1", "output"});
  model.states = SignalLayout(states);
  model.inputs = SignalLayout(inputs);
  model.outputs = SignalLayout(outputs);
  model.x0 = Eigen::VectorXd::Zero(A.rows());
  model.u0 = Eigen::VectorXd::Zero(B.cols());
  return model;
}

/// The plant measures the design's outputs (y1..) and nothing else.
inline PlantInterface OutputsOnly(const linearize::LinearModel& design) {
  return {design.outputs, design.inputs, Eigen::VectorXd::Zero(design.num_inputs())};
}

}  // namespace heliadapt::adapt::testing
