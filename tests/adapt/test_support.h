#pragma once
// Shared fixtures of the adapt tests: a coupled 2 x 2 linear plant with a hand-derived Bezout
// solution, square-wave commands, trace error measures and an allocation counter.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "adapt/gains.h"
#include "sim/commands.h"
#include "sim/trace.h"
#include "tests/adapt/linear_plant.h"
#include "tests/support/allocation_counter.h"

namespace heliadapt::adapt::testing {

/// Two channels w = M u (M = [1 0.4; -0.3 1]) into y1 = (s+3)/(s(s+1)) w1 and
/// y2 = (s+4)/((s+1)(s+2)) w2, in observable form with the outputs as the first two states
/// (x = [y1, y2, x3, x4]); B scaled by b_scale, input disturbance d0 (eq. 18).
LinearTestModel CoupledTestPlant(double b_scale, const Eigen::Vector2d& d0);
Eigen::Matrix2d CouplingMatrix();

/// Eq. 22 for that plant with nu = 2, r_q = s + 5, H_p = diag(1/(s+2), 1/(s+3)), by hand:
/// per channel (K_0, C_1, D_0, D_1) = (1, 2, -10, -6) and (1, 1, -13, -5) (docs/adapt.md shows
/// the coefficient matching), then K_0 = M^-1, C_1 = M^-1 diag(2, 1) M, D_j = M^-1 diag(...);
/// K_p = M.
PolePlacementGains HandBezoutGains();

/// Gains of the right sizes for counting tests: K_0 = I, D_0 = -I, the rest zero.
PolePlacementGains DiagonalGains(int m, int nu);
SignalLayout Names(int m);

/// Each named signal switches every hold_s seconds through its own list of levels.
sim::CommandSet SquareWave(const std::vector<std::string>& names, double duration_s, double hold_s);
/// x1 and x2 switching every 5 s.
sim::CommandSet SquareWaveCommands(double duration_s);

/// RMS of column `a` minus column `b` over rows with t in [t0, t1) (a command switching at
/// t1 is not counted).
double ErrorRms(const sim::TraceTable& trace, const std::string& a, const std::string& b, double t0, double t1);

using heliadapt::testing::AllocationCount;  // tests/support/allocation_counter.h

}  // namespace heliadapt::adapt::testing
