// The AMC ROV of seed 004: derivatives three ways (Jet values equal double values, Jet
// Jacobians equal central differences, entries equal their hand-derived values), the decoupled
// heading and depth control models of eqs. 24-29 as an exact special case, and the parameter
// file (shipped set with sources, round trip, perturbation, factory, bad files).

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <regex>

#include "heli_model/amc_rov.h"
#include "heli_model/model_factory.h"
#include "tests/support/matrix_compare.h"

namespace heliadapt::model {
namespace {

constexpr int kN = AmcRov::kNumStates;
constexpr int kM = AmcRov::kNumInputs;

std::filesystem::path ShippedFile() {
  return std::filesystem::path(HELIADAPT_SOURCE_DIR) / "heli_model" / "params" / "amc_rov.yaml";
}

AmcRov Shipped(const std::vector<ParameterPerturbation>& perturbations = {}) {
  return AmcRov::FromFile(ShippedFile(), perturbations);
}

Eigen::VectorXd Derivative(const AmcRov& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  Eigen::VectorXd xdot(kN);
  model.Derivatives(x.data(), u.data(), xdot.data());
  return xdot;
}

void JetJacobian(const AmcRov& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                 Eigen::VectorXd* value, Eigen::MatrixXd* jacobian) {
  Jet xj[kN], uj[kM], fj[kN];
  for (int i = 0; i < kN; ++i) xj[i] = Jet(x(i), i);
  for (int i = 0; i < kM; ++i) uj[i] = Jet(u(i), kN + i);
  model.Derivatives(xj, uj, fj);
  value->resize(kN);
  jacobian->resize(kN, kN + kM);
  for (int r = 0; r < kN; ++r) {
    (*value)(r) = fj[r].a;
    for (int c = 0; c < kN + kM; ++c) (*jacobian)(r, c) = fj[r].v(c);
  }
}

Eigen::MatrixXd CentralDifferences(const AmcRov& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  Eigen::MatrixXd jacobian(kN, kN + kM);
  Eigen::VectorXd z(kN + kM);
  z << x, u;
  for (int c = 0; c < kN + kM; ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(z(c)));
    Eigen::VectorXd plus = z, minus = z;
    plus(c) += h;
    minus(c) -= h;
    jacobian.col(c) =
        (Derivative(model, plus.head(kN), plus.tail(kM)) - Derivative(model, minus.head(kN), minus.tail(kM))) /
        (2.0 * h);
  }
  return jacobian;
}

// A random state with |theta| < 60 deg and every velocity away from zero (x |x| has a
// continuous first derivative, but central differences straddling 0 are less exact).
void RandomPoint(std::mt19937& rng, Eigen::VectorXd* x, Eigen::VectorXd* u) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), magnitude(0.05, 1.0);
  std::bernoulli_distribution sign(0.5);
  *x = Eigen::VectorXd(kN);
  for (int i = 0; i < 3; ++i) (*x)(i) = 5.0 * unit(rng);
  (*x)(3) = unit(rng);
  (*x)(4) = 1.0 * unit(rng);
  (*x)(5) = 3.0 * unit(rng);
  for (int i = 6; i < 12; ++i) (*x)(i) = (sign(rng) ? 1.0 : -1.0) * magnitude(rng);
  *u = Eigen::VectorXd(kM);
  for (int i = 0; i < kM; ++i) (*u)(i) = 10.0 * unit(rng);
}

TEST(AmcRovTest, JetMatchesDoubleAndCentralDifferences) {
  std::mt19937 rng(20150522);
  // The shipped set has d1 = d4 = 0; a perturbed set exercises the thruster offsets too.
  for (const auto& perturbations : std::vector<std::vector<ParameterPerturbation>>{
           {}, {{"d1", 1.0, 0.05}, {"d4", 1.0, -0.1}, {"z_b", 2.0, 0.0}}}) {
    const AmcRov model = Shipped(perturbations);
    for (int trial = 0; trial < 30; ++trial) {
      Eigen::VectorXd x, u, value;
      Eigen::MatrixXd jacobian;
      RandomPoint(rng, &x, &u);
      JetJacobian(model, x, u, &value, &jacobian);
      EXPECT_MATRIX_NEAR(value, Derivative(model, x, u), 1e-13, 1e-15);
      EXPECT_MATRIX_NEAR(jacobian, CentralDifferences(model, x, u), 1e-6, 1e-7) << "trial " << trial;
    }
  }
}

TEST(AmcRovTest, HandDerivedEntries) {
  const AmcRov model = Shipped({{"d4", 1.0, 0.1}});
  const AmcRovParams& P = model.params();
  const double m_u = P.m - P.X_udot, m_w = P.m - P.Z_wdot, m_p = P.Ix - P.K_pdot;
  const double m_q = P.Iy - P.M_qdot, m_r = P.Iz - P.N_rdot;
  EXPECT_NEAR(m_r, 1.97, 1e-12);   // seed 004 eq. 25: m_r = I_z - N_rdot
  EXPECT_NEAR(m_w, 35.68, 1e-12);  // eq. 28: m_w = m - Z_wdot
  Eigen::VectorXd value;
  Eigen::MatrixXd J;

  // At rest, level, holding depth.
  JetJacobian(model, model.NominalState(), model.NominalInput(), &value, &J);
  // Holding depth (tau_w = -(W - F_B) = 2 N) the offset vertical thruster pitches the vehicle:
  // q_dot = -tau_w d4 / m_q; every other derivative is zero.
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(kN);
  expected[AmcRov::kQ] = -2.0 * 0.1 / m_q;
  EXPECT_MATRIX_NEAR(value, expected, 1e-15, 0.0);
  const int tau_u = kN + AmcRov::kTauU, tau_w = kN + AmcRov::kTauW, tau_r = kN + AmcRov::kTauR;
  EXPECT_NEAR(J(AmcRov::kR, tau_r), 1.0 / m_r, 1e-15);
  EXPECT_NEAR(J(AmcRov::kW, tau_w), 1.0 / m_w, 1e-15);
  EXPECT_NEAR(J(AmcRov::kU, tau_u), 1.0 / m_u, 1e-15);
  EXPECT_NEAR(J(AmcRov::kQ, tau_w), -0.1 / m_q, 1e-15);  // -tau_w d4 in pitch (eq. 14)
  EXPECT_NEAR(J(AmcRov::kR, AmcRov::kR), P.N_r / m_r, 1e-15);
  EXPECT_NEAR(J(AmcRov::kW, AmcRov::kW), P.Z_w / m_w, 1e-15);
  // Restoring moments, eq. 12: d(p_dot)/d(phi) = z_b F_B / m_p, d(q_dot)/d(theta) the same over m_q.
  const double F_B = P.m * P.g - P.W_minus_FB;
  EXPECT_NEAR(J(AmcRov::kP, AmcRov::kPhi), P.z_b * F_B / m_p, 1e-12);
  EXPECT_NEAR(J(AmcRov::kQ, AmcRov::kTheta), P.z_b * F_B / m_q, 1e-12);
  // Net weight through pitch: d(u_dot)/d(theta) = -(W - F_B) / m_u.
  EXPECT_NEAR(J(AmcRov::kU, AmcRov::kTheta), -P.W_minus_FB / m_u, 1e-15);
  EXPECT_NEAR(J(AmcRov::kPsi, AmcRov::kR), 1.0, 1e-15);
  EXPECT_NEAR(J(AmcRov::kDepth, AmcRov::kW), 1.0, 1e-15);

  // In steady surge u0: the Munk moment d(q_dot)/dw = -(Z_wdot - X_udot) u0 / m_q and
  // quadratic drag d(u_dot)/du = (X_u + 2 X_uu |u0|) / m_u; heave couples to depth rate
  // through pitch: d(depth_dot)/d(theta) = -u0.
  const double u0 = 0.4;
  Eigen::VectorXd x = model.NominalState();
  x[AmcRov::kU] = u0;
  JetJacobian(model, x, model.NominalInput(), &value, &J);
  EXPECT_NEAR(J(AmcRov::kQ, AmcRov::kW), -(P.Z_wdot - P.X_udot) * u0 / m_q, 1e-14);
  EXPECT_NEAR(J(AmcRov::kU, AmcRov::kU), (P.X_u + 2.0 * P.X_uu * u0) / m_u, 1e-14);
  EXPECT_NEAR(J(AmcRov::kDepth, AmcRov::kTheta), -u0, 1e-15);
  // Surge into sway through yaw rate: m_v v_dot = -(m u r) - (-X_udot u r): d(v_dot)/dr.
  EXPECT_NEAR(J(AmcRov::kV, AmcRov::kR), -(P.m - P.X_udot) * u0 / (P.m - P.Y_vdot), 1e-14);
}

// Seed 004 eqs. 24-29: on the manifold u = v = p = q = 0, phi = theta = 0 (d1 = d4 = 0), the
// 6-DOF model is the paper's decoupled control model, and it stays on the manifold.
TEST(AmcRovTest, DecoupledHeadingAndDepthAreTheControlModels) {
  const AmcRov model = Shipped();
  const AmcRov::ControlModel heading = model.HeadingControlModel();
  const AmcRov::ControlModel depth = model.DepthControlModel();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(kN), u = Eigen::VectorXd::Zero(kM);
    x[AmcRov::kDepth] = 3.0 * unit(rng);
    x[AmcRov::kPsi] = 3.0 * unit(rng);
    const double r = 0.5 * unit(rng), w = 0.5 * unit(rng);
    x[AmcRov::kR] = r;
    x[AmcRov::kW] = w;
    u[AmcRov::kTauR] = unit(rng);
    u[AmcRov::kTauW] = 10.0 * unit(rng);
    const Eigen::VectorXd xdot = Derivative(model, x, u);
    // Eq. 25: r_dot = theta1 r + theta3 (tau_r + theta2 r |r|); eq. 28 with theta4 = W - F_B.
    EXPECT_NEAR(xdot[AmcRov::kR],
                heading.theta1 * r + heading.theta3 * (u[AmcRov::kTauR] + heading.theta2 * r * std::abs(r)),
                1e-14);
    EXPECT_NEAR(xdot[AmcRov::kW],
                depth.theta1 * w + depth.theta3 * (u[AmcRov::kTauW] + depth.theta2 * w * std::abs(w) + depth.theta4),
                1e-14);
    EXPECT_NEAR(xdot[AmcRov::kPsi], r, 1e-15);
    EXPECT_NEAR(xdot[AmcRov::kDepth], w, 1e-15);
    for (int i : {AmcRov::kNorth, AmcRov::kEast, AmcRov::kPhi, AmcRov::kTheta, AmcRov::kU, AmcRov::kV,
                  AmcRov::kP, AmcRov::kQ}) {
      EXPECT_EQ(xdot[i], 0.0) << model.states()[i].name;
    }
  }
  // The control-model parameters of eqs. 25 and 28 from Table 1.
  EXPECT_NEAR(heading.theta1, -0.23 / 1.97, 1e-15);
  EXPECT_NEAR(heading.theta3, 1.0 / 1.97, 1e-15);
  EXPECT_EQ(heading.theta2, -17.23);
  EXPECT_NEAR(depth.theta1, -0.65 / 35.68, 1e-15);
  EXPECT_EQ(depth.theta2, -115.37);
  EXPECT_EQ(depth.theta4, -2.0);
}

std::filesystem::path TempFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("heliadapt_amc_rov_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

TEST(AmcRovTest, ShippedParametersHaveUnitsAndSources) {
  const AmcRov model = Shipped();
  const nlohmann::json json = model.ParametersJson();
  EXPECT_EQ(json.size(), kNumAmcRovParameters);
  for (const auto& [key, entry] : json.items()) {
    EXPECT_FALSE(entry["unit"].get<std::string>().empty()) << key;
    const std::string source = entry["source"].get<std::string>();
    // Every value is from seed 004 or says that it is not.
    EXPECT_TRUE(source.find("seed 004") != std::string::npos || source.find("standard") != std::string::npos)
        << key << ": " << source;
  }
  EXPECT_DOUBLE_EQ(model.params().m, 19.9);
  EXPECT_DOUBLE_EQ(model.params().N_rr, -17.23);
  EXPECT_DOUBLE_EQ(model.params().d2, 0.18);
  EXPECT_EQ(model.ProvenanceJson()["sha256"].get<std::string>().size(), 64u);
}

TEST(AmcRovTest, RoundTripThroughYaml) {
  const AmcRov model = Shipped();
  const AmcRov back = AmcRov::FromFile(TempFile("rt.yaml", model.ParametersYaml()), {});
  for (const auto& spec : kAmcRovParameters) {
    EXPECT_EQ(back.params().*spec.member, model.params().*spec.member) << spec.name;
  }
  EXPECT_EQ(back.ParametersJson(), model.ParametersJson());
}

TEST(AmcRovTest, FactoryAndPerturbation) {
  PlantOptions options;
  options.perturbations = {{"m", 1.1, 0.0}};
  const std::unique_ptr<Plant> plant = MakePlant(ShippedFile(), options);
  EXPECT_EQ(plant->kind(), "amc_rov");
  EXPECT_EQ(plant->num_states(), 12);
  EXPECT_EQ(plant->num_inputs(), 3);
  EXPECT_EQ(plant->num_outputs(), 12);
  EXPECT_NEAR(plant->Mass(plant->NominalState().data()), 21.89, 1e-12);
  Eigen::VectorXd xdot(12);
  plant->Derivatives(plant->NominalState().data(), plant->NominalInput().data(), xdot.data());
  EXPECT_MATRIX_NEAR(xdot, Eigen::VectorXd::Zero(12), 1e-15, 0.0);
  options.servos = true;
  EXPECT_THROW(MakePlant(ShippedFile(), options), InputError);
  EXPECT_THROW(Shipped({{"Z_wdot", 1.0, 20.0}}), InputError);  // added mass must be <= 0
}

TEST(AmcRovTest, BadFilesGiveInputError) {
  const std::string text = ReadWholeFile(ShippedFile());
  const auto expect = [](const std::string& changed, const std::string& key) {
    try {
      AmcRov::FromFile(TempFile("bad.yaml", changed), {});
      ADD_FAILURE() << "no InputError for " << key;
    } catch (const InputError& error) {
      EXPECT_NE(error.key().find(key), std::string::npos) << error.what();
    }
  };
  expect(std::regex_replace(text, std::regex(R"(  m: \{value: 19.9)"), "  m: {value: -19.9"), "m");
  expect(std::regex_replace(text, std::regex(R"(  Iz: \{value: 1.410, unit: "kg m\^2")"),
                            R"(  Iz: {value: 1.410, unit: "kg m")"),
         "unit");
  expect(std::regex_replace(text, std::regex(R"(  thrust_max: [^\n]*\n)"), ""), "parameters");
  expect(std::regex_replace(text, std::regex(R"(  W_minus_FB: \{value: -2,)"), "  W_minus_FB: {value: 1000,"),
         "W_minus_FB");
}

}  // namespace
}  // namespace heliadapt::model
