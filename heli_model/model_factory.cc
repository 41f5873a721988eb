#include "heli_model/model_factory.h"

#include "core/data_path.h"
#include "core/suggest.h"
#include "heli_model/amc_rov.h"
#include "heli_model/helicopter.h"
#include "heli_model/linear_plant.h"
#include "heli_model/quadrotor.h"

namespace heliadapt::model {

std::unique_ptr<Plant> MakePlant(const std::filesystem::path& parameter_file,
                                 const PlantOptions& options) {
  const ParameterFile file = ParameterFile::Read(parameter_file);
  const ConfigNode& header = file.root;
  const std::string kind = header.GetChoice("model", {"helicopter", "quadrotor", "amc_rov"});
  if (kind == "helicopter") {
    HelicopterOptions helicopter_options;
    helicopter_options.servos = options.servos;
    helicopter_options.rate_limits = options.rate_limits;
    return std::make_unique<PlantAdapter<Helicopter>>(
        Helicopter::FromFile(file, options.perturbations, helicopter_options));
  }
  if (options.servos) {
    throw header.Error("model", "servos: true is for the helicopter; the " + kind + " has none");
  }
  if (kind == "amc_rov") {
    return std::make_unique<PlantAdapter<AmcRov>>(AmcRov::FromFile(file, options.perturbations));
  }
  return std::make_unique<PlantAdapter<Quadrotor>>(
      Quadrotor::FromFile(file, options.perturbations));
}

namespace {

// A plant shared by several owners (an immutable inline plant handed out by MakePlant).
class SharedPlant final : public Plant {
 public:
  explicit SharedPlant(std::shared_ptr<const Plant> inner) : inner_(std::move(inner)) {}
  std::string kind() const override { return inner_->kind(); }
  const SignalLayout& states() const override { return inner_->states(); }
  const SignalLayout& inputs() const override { return inner_->inputs(); }
  const SignalLayout& outputs() const override { return inner_->outputs(); }
  const std::vector<int>& output_state_indices() const override { return inner_->output_state_indices(); }
  void Derivatives(const double* x, const double* u, double* xdot) const override { inner_->Derivatives(x, u, xdot); }
  void Derivatives(const Jet* x, const Jet* u, Jet* xdot) const override { inner_->Derivatives(x, u, xdot); }
  bool FeelsWind() const override { return inner_->FeelsWind(); }
  void Derivatives(const double* x, const double* u, const double* v_wind_B_m_s, double* xdot) const override {
    inner_->Derivatives(x, u, v_wind_B_m_s, xdot);
  }
  Eigen::VectorXd NominalState() const override { return inner_->NominalState(); }
  Eigen::VectorXd NominalInput() const override { return inner_->NominalInput(); }
  Eigen::VectorXd InputLowerBounds() const override { return inner_->InputLowerBounds(); }
  Eigen::VectorXd InputUpperBounds() const override { return inner_->InputUpperBounds(); }
  Eigen::VectorXd InputRateLimits() const override { return inner_->InputRateLimits(); }
  void RateLimitedInputs(const double* x, bool* limited) const override { inner_->RateLimitedInputs(x, limited); }
  double Mass(const double* x) const override { return inner_->Mass(x); }
  nlohmann::json ParametersJson() const override { return inner_->ParametersJson(); }
  nlohmann::json ProvenanceJson() const override { return inner_->ProvenanceJson(); }
  const Plant& Unwrapped() const override { return inner_->Unwrapped(); }

 private:
  std::shared_ptr<const Plant> inner_;
};

}  // namespace

ModelSpec ReadModelSpec(const ConfigNode& model_node) {
  ModelSpec spec;
  if (IsLinearPlantConfig(model_node)) {
    spec.inline_plant = MakeLinearPlantFromConfig(model_node);
    return spec;
  }
  std::string name;
  if (model_node.IsScalar()) {
    name = model_node.As<std::string>();
  } else {
    name = model_node.Get<std::string>("params");
    if (auto perturb = model_node.OptionalChild("perturb")) spec.options.perturbations = ReadPerturbations(*perturb);
    spec.options.servos = model_node.Get<bool>("servos", false);
    spec.options.rate_limits = model_node.Get<bool>("rate_limits", false);
    if (spec.options.rate_limits && !spec.options.servos)
      throw model_node.Error("rate_limits", "servo rate limits need servos: true");
  }
  spec.file = ResolveModelFile(name, model_node.directory());
  if (spec.file.empty()) {
    std::string known;
    for (const auto& shipped : ShippedModelNames()) known += (known.empty() ? "" : ", ") + shipped;
    throw model_node.Error(model_node.IsScalar() ? "" : "params",
                           "no parameter file '" + name + "'" + DidYouMean(name, ShippedModelNames()) +
                               " (give a path, or one of: " + known + ")");
  }
  return spec;
}

std::unique_ptr<Plant> MakePlant(const ModelSpec& spec) {
  if (!spec.inline_plant) return MakePlant(spec.file, spec.options);
  if (!spec.options.perturbations.empty()) {
    throw InputError("", 0, "perturb." + spec.options.perturbations.front().name,
                     "a linear plant given inline has no named parameters to perturb");
  }
  return std::make_unique<SharedPlant>(spec.inline_plant);
}

std::unique_ptr<Plant> MakePlantFromConfig(const ConfigNode& model_node) {
  if (IsLinearPlantConfig(model_node)) return MakeLinearPlantFromConfig(model_node);
  return MakePlant(ReadModelSpec(model_node));
}

}  // namespace heliadapt::model
