#include "sim/measurement.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "heli_model/attitude.h"

namespace heliadapt::sim {

double UnwrapAngle(double psi, double previous) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return psi + kTwoPi * std::round((previous - psi) / kTwoPi);
}

DesignCoordinatesController::DesignCoordinatesController(std::unique_ptr<adapt::Controller> inner,
                                                         DesignMeasurementSpec spec)
    : ControllerDecorator(std::move(inner)), spec_(std::move(spec)) {
  const int n = static_cast<int>(spec_.design_states.size());
  HELIADAPT_CHECK(spec_.xi0.size() == n, "xi0 needs one entry per design state");
  HELIADAPT_CHECK(spec_.C_d.cols() == n, "C_d must have one column per design state");
  HELIADAPT_CHECK(spec_.M_t.cols() == spec_.C_d.rows(), "M_t must have one column per row of C_d");
  HELIADAPT_CHECK(spec_.M_t.rows() == static_cast<Eigen::Index>(spec_.tracked.size()), "M_t rows = tracked outputs");
  const SignalLayout& Y = spec_.plant_outputs;
  e0_ = Y.Find("e0");
  const bool quaternion = e0_ >= 0 && Y.Find("e1") == e0_ + 1 && Y.Find("e2") == e0_ + 2 && Y.Find("e3") == e0_ + 3;
  source_.assign(n, kUnmeasured);
  for (int k = 0; k < n; ++k) {
    const std::string& name = spec_.design_states[k].name;
    const int j = Y.Find(name);
    if (j >= 0) {
      source_[k] = j;
    } else if ((name == "phi" || name == "theta" || name == "psi") && quaternion) {
      source_[k] = name == "phi" ? kPhi : (name == "theta" ? kTheta : kPsi);
      any_euler_ = true;
      if (name == "psi") psi_index_ = k;
    } else {
      if (spec_.C_d.col(k).cwiseAbs().maxCoeff() > 0.0) {
        throw InputError("", 0, "controllers." + inner_->name(),
                         "the controller feeds back design state '" + name +
                             "', which the simulated plant does not measure (measured: " + [&] {
                               std::string list;
                               for (const auto& s : Y.Names()) list += (list.empty() ? "" : ", ") + s;
                               return list;
                             }() + ")");
      }
      unmeasured_.push_back(name);
    }
  }
  xi_ = spec_.xi0;
  y_design_ = spec_.C_d * xi_;
  z_ = spec_.M_t * y_design_;
}

void DesignCoordinatesController::Reset() {
  inner_->Reset();
  have_psi_ = false;
  xi_ = spec_.xi0;
  y_design_.noalias() = spec_.C_d * xi_;
  z_.noalias() = spec_.M_t * y_design_;
}

void DesignCoordinatesController::Rebuild(const Eigen::VectorXd& y) {
  const int n = static_cast<int>(source_.size());
  for (int k = 0; k < n; ++k) {
    if (source_[k] >= 0) xi_[k] = y[source_[k]];
  }
  if (any_euler_) {
    double angles[3];
    model::QuaternionToEuler(y.data() + e0_, angles);
    if (psi_index_ >= 0) {
      angles[2] = UnwrapAngle(angles[2], have_psi_ ? psi_previous_ : spec_.xi0[psi_index_]);
      have_psi_ = true;
      psi_previous_ = angles[2];
    }
    for (int k = 0; k < n; ++k) {
      if (source_[k] <= kPhi && source_[k] >= kPsi) xi_[k] = angles[kPhi - source_[k]];
    }
  }
  y_design_.noalias() = spec_.C_d * xi_;
  z_.noalias() = spec_.M_t * y_design_;
}

void DesignCoordinatesController::Update(double t_s, double dt_s, const Eigen::VectorXd& y,
                                         const Eigen::VectorXd& command, Eigen::VectorXd* u) {
  Rebuild(y);
  inner_->Update(t_s, dt_s, y_design_, command, u);
}

}  // namespace heliadapt::sim
