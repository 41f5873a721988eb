#pragma once
// From what the nonlinear plant measures to what a linear design expects (issue 7).
//
// A controller is designed on a linear model in linearization coordinates xi (linearize/
// coordinates.h: Euler angles phi, theta, psi in place of the quaternion e0..e3, position and
// fuel dropped where they do not feed back), while the simulated plant measures its outputs Y
// (the helicopter's quaternion, velocities, rates, position, rotor speed; paper eq. 5). The
// adapter below rebuilds the design coordinates from Y at every controller sample,
//   xi_k = Y[j]                       for a design state the plant measures directly,
//   (phi, theta, psi) = Euler(e0..e3)  from the measured quaternion (ZYX, body to NED),
//   xi_k = xi0_k                       for a design state nobody measures (allowed only when the
//                                      controller's input does not depend on it),
// with psi unwrapped continuously (a turn winds past +-180 deg), and hands the inner controller
//   y_design = C_d xi   (C_d: the linear model's C for output feedback, I for full state).
// It also exposes the tracked outputs z = M_t y_design for traces and metrics.
// Update() allocates nothing.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "adapt/controller.h"
#include "core/signals.h"

namespace heliadapt::sim {

struct DesignMeasurementSpec {
  SignalLayout plant_outputs;   ///< the simulated plant's measured outputs Y
  SignalLayout design_states;   ///< xi, the linear model's states
  Eigen::VectorXd xi0;          ///< design states at the trim (used for unmeasured ones)
  Eigen::MatrixXd C_d;          ///< rows: the inner controller's measurement vector, over xi
  SignalLayout tracked;         ///< names of the tracked outputs z
  Eigen::MatrixXd M_t;          ///< z = M_t y_design (tracked x rows of C_d)
};

/// Wraps `inner` (which expects y_design, C_d.rows() entries, as its "plant outputs").
/// Throws InputError (key "controllers.<name>") when the inner controller would need a design
/// state that the plant does not measure.
class DesignCoordinatesController : public adapt::ControllerDecorator {
 public:
  DesignCoordinatesController(std::unique_ptr<adapt::Controller> inner, DesignMeasurementSpec spec);

  void Reset() override;
  void Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
              Eigen::VectorXd* u) override;
  Eigen::VectorXd TrackedOutputs() const override { return z_; }

  /// Design states the plant does not measure (held at their trim values).
  const std::vector<std::string>& unmeasured_states() const { return unmeasured_; }

 private:
  void Rebuild(const Eigen::VectorXd& y);

  DesignMeasurementSpec spec_;
  static constexpr int kPhi = -1, kTheta = -2, kPsi = -3, kUnmeasured = -10;
  std::vector<int> source_;  ///< plant output index per design state, or kPhi..kPsi, kUnmeasured
  int e0_ = -1;              ///< plant output index of e0
  int psi_index_ = -1;       ///< design index of psi (-1: none)
  bool any_euler_ = false;
  bool have_psi_ = false;
  double psi_previous_ = 0.0;
  std::vector<std::string> unmeasured_;
  Eigen::VectorXd xi_, y_design_, z_;
};

/// The angle psi + 2 pi k nearest to `previous`.
double UnwrapAngle(double psi, double previous);

}  // namespace heliadapt::sim
