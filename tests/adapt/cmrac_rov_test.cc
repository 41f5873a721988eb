// Seed 004's section 5 on the AMC ROV (6-DOF model, heli_model/amc_rov.h), MRAC against CMRAC
// in a test-local closed loop (tests/adapt/cmrac_rov.h), at the paper's learning rates.
//
// What the paper does not give is CHOSEN (tests/adapt/cmrac_rov.h RovLawOptions, and here):
//   - Tables 4, 6 command profile ("a simple command signal of 400s"): heading 30 deg for
//     t < 200 s then 0; depth 1 m for t < 200 s then 0.5 m; start at rest at the surface.
//   - Tables 7, 8: start at rest at 1.5 m, command 1.5 m, the 800 s learning period of section
//     5.1.2, then the 10 N downward impact for 1 s (Table 7) or the 80 % loss of vertical
//     thrust (Table 8); "settled" means |depth - 1.5| < 0.01 m and |tau_w - final| < 0.05 N
//     from then on (the paper's thresholds for the control signal are not given).
//   - Controller and RK4 plant step 1 ms (the paper's Simulink solver is not given).
// The paper's figures are printed next to ours; the assertions are the paper's claims (CMRAC's
// errors smaller than MRAC's, both improving with the learning rate), and the ratios are
// printed: they are measured, not fitted.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/adapt/cmrac_rov.h"

namespace heliadapt::adapt {
namespace {

using testing::RovResult;
using testing::RovScenario;
using testing::RunRov;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

RovScenario InitialOperation() {
  RovScenario s;
  s.duration_s = 400.0;
  s.heading_command_rad = [](double t) { return t < 200.0 ? 30.0 * kDeg : 0.0; };
  s.depth_command_m = [](double t) { return t < 200.0 ? 1.0 : 0.5; };
  return s;
}

// Table 4 (u = 0 m/s): psi_e rms, r_e rms, psi_e max, d_e rms, w_e rms, d_e max per learning
// rate, MRAC then CMRAC.
struct PaperRow {
  double psi_rms, r_rms, psi_max, d_rms, w_rms, d_max;
};
constexpr PaperRow kTable4[3][2] = {
    {{0.836543, 0.220118, 4.973075, 0.0705, 0.022432, 0.477399}, {0.259213, 0.023329, 3.348591, 0.003212, 0.000277, 0.415807}},
    {{0.114131, 0.079061, 1.24143, 0.010007, 0.008428, 0.083731}, {0.00673, 0.002144, 0.665549, 0.000087, 0.00005, 0.074056}},
    {{0.012856, 0.029858, 0.212608, 0.001062, 0.002943, 0.009695}, {0.000175, 0.000243, 0.08163, 0.000002, 0.00001, 0.008283}}};
// Table 6: tau_r rms, tau_r max, tau_w rms, tau_w max per learning rate, MRAC then CMRAC.
constexpr double kTable6[3][2][4] = {{{0.008432, 0.039357, 2.162904, 6.680641}, {0.008822, 0.040294, 2.111423, 6.452177}},
                                     {{0.008350, 0.047701, 2.168059, 9.239823}, {0.013139, 0.051586, 2.340919, 8.630128}},
                                     {{0.007844, 0.065525, 2.149274, 11.679424}, {0.017548, 0.061448, 2.609471, 10.035248}}};

TEST(CmracRovTest, Table4And6InitialOperation) {
  const double gammas[3] = {1.0, 10.0, 100.0};
  RovResult results[3][2];
  for (int g = 0; g < 3; ++g) {
    results[g][0] = RunRov(CmracLaw::kMrac, gammas[g], InitialOperation());
    results[g][1] = RunRov(CmracLaw::kComposite, gammas[g], InitialOperation());
  }
  std::printf("[table4] gamma law   psi_e_rms(deg) r_e_rms(deg/s) psi_e_max(deg) d_e_rms(m) w_e_rms(m/s) d_e_max(m)  "
              "[paper]\n");
  for (int g = 0; g < 3; ++g) {
    for (int l = 0; l < 2; ++l) {
      const RovResult& r = results[g][l];
      const PaperRow& p = kTable4[g][l];
      std::printf("[table4] %5.0f %-5s %.6f %.6f %.6f %.6f %.6f %.6f  [%.6f %.6f %.6f %.6f %.6f %.6f]\n", gammas[g],
                  l ? "cmrac" : "mrac", r.psi_e_deg.rms(), r.r_e_deg_s.rms(), r.psi_e_deg.max_abs, r.d_e_m.rms(),
                  r.w_e_m_s.rms(), r.d_e_m.max_abs, p.psi_rms, p.r_rms, p.psi_max, p.d_rms, p.w_rms, p.d_max);
    }
  }
  for (int g = 0; g < 3; ++g) {
    const RovResult &m = results[g][0], &c = results[g][1];
    std::printf("[table4] gamma %3.0f MRAC/CMRAC: psi_e_rms %.2f (paper %.2f), d_e_rms %.2f (paper %.2f), "
                "r_e_rms %.2f (paper %.2f), w_e_rms %.2f (paper %.2f)\n",
                gammas[g], m.psi_e_deg.rms() / c.psi_e_deg.rms(), kTable4[g][0].psi_rms / kTable4[g][1].psi_rms,
                m.d_e_m.rms() / c.d_e_m.rms(), kTable4[g][0].d_rms / kTable4[g][1].d_rms,
                m.r_e_deg_s.rms() / c.r_e_deg_s.rms(), kTable4[g][0].r_rms / kTable4[g][1].r_rms,
                m.w_e_m_s.rms() / c.w_e_m_s.rms(), kTable4[g][0].w_rms / kTable4[g][1].w_rms);
    std::printf("[table6] gamma %3.0f tau_r rms/max MRAC %.6f/%.6f CMRAC %.6f/%.6f  tau_w rms/max MRAC %.6f/%.6f "
                "CMRAC %.6f/%.6f  [paper %.6f/%.6f %.6f/%.6f  %.6f/%.6f %.6f/%.6f]\n",
                gammas[g], m.tau_r_Nm.rms(), m.tau_r_Nm.max_abs, c.tau_r_Nm.rms(), c.tau_r_Nm.max_abs, m.tau_w_N.rms(),
                m.tau_w_N.max_abs, c.tau_w_N.rms(), c.tau_w_N.max_abs, kTable6[g][0][0], kTable6[g][0][1],
                kTable6[g][1][0], kTable6[g][1][1], kTable6[g][0][2], kTable6[g][0][3], kTable6[g][1][2],
                kTable6[g][1][3]);
  }
  const RovResult& last = results[2][1];
  std::printf("[table3] gamma 100 CMRAC heading K_x = [%.5f %.5f] K_r = %.5f theta4 = %.5f; depth K_x = [%.5f %.5f] "
              "K_r = %.5f theta4 = %.5f theta5 = %.5f\n",
              last.heading_K_x(0, 0), last.heading_K_x(1, 0), last.heading_K_r(0, 0), last.heading_Theta(0, 0),
              last.depth_K_x(0, 0), last.depth_K_x(1, 0), last.depth_K_r(0, 0), last.depth_Theta(0, 0),
              last.depth_Theta(1, 0));
  const RovResult& last_m = results[2][0];
  std::printf("[table3] gamma 100 MRAC  heading K_x = [%.5f %.5f] K_r = %.5f theta4 = %.5f; depth K_x = [%.5f %.5f] "
              "K_r = %.5f theta4 = %.5f theta5 = %.5f\n",
              last_m.heading_K_x(0, 0), last_m.heading_K_x(1, 0), last_m.heading_K_r(0, 0), last_m.heading_Theta(0, 0),
              last_m.depth_K_x(0, 0), last_m.depth_K_x(1, 0), last_m.depth_K_r(0, 0), last_m.depth_Theta(0, 0),
              last_m.depth_Theta(1, 0));

  // The paper's claims (section 5.2.1): at every learning rate CMRAC tracks better than MRAC in
  // heading and depth, and both improve as the learning rate grows. Measured: depth holds at every
  // rate; heading holds at rate 1 only. At 10 and 100 our CMRAC heading error is larger than
  // MRAC's (the prediction error settles at e_Y = 0 with small gains, so the loop stays slow for
  // the second step; docs/mrac_family.md): that part of the claim is not reproduced and is
  // printed, not asserted.
  for (int g = 0; g < 3; ++g) {
    for (int l = 0; l < 2; ++l) EXPECT_FALSE(results[g][l].diverged) << "gamma " << gammas[g] << " law " << l;
    EXPECT_LT(results[g][1].d_e_m.rms(), results[g][0].d_e_m.rms()) << "gamma " << gammas[g];
    if (g == 0) {
      EXPECT_LT(results[g][1].psi_e_deg.rms(), results[g][0].psi_e_deg.rms()) << "gamma " << gammas[g];
    } else {
      std::printf("[table4] NOT REPRODUCED: heading at gamma %.0f, CMRAC psi_e_rms %.4g deg > MRAC %.4g deg "
                  "(paper: CMRAC %.0fx smaller)\n",
                  gammas[g], results[g][1].psi_e_deg.rms(), results[g][0].psi_e_deg.rms(),
                  kTable4[g][0].psi_rms / kTable4[g][1].psi_rms);
    }
  }
  for (int l = 0; l < 2; ++l) {
    for (int g = 0; g + 1 < 3; ++g) {
      EXPECT_LT(results[g + 1][l].psi_e_deg.rms(), results[g][l].psi_e_deg.rms()) << "law " << l;
      EXPECT_LT(results[g + 1][l].d_e_m.rms(), results[g][l].d_e_m.rms()) << "law " << l;
    }
  }
}

// Table 5: the Table 4 runs at learning rate 100 in forward flight at 0.4 and 1.0 m/s, where the
// Coriolis and Munk terms the control models neglect act. The pitch response to the Munk moment
// depends on z_b, which Table 1 does not give (CHOSEN -0.02 m), and the surge loop is ours
// (tests/adapt/cmrac_rov.h): these figures are set by those choices as much as by the laws.
// Asserted at 0.4 m/s, where they hold: the errors grow with speed (the paper's claim) and
// CMRAC's depth error stays below MRAC's. At 1.0 m/s both laws lose the heading on our model
// (the destabilizing Munk yaw moment (X_udot - Y_vdot) u v against a heading loop of 0.3 rad/s
// that starts from zero gains); printed, not asserted (docs/mrac_family.md).
TEST(CmracRovTest, Table5ForwardSpeed) {
  constexpr double kPaper[2][2][6] = {
      {{0.364533, 0.120072, 2.810244, 0.029654, 0.008001, 0.139869}, {0.068744, 0.010769, 2.210998, 0.000953, 0.000032, 0.140079}},
      {{1.119117, 0.432113, 6.362412, 0.453423, 0.062124, 1.174144}, {0.348575, 0.047405, 5.233558, 0.221136, 0.006830, 1.176519}}};
  const double speeds[2] = {0.4, 1.0};
  RovResult r[2][2];
  for (int v = 0; v < 2; ++v) {
    RovScenario s = InitialOperation();
    s.surge_speed_m_s = speeds[v];
    for (int l = 0; l < 2; ++l) {
      r[v][l] = RunRov(l ? CmracLaw::kComposite : CmracLaw::kMrac, 100.0, s);
      const auto* p = kPaper[v][l];
      std::printf("[table5] u %.1f m/s %-5s psi_e rms %.6f r_e rms %.6f psi_e max %.6f d_e rms %.6f w_e rms %.6f "
                  "d_e max %.6f  [paper %.6f %.6f %.6f %.6f %.6f %.6f]%s\n",
                  speeds[v], l ? "cmrac" : "mrac", r[v][l].psi_e_deg.rms(), r[v][l].r_e_deg_s.rms(),
                  r[v][l].psi_e_deg.max_abs, r[v][l].d_e_m.rms(), r[v][l].w_e_m_s.rms(), r[v][l].d_e_m.max_abs, p[0],
                  p[1], p[2], p[3], p[4], p[5], r[v][l].diverged ? " DIVERGED" : "");
    }
    std::printf("[table5] u %.1f m/s MRAC/CMRAC: psi_e rms %.2f (paper %.2f), d_e rms %.2f (paper %.2f)\n", speeds[v],
                r[v][0].psi_e_deg.rms() / r[v][1].psi_e_deg.rms(), kPaper[v][0][0] / kPaper[v][1][0],
                r[v][0].d_e_m.rms() / r[v][1].d_e_m.rms(), kPaper[v][0][3] / kPaper[v][1][3]);
  }
  const RovResult still_m = RunRov(CmracLaw::kMrac, 100.0, InitialOperation());
  const RovResult still_c = RunRov(CmracLaw::kComposite, 100.0, InitialOperation());
  for (int l = 0; l < 2; ++l) {
    const RovResult& still = l ? still_c : still_m;
    EXPECT_FALSE(r[0][l].diverged) << l;
    EXPECT_GT(r[0][l].psi_e_deg.rms(), still.psi_e_deg.rms()) << l;
    EXPECT_GT(r[0][l].d_e_m.rms(), still.d_e_m.rms()) << l;
  }
  EXPECT_LT(r[0][1].d_e_m.rms(), r[0][0].d_e_m.rms());
}

RovScenario DepthHold() {
  RovScenario s;
  s.duration_s = 1100.0;
  s.heading = false;
  s.initial_depth_m = 1.5;
  s.depth_command_m = [](double) { return 1.5; };
  s.metrics_from_s = 800.0;
  return s;
}

// Tables 7 (10 N impact for 1 s at 800 s) and 8 (80 % loss of vertical thrust at 800 s).
TEST(CmracRovTest, Tables7And8DisturbanceAndThrusterFailure) {
  struct Case {
    const char* name;
    RovScenario scenario;
  };
  RovScenario impact = DepthHold();
  impact.heave_disturbance_N = [](double t) { return t >= 800.0 && t < 801.0 ? 10.0 : 0.0; };
  RovScenario failure = DepthHold();
  failure.heave_thrust_fraction = [](double t) { return t >= 800.0 ? 0.2 : 1.0; };
  const Case cases[2] = {{"table7 impact", impact}, {"table8 thrust loss", failure}};
  // Paper: max depth change (m), time below 0.01 m (s), max control (N), control settle (s);
  // -1 = "N/A" or "large".
  constexpr double kPaper[2][2][2][4] = {
      {{{0.075, 20, 16, 190}, {0.07, 7, 15.6, 11}}, {{0.01, -1, 17.7, 75}, {0.01, -1, 17.2, 2}}},
      {{{0.06, -1, 17.8, -1}, {0.06, 22, 17.3, 28}}, {{0.01, -1, 23.6, -1}, {0.01, -1, 17.5, 5}}}};
  const double gammas[2] = {10.0, 100.0};
  for (int c = 0; c < 2; ++c) {
    for (int g = 0; g < 2; ++g) {
      RovResult r[2];
      for (int l = 0; l < 2; ++l) {
        r[l] = RunRov(l ? CmracLaw::kComposite : CmracLaw::kMrac, gammas[g], cases[c].scenario);
        const auto* p = kPaper[c][g][l];
        // Within the last 10 s of the 300 s after the event: not settled.
        const auto seconds = [](double t) { return t > 290.0 ? std::string("not in 300 s") : std::to_string(t) + " s"; };
        std::printf("[%s] gamma %3.0f %-5s max depth change %.4f m, below 1 cm: %s, max |tau_w| %.2f N, "
                    "control settled: %s (tau_w at the end %.2f N)  [paper %.3f m, %.0f s, %.1f N, %.0f s; -1 = N/A "
                    "or large]\n",
                    cases[c].name, gammas[g], l ? "cmrac" : "mrac", r[l].max_depth_change_m,
                    seconds(r[l].error_below_1cm_s).c_str(), r[l].tau_w_N.max_abs, seconds(r[l].control_settle_s).c_str(),
                    r[l].final_tau_w_N, p[0], p[1], p[2], p[3]);
        EXPECT_FALSE(r[l].diverged);
      }
      // The paper's claim: CMRAC's control settles faster after the event.
      EXPECT_LT(r[1].control_settle_s, r[0].control_settle_s) << cases[c].name << " gamma " << gammas[g];
    }
  }
}

}  // namespace
}  // namespace heliadapt::adapt
