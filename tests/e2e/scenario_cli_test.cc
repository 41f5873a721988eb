// simulate / compare / pipeline end to end (issue 7, issue 8), on the shipped scenario files.
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace heliadapt::testing {
namespace {

namespace fs = std::filesystem;

nlohmann::json Report(const std::string& path) { return nlohmann::json::parse(ReadText(path)); }

TEST(ScenarioCli, Task1ComparesLqAdaptiveAndDi) {
  const std::string out = MakeTempDir("e2e_task1");
  const CliResult r = RunCli({"compare", "--config", SourcePath("examples/task1_forward_steps_20pct.yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto report = Report(out + "/compare.json");
  EXPECT_EQ(report["scenario"]["name"], "task1_forward_steps_20pct");
  for (const char* name : {"lq", "full_state_adaptive", "di"}) {
    const auto& c = report["controllers"][name];
    ASSERT_TRUE(c.is_object()) << name;
    EXPECT_EQ(c["diverged"], false) << name;
    EXPECT_DOUBLE_EQ(c["sim_time_s"].get<double>(), 500.0) << name;
    EXPECT_GT(c["wall_time_s"].get<double>(), 0.0);
    for (const char* key : {"rms_error", "max_error", "steady_state_error", "overshoot", "rise_time", "settling_time"}) {
      EXPECT_TRUE(c["metrics"]["u"].contains(key)) << name << " " << key;
    }
    EXPECT_EQ(c["phases"].size(), 3u);
    EXPECT_TRUE(fs::exists(c["gain_file"].get<std::string>())) << name;
    EXPECT_TRUE(fs::exists(c["trace_file"].get<std::string>())) << name;
  }
  // The paper's first claim on our model: adaptation removes most of the LQ's steady-state
  // bias in u, and keeps it removed after adaptation stops (measured 0.0104 vs 0.0847 m/s).
  const auto after = [&](const char* name) {
    return report["controllers"][name]["phases"][2]["metrics"]["u"]["steady_state_error"].get<double>();
  };
  EXPECT_LT(after("full_state_adaptive"), 0.5 * after("lq"));
  EXPECT_TRUE(fs::exists(out + "/report.md"));
  EXPECT_TRUE(fs::exists(out + "/plots/u.svg"));
  EXPECT_NE(ReadText(out + "/report.md").find("The paper's claims on our model"), std::string::npos);
  fs::remove_all(out);
}

TEST(ScenarioCli, SimulateRunsOneControllerAndNeedsAChoiceAmongSeveral) {
  const std::string out = MakeTempDir("e2e_sim");
  const std::string config = SourcePath("examples/task1_forward_steps_20pct.yaml");
  const CliResult several = RunCli({"simulate", "--config", config, "--out", out});
  EXPECT_EQ(several.exit_code, 2) << several.err;
  EXPECT_NE(several.err.find("--controller"), std::string::npos) << several.err;
  const CliResult one = RunCli({"simulate", "--config", config, "--out", out, "--controller", "lq"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto report = Report(out + "/simulate.json");
  EXPECT_EQ(report["controllers"].size(), 1u);
  EXPECT_GT(report["controllers"]["lq"]["sim_time_s"].get<double>(), 0.0);
  fs::remove_all(out);
}

TEST(ScenarioCli, BadControllerAndCommandKeysAreBadInput) {
  const std::string out = MakeTempDir("e2e_bad");
  std::string text = ReadText(SourcePath("examples/quad_mass_1.27.yaml"));
  WriteText(out + "/unknown.yaml", text + "  lqr: {}\n");
  const CliResult unknown = RunCli({"compare", "--config", out + "/unknown.yaml", "--out", out});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown controller type 'lqr'"), std::string::npos) << unknown.err;
  const auto at = text.find("    z: {unit: m");
  ASSERT_NE(at, std::string::npos);
  WriteText(out + "/command.yaml", text.substr(0, at) + "    w: {unit: m/s, initial: 0}\n" + text.substr(at));
  const CliResult command = RunCli({"compare", "--config", out + "/command.yaml", "--out", out});
  EXPECT_EQ(command.exit_code, 2);
  EXPECT_NE(command.err.find("not an output any controller tracks"), std::string::npos) << command.err;
  EXPECT_NE(command.err.find("command.yaml:"), std::string::npos) << command.err;
  fs::remove_all(out);
}

TEST(ScenarioCli, QuadrotorMassStepsAndTheInfeasibleMass) {
  const std::string out = MakeTempDir("e2e_quad");
  const CliResult ok = RunCli({"compare", "--config", SourcePath("examples/quad_mass_1.5.yaml"), "--out", out});
  // The pole placements diverge under the mass step (motor commands beyond their limit wind
  // up the loop, docs/scenarios.md): a numerical failure, with the seed's laws reported.
  ASSERT_EQ(ok.exit_code, 3) << ok.err;
  const auto report = Report(out + "/compare.json");
  EXPECT_EQ(report["controllers"]["adaptive"]["diverged"], true);
  EXPECT_GT(report["controllers"]["adaptive"]["divergence"]["time_s"].get<double>(), 0.0);
  for (const char* name : {"cascade", "mit_mrac", "spr_mrac", "modified_mrac"}) {
    const double lowest = report["controllers"][name]["lowest_altitude_m"].get<double>();
    EXPECT_GT(lowest, 1.2) << name;
    EXPECT_LT(lowest, 1.5) << name;
  }
  EXPECT_GT(report["controllers"]["modified_mrac"]["lowest_altitude_m"].get<double>(),
            report["controllers"]["cascade"]["lowest_altitude_m"].get<double>());
  const CliResult climb = RunCli({"compare", "--config", SourcePath("examples/quad_climb_1x.yaml"), "--out", out});
  ASSERT_EQ(climb.exit_code, 0) << climb.err;
  const auto climbed = Report(out + "/compare.json");
  for (const char* name : {"cascade", "modified_mrac", "adaptive", "fixed_pp"}) {
    EXPECT_EQ(climbed["controllers"][name]["diverged"], false) << name;
  }
  const CliResult heavy = RunCli({"compare", "--config", SourcePath("examples/quad_mass_2.3.yaml"), "--out", out});
  EXPECT_EQ(heavy.exit_code, 3) << heavy.err;
  const auto failed = Report(out + "/compare.json");
  EXPECT_EQ(failed["error"]["reason"], "hover_infeasible");
  EXPECT_EQ(failed["hover_feasibility"]["feasible"], false);
  EXPECT_LT(failed["hover_feasibility"]["thrust_to_weight"].get<double>(), 1.0);
  fs::remove_all(out);
}

TEST(ScenarioCli, PipelineWritesEveryStage) {
  const std::string out = MakeTempDir("e2e_pipeline");
  const CliResult r = RunCli({"pipeline", "--config", SourcePath("examples/pipeline_helicopter.yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"trim.json", "linearize.json", "mfd.json", "design.json", "compare.json", "pipeline.json",
                           "report.md", "gains_adaptive.json", "gains_fixed_pp.json", "gains_lq.json", "plots/w.svg",
                           "traces/adaptive.csv"}) {
    EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  }
  EXPECT_EQ(Report(out + "/trim.json")["ok"], true);
  EXPECT_EQ(Report(out + "/design.json")["controllers"].size(), 3u);
  // The paper's method on the nonlinear helicopter with 20 % more mass: the adaptive pole
  // placement removes most of the fixed design's vertical-speed bias and keeps it removed
  // after adaptation stops (measured 0.129 vs 0.973 m/s; 0.050 vs 1.13 with the structure-theorem
  // MFD, docs/scenarios.md).
  const auto compare = Report(out + "/compare.json");
  const auto bias = [&](const char* name) {
    return compare["controllers"][name]["phases"][1]["metrics"]["w"]["steady_state_error"].get<double>();
  };
  EXPECT_LT(bias("adaptive"), 0.2 * bias("fixed_pp"));
  EXPECT_EQ(compare["controllers"]["adaptive"]["num_parameters"], 250);  // m = 5, nu = 5: 2 m^2 nu

  // Every designed loop's stability margins, printed and in the design report: the hover pole
  // placement's roll cyclic +1.18 dB / 9.9 deg and multiloop disk alpha 0.124, as measured
  // independently from its gain file (tests/design/margins_cli_test.cc); LQ meets every target.
  EXPECT_NE(r.out.find("fixed_pp: margins at the plant input: worst GM 1.18 dB (U_rcyc), PM 9.91 deg (U_rcyc)"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("disk alpha 0.124"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lq: margins at the plant input"), std::string::npos) << r.out;
  const auto design_report = Report(out + "/design.json");
  const auto& targets = design_report["controllers"]["lq"]["margins"]["targets"];
  ASSERT_TRUE(targets.is_object()) << design_report["controllers"]["lq"].dump().substr(0, 400);
  EXPECT_EQ(targets["phase_margin_deg"]["met"], true);
  EXPECT_EQ(design_report["controllers"]["fixed_pp"]["margins"]["targets"]["gain_margin_db"]["met"], false);

  // Every earlier command reads the pipeline's own file and computes exactly what it flew.
  const std::string again = MakeTempDir("e2e_pipeline_stages");
  const std::string config = SourcePath("examples/pipeline_helicopter.yaml");
  for (const char* command : {"trim", "linearize", "mfd", "design"}) {
    const CliResult stage = RunCli({command, "--config", config, "--out", again});
    ASSERT_EQ(stage.exit_code, 0) << command << ": " << stage.err;
  }
  EXPECT_EQ(Report(again + "/linearize.json")["A"], Report(out + "/linearize.json")["A"]);
  for (const char* key : {"state", "input"}) {
    EXPECT_EQ(Report(again + "/trim.json")["trim"][key], Report(out + "/trim.json")["trim"][key]) << key;
  }
  EXPECT_EQ(Report(again + "/mfd.json")["transmission_zeros"], Report(out + "/mfd.json")["transmission_zeros"]);
  for (const char* file : {"gains_adaptive.json", "gains_fixed_pp.json", "gains_lq.json"}) {
    EXPECT_EQ(Report(again + "/" + file)["points"], Report(out + "/" + file)["points"]) << file;
  }
  fs::remove_all(again);
  fs::remove_all(out);
}

TEST(ScenarioCli, CompareFliesSavedGainsAndRefusesAnotherPlantsGains) {
  const std::string out = MakeTempDir("e2e_gains");
  const std::string config = SourcePath("examples/pipeline_helicopter.yaml");
  const CliResult designed = RunCli({"compare", "--config", config, "--out", out + "/designed"});
  ASSERT_EQ(designed.exit_code, 0) << designed.err;
  const std::string gains = out + "/designed/gains_fixed_pp.json";
  const CliResult flown = RunCli({"compare", "--config", config, "--out", out + "/flown", "--gains", "fixed_pp=" + gains});
  ASSERT_EQ(flown.exit_code, 0) << flown.err;
  const auto report = Report(out + "/flown/compare.json");
  EXPECT_EQ(report["controllers"]["fixed_pp"]["design"]["loaded_from"], gains);
  EXPECT_FALSE(fs::exists(out + "/flown/gains_fixed_pp.json"));  // not redesigned, not rewritten
  EXPECT_EQ(ReadText(out + "/flown/traces/fixed_pp.csv"), ReadText(out + "/designed/traces/fixed_pp.csv"));
  // The quadrotor's gains on the helicopter: refused, naming the file and the mismatch.
  const CliResult quad = RunCli({"design", "--config", SourcePath("examples/quad_mass_1.27.yaml"), "--out", out + "/quad"});
  ASSERT_EQ(quad.exit_code, 0) << quad.err;
  const CliResult refused =
      RunCli({"compare", "--config", config, "--out", out + "/refused", "--gains", "fixed_pp=" + out + "/quad/gains_fixed_pp.json"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("gains_fixed_pp.json"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("model.kind"), std::string::npos) << refused.err;
  const CliResult bad = RunCli({"compare", "--config", config, "--out", out + "/bad", "--gains", "nonesuch=" + gains});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("no controller named 'nonesuch'"), std::string::npos) << bad.err;
  fs::remove_all(out);
}

TEST(ScenarioCli, SimulateOneControllerOfAFileWhoseCommandsOthersTrack) {
  // The README's example: the quadrotor file commands z (the seed's laws) and z_z (the pole
  // placements); one of the seed's laws flies alone.
  const std::string out = MakeTempDir("e2e_sim_one");
  const CliResult r = RunCli({"simulate", "--config", SourcePath("examples/quad_mass_1.5.yaml"), "--controller",
                              "modified_mrac", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = Report(out + "/simulate.json");
  EXPECT_EQ(report["controllers"].size(), 1u);
  EXPECT_EQ(report["controllers"]["modified_mrac"]["diverged"], false);
  // The lowest point at 1.5x mass (measured 1.359 m; seed 000: 1.472 m, docs/mrac.md).
  EXPECT_GT(report["controllers"]["modified_mrac"]["lowest_altitude_m"].get<double>(), 1.3);
  fs::remove_all(out);
}

TEST(ScenarioCli, TwoControllersOfOneTypeFlySideBySide) {
  const std::string out = MakeTempDir("e2e_same_type");
  std::string text = ReadText(SourcePath("examples/pipeline_helicopter.yaml"));
  const auto at = text.find("  fixed_pp:");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  adaptive_slow:\n    type: adaptive\n    design: *bezout_hover\n"
                  "    adaptation: {gain: 0.1, relative_degree: 2, w_a_pole: 1.0, normalization: 1.0, "
                  "lyapunov_q0: balanced}\n");
  WriteText(out + "/two.yaml", text);
  const CliResult r = RunCli({"compare", "--config", out + "/two.yaml", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = Report(out + "/compare.json");
  EXPECT_TRUE(report["controllers"]["adaptive_slow"]["adaptive"].get<bool>());
  EXPECT_TRUE(fs::exists(out + "/gains_adaptive_slow.json"));
  EXPECT_NE(report["controllers"]["adaptive_slow"]["learned"], report["controllers"]["adaptive"]["learned"]);
  fs::remove_all(out);
}

// Measured: the cascaded DI (u through theta) is designed at all 12 points and tracks the circle
// closer than the adaptive controller (cycle 8, u: 0.021 vs 0.172 m/s): the paper's claim does
// not hold on our model (docs/scenarios.md).
TEST(ScenarioCli, Task2RunsEveryControllerOnTheGainSchedule) {
  const std::string out = MakeTempDir("e2e_task2");
  const CliResult r = RunCli({"compare", "--config", SourcePath("examples/task2_circle_20pct.yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = Report(out + "/compare.json");
  for (const char* name : {"lq", "full_state_adaptive", "di"}) {
    const auto& c = report["controllers"][name];
    EXPECT_EQ(c["diverged"], false) << name;
    EXPECT_EQ(c["cycles"].size(), 10u) << name;
    EXPECT_EQ(c["num_parameters"].get<int>() % 12, 0) << name;  // twelve scheduled points
  }
  const auto& points = report["controllers"]["di"]["design"]["points"];
  ASSERT_EQ(points.size(), 12u);
  for (const auto& point : points) EXPECT_EQ(point["dynamic_inversion"]["outer_loops"]["u"]["through"], "theta");
  const auto cycle8 = [&](const char* name, const char* output) {
    return report["controllers"][name]["cycles"][7]["metrics"][output]["rms_error"].get<double>();
  };
  EXPECT_LT(cycle8("di", "u"), 0.05);
  EXPECT_LT(cycle8("di", "u"), cycle8("full_state_adaptive", "u"));
  EXPECT_LT(cycle8("full_state_adaptive", "w"), 0.5 * cycle8("lq", "w"));
  fs::remove_all(out);
}

// Inverting u itself at degree 4 (no outer loop) fails at circle point 7, which is why the
// example controls u through theta. The failure is a design failure: exit 3, the others run.
TEST(ScenarioCli, Task2DegreeFourDiNamesTheUnstablePoint) {
  const std::string out = MakeTempDir("e2e_task2_deg4");
  const std::string config = ReadText(SourcePath("examples/task2_circle_20pct.yaml"));
  std::string degree4;
  std::istringstream lines(config);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("outer_loops:") != std::string::npos || line.find("through: theta") != std::string::npos) continue;
    if (line.find("relative_degrees: {u: 3}") != std::string::npos) line = "        relative_degrees: {u: 4}";
    if (line.find("u: [-10, -12, -14]") != std::string::npos) line = "          u: [-0.8, -1.0, -1.2, -1.4, -1.6]";
    degree4 += line + "\n";
  }
  ASSERT_NE(degree4.find("{u: 4}"), std::string::npos);
  ASSERT_NE(degree4.find("-1.6]"), std::string::npos);
  const std::string path = out + "/task2_degree4.yaml";
  WriteText(path, degree4);
  const CliResult r = RunCli({"compare", "--config", path, "--out", out});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto report = Report(out + "/compare.json");
  EXPECT_EQ(report["controllers"]["di"]["design_failure"]["kind"], "unstable_internal_dynamics");
  EXPECT_NE(report["controllers"]["di"]["design_failure"].dump().find("point 7"), std::string::npos);
  EXPECT_EQ(report["controllers"]["full_state_adaptive"]["diverged"], false);
  fs::remove_all(out);
}

TEST(ScenarioCli, Task3AdaptiveRemovesTheVerticalSpeedBias) {
  const std::string out = MakeTempDir("e2e_task3");
  const CliResult r = RunCli({"compare", "--config", SourcePath("examples/task3_vertical_steps_20pct.yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = Report(out + "/compare.json");
  const auto after = [&](const char* name, const char* metric) {
    return report["controllers"][name]["phases"][1]["metrics"]["w"][metric].get<double>();
  };
  // Measured on the plant with servos (lead at 400 rad/s): steady-state 0.043 vs 0.731 m/s, rms
  // 0.302 vs 0.788 m/s after the stop at 80 s.
  EXPECT_LT(after("adaptive", "steady_state_error"), 0.2 * after("fixed_pp", "steady_state_error"));
  EXPECT_LT(after("adaptive", "rms_error"), 0.6 * after("fixed_pp", "rms_error"));
  for (const char* name : {"adaptive", "fixed_pp"}) {
    const auto& c = report["controllers"][name];
    EXPECT_EQ(c["num_parameters"], 160) << name;  // m = 4, nu = 5
    EXPECT_EQ(c["servo_compensation"]["pole_rad_s"], 400.0) << name;
  }
  fs::remove_all(out);
}

// The same run without the servo lead: the designs (made without the servos) diverge on the
// full model, which is why the example has the lead. Measured: both at 0.97 s.
TEST(ScenarioCli, Task3WithoutTheServoLeadDiverges) {
  const std::string out = MakeTempDir("e2e_task3_bare");
  std::string config = ReadText(SourcePath("examples/task3_vertical_steps_20pct.yaml"));
  std::string bare;
  std::istringstream lines(config);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("servo_compensation:") == std::string::npos) bare += line + "\n";
  }
  ASSERT_NE(bare.size(), config.size());
  const std::string path = out + "/task3_bare.yaml";
  WriteText(path, bare);
  const CliResult r = RunCli({"compare", "--config", path, "--out", out});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto report = Report(out + "/compare.json");
  for (const char* name : {"adaptive", "fixed_pp"}) {
    const auto& c = report["controllers"][name];
    EXPECT_EQ(c["diverged"], true) << name;
    EXPECT_LT(c["divergence"]["time_s"].get<double>(), 5.0) << name;
  }
  fs::remove_all(out);
}

// Task 3 with gyro-grade measurement noise: the servo lead's high-frequency gain (110) turns it
// into large cyclic demands. Measured: tracking as without noise (w bias after the stop 0.043 vs
// 0.732 m/s), control effort 0.535 against 0.017 without noise, cyclic demands +-0.95 rad.
TEST(ScenarioCli, Task3SensorNoiseIsAmplifiedByTheServoLead) {
  const std::string out = MakeTempDir("e2e_task3_noise");
  const CliResult r =
      RunCli({"compare", "--config", SourcePath("examples/task3_vertical_steps_20pct_noise.yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = Report(out + "/compare.json");
  const auto& adaptive = report["controllers"]["adaptive"];
  const auto& fixed = report["controllers"]["fixed_pp"];
  EXPECT_LT(adaptive["phases"][1]["metrics"]["w"]["steady_state_error"].get<double>(),
            0.2 * fixed["phases"][1]["metrics"]["w"]["steady_state_error"].get<double>());
  EXPECT_GT(adaptive["control_effort"].get<double>(), 10 * 0.017);
  // The actuator report says what "ok" hid: the roll cyclic demand swings to +-1.2 rad against
  // +-0.15 rad, beyond the limits 60 % of the time (measured 59.7 %), with saturation off, and
  // the summary and report flag it.
  const auto& roll = adaptive["input_usage"]["U_rcyc"];
  EXPECT_GT(roll["fraction_beyond_limits"].get<double>(), 0.4) << roll.dump();
  EXPECT_GT(roll["max_demand"].get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(roll["upper_limit"].get<double>(), 0.15);
  EXPECT_EQ(adaptive["input_usage"]["U_ped"]["fraction_beyond_limits"].get<double>(), 0.0);
  EXPECT_NE(r.out.find("adaptive: DEMAND BEYOND THE INPUT LIMITS: U_rcyc"), std::string::npos) << r.out;
  const std::string md = ReadText(out + "/report.md");
  EXPECT_NE(md.find("**Input saturation is off in this scenario**"), std::string::npos);
  EXPECT_NE(md.find("**`adaptive` demands beyond the input limits**"), std::string::npos);
  // An input plot per controller by default, the demands against their limits.
  for (const char* name : {"adaptive", "fixed_pp"}) {
    const std::string plot = out + "/plots/inputs_" + name + ".svg";
    ASSERT_TRUE(fs::exists(plot)) << plot;
    EXPECT_NE(ReadText(plot).find("upper limit"), std::string::npos);
    EXPECT_NE(md.find(std::string("plots/inputs_") + name + ".svg"), std::string::npos);
  }
  // Noise on a signal the controllers do not measure is bad input naming what they do measure.
  std::string config = ReadText(SourcePath("examples/task3_vertical_steps_20pct_noise.yaml"));
  config.replace(config.find("p: 0.003"), 8, "phi: 0.001");
  const std::string path = out + "/task3_bad_noise.yaml";
  WriteText(path, config);
  const CliResult bad = RunCli({"compare", "--config", path, "--out", out + "/bad"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("simulation.noise.std.phi"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("measured: e0, e1, e2, e3, u, v, w, p, q, r"), std::string::npos) << bad.err;
  fs::remove_all(out);
}

TEST(ScenarioCli, TurbulenceConfigurationErrorsAreBadInput) {
  const std::string out = MakeTempDir("e2e_turbulence_errors");
  const std::string gusts = ReadText(SourcePath("examples/campaign_task3.yaml"));
  auto run = [&](const std::string& name, const std::string& text) {
    const std::string path = out + "/" + name + ".yaml";
    WriteText(path, text);
    return RunCli({"compare", "--config", path, "--out", out + "/" + name});
  };
  // Out of the low-altitude model's range: file, line and key.
  std::string high = gusts;
  high.replace(high.find("altitude: 30 "), 13, "altitude: 3000 ");
  const CliResult too_high = run("too_high", high);
  EXPECT_EQ(too_high.exit_code, 2) << too_high.err;
  EXPECT_NE(too_high.err.find("too_high.yaml:"), std::string::npos) << too_high.err;
  EXPECT_NE(too_high.err.find("simulation.turbulence.altitude"), std::string::npos) << too_high.err;
  // A duplicate key and an unknown one.
  std::string twice = gusts;
  twice.insert(twice.find("    airspeed: 5"), "    airspeed: 6\n");
  const CliResult duplicate = run("duplicate", twice);
  EXPECT_EQ(duplicate.exit_code, 2) << duplicate.err;
  EXPECT_NE(duplicate.err.find("duplicate key 'airspeed'"), std::string::npos) << duplicate.err;
  std::string typo = gusts;
  typo.replace(typo.find("    seed: 1  "), 13, "    sead: 1  ");
  const CliResult unknown = run("unknown", typo);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
  EXPECT_NE(unknown.err.find("unknown key 'sead' (did you mean 'seed'?)"), std::string::npos) << unknown.err;
  // A misspelled required key is reported missing.
  std::string misspelled = gusts;
  misspelled.replace(misspelled.find("wind_speed_6m"), 13, "wind_speed_20ft");
  const CliResult missing = run("missing", misspelled);
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("missing required key 'wind_speed_6m'"), std::string::npos) << missing.err;
  // A plant without aerodynamics refuses gusts.
  std::string rov = ReadText(SourcePath("examples/rov_mrac_vs_cmrac.yaml"));
  rov.insert(rov.find("  plant_step: 0.001"), "  turbulence: {spectra: low_altitude, airspeed: 2, altitude: 10, wind_speed_6m: 5}\n");
  const CliResult refused = run("rov", rov);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("amc_rov plant has no aerodynamics"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("simulation.turbulence"), std::string::npos) << refused.err;
  fs::remove_all(out);
}

TEST(ScenarioCli, Task4MeasuresThePositionErrorPerCycle) {
  const std::string out = MakeTempDir("e2e_task4");
  const CliResult r = RunCli({"compare", "--config", SourcePath("examples/task4_turn_20pct.yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = Report(out + "/compare.json");
  for (const char* name : {"adaptive", "fixed_pp"}) {
    const auto& c = report["controllers"][name];
    EXPECT_EQ(c["diverged"], false) << name;
    ASSERT_EQ(c["position_error"].size(), 4u) << name;
    EXPECT_GT(c["position_error"][0]["max_ft"].get<double>(), 0.0) << name;
    EXPECT_EQ(c["num_parameters"], 250) << name;  // m = 5, nu = 5
    ASSERT_EQ(c["position_error_self"].size(), 4u) << name;
  }
  // The fixed controller's nominal path is the position reference: against itself the two
  // measures agree. Measured: 2.09 ft at the end of cycle 1 both ways; the adaptive controller
  // 7.50 ft from the fixed one's nominal path, 1.28 ft from its own.
  const auto& fixed = report["controllers"]["fixed_pp"];
  EXPECT_NEAR(fixed["position_error_self"][0]["at_end_ft"].get<double>(),
              fixed["position_error"][0]["at_end_ft"].get<double>(), 1e-9);
  const auto& adaptive = report["controllers"]["adaptive"];
  EXPECT_LT(adaptive["position_error_self"][0]["at_end_ft"].get<double>(),
            adaptive["position_error"][0]["at_end_ft"].get<double>());
  EXPECT_EQ(report["claims"].size(), 6u);
  fs::remove_all(out);
}

}  // namespace
}  // namespace heliadapt::testing
