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
  const ConfigNode header = ConfigNode::Parse(ReadWholeFile(parameter_file), parameter_file.string());
  const std::string kind = header.GetChoice("model", {"helicopter", "quadrotor", "amc_rov"});
  if (kind == "helicopter") {
    HelicopterOptions helicopter_options;
    helicopter_options.servos = options.servos;
    helicopter_options.rate_limits = options.rate_limits;
    return std::make_unique<PlantAdapter<Helicopter>>(
        Helicopter::FromFile(parameter_file, options.perturbations, helicopter_options));
  }
  if (options.servos) {
    throw header.Error("model", "servos: true is for the helicopter; the " + kind + " has none");
  }
  if (kind == "amc_rov") {
    return std::make_unique<PlantAdapter<AmcRov>>(AmcRov::FromFile(parameter_file, options.perturbations));
  }
  return std::make_unique<PlantAdapter<Quadrotor>>(
      Quadrotor::FromFile(parameter_file, options.perturbations));
}

ModelSpec ReadModelSpec(const ConfigNode& model_node) {
  if (IsLinearPlantConfig(model_node)) {
    throw model_node.Error("", "a linear plant has no parameter file: this command needs one (parameter "
                               "perturbations and uncertainty boxes act on parameter files)");
  }
  std::string name;
  ModelSpec spec;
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

std::unique_ptr<Plant> MakePlant(const ModelSpec& spec) { return MakePlant(spec.file, spec.options); }

std::unique_ptr<Plant> MakePlantFromConfig(const ConfigNode& model_node) {
  if (IsLinearPlantConfig(model_node)) return MakeLinearPlantFromConfig(model_node);
  return MakePlant(ReadModelSpec(model_node));
}

}  // namespace heliadapt::model
