#pragma once
// Shared helpers of the helicopter tests: loading the default model, a hand trim by Newton's
// method on central differences (independent of trim/, which is another stage), and RK4.

#include <cmath>
#include <functional>

#include <Eigen/Dense>

#include "heli_model/attitude.h"
#include "heli_model/helicopter.h"
#include "tests/support/cli_runner.h"

namespace heliadapt::testing {

inline model::Helicopter LoadXcell(const std::vector<model::ParameterPerturbation>& perturbations = {},
                                   model::HelicopterOptions options = {}) {
  return model::Helicopter::FromFile(SourcePath("heli_model/params/xcell60.yaml"), perturbations,
                                     options);
}

/// Quaternion (body to NED) of Euler angles roll phi, pitch theta, yaw psi (3-2-1), rad.
inline Eigen::Vector4d QuaternionFromEuler(double phi, double theta, double psi) {
  Eigen::Vector4d e;
  model::EulerToQuaternion(phi, theta, psi, e.data());
  return e;
}

/// Body-to-NED rotation of a unit quaternion.
inline Eigen::Matrix3d RotationOf(const Eigen::Vector4d& e) {
  return Eigen::Quaterniond(e[0], e[1], e[2], e[3]).toRotationMatrix();
}

/// A steady level flight at NED velocity (V, 0, 0), yaw 0, rotor at Omega_nom, found by
/// Newton's method (central differences) on 11 unknowns [phi, theta, U(5), a1, b1, a1_fb,
/// b1_fb] for the 11 equations udot..rdot, Omegadot, flapping rates = 0.
struct HandTrim {
  Eigen::VectorXd x, u;
  double residual = INFINITY;
};

inline Eigen::VectorXd HandTrimState(const model::Helicopter& heli, const Eigen::VectorXd& z,
                                     double speed_m_s, Eigen::VectorXd* u) {
  Eigen::VectorXd x = heli.NominalState();
  const Eigen::Vector4d e = QuaternionFromEuler(z[0], z[1], 0.0);
  x.head(4) = e;
  x.segment(4, 3) = RotationOf(e).transpose() * Eigen::Vector3d(speed_m_s, 0, 0);
  x.segment(14, 4) = z.segment(7, 4);
  *u = z.segment(2, 5);
  return x;
}

inline Eigen::VectorXd HandTrimResidual(const model::Helicopter& heli, const Eigen::VectorXd& z,
                                        double speed_m_s) {
  Eigen::VectorXd u;
  const Eigen::VectorXd x = HandTrimState(heli, z, speed_m_s, &u);
  Eigen::VectorXd xdot(x.size());
  heli.Derivatives(x.data(), u.data(), xdot.data());
  const int rows[11] = {4, 5, 6, 7, 8, 9, 13, 14, 15, 16, 17};
  Eigen::VectorXd r(11);
  for (int i = 0; i < 11; ++i) r[i] = xdot[rows[i]];
  return r;
}

inline HandTrim SolveHandTrim(const model::Helicopter& heli, double speed_m_s) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(11);
  z.segment(2, 5) = heli.NominalInput();
  for (int iteration = 0; iteration < 60; ++iteration) {
    const Eigen::VectorXd r = HandTrimResidual(heli, z, speed_m_s);
    Eigen::MatrixXd J(11, 11);
    for (int j = 0; j < 11; ++j) {
      Eigen::VectorXd zp = z, zm = z;
      zp[j] += 1e-6;
      zm[j] -= 1e-6;
      J.col(j) = (HandTrimResidual(heli, zp, speed_m_s) - HandTrimResidual(heli, zm, speed_m_s)) / 2e-6;
    }
    const Eigen::VectorXd step = J.colPivHouseholderQr().solve(-r);
    z += step;
    if (step.norm() < 1e-13) break;
  }
  HandTrim trim;
  trim.x = HandTrimState(heli, z, speed_m_s, &trim.u);
  trim.residual = HandTrimResidual(heli, z, speed_m_s).norm();
  return trim;
}

/// One classical Runge-Kutta step of xdot = f(x, u).
inline Eigen::VectorXd Rk4Step(const model::Helicopter& heli, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& u, double dt) {
  auto f = [&](const Eigen::VectorXd& state) {
    Eigen::VectorXd xdot(state.size());
    heli.Derivatives(state.data(), u.data(), xdot.data());
    return xdot;
  };
  const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2),
                        k4 = f(x + dt * k3);
  return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace heliadapt::testing
