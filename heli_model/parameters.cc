#include "heli_model/parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/input_file.h"
#include "core/suggest.h"

namespace heliadapt::model {

std::string ReadWholeFile(const std::filesystem::path& path) {
  return ReadInputFile(path, "parameter file");
}

ParameterFile ParameterFile::Read(const std::filesystem::path& path) {
  std::string bytes = ReadWholeFile(path);
  ConfigNode root = ConfigNode::Parse(bytes, path.string());
  return {path, std::move(bytes), std::move(root)};
}

namespace detail {

ConfigNode OpenParameterFile(const ConfigNode& root, const std::string& model_kind,
                             std::string* set_name) {
  const std::string schema = root.Get<std::string>("schema");
  if (schema != "heliadapt.params/1") {
    throw root.Error("schema", "unsupported schema '" + schema + "': expected heliadapt.params/1");
  }
  const std::string kind = root.Get<std::string>("model");
  if (kind != model_kind) {
    throw root.Error("model", "this is a parameter file for '" + kind + "', expected '" + model_kind + "'");
  }
  *set_name = root.Get<std::string>("name");
  ConfigNode parameters = root.Child("parameters");
  if (!parameters.IsMap()) throw parameters.Error("", "expected a mapping of parameter names");
  return parameters;
}

void CheckRange(const std::string& file, const std::string& name, double value, double min,
                double max, bool integer, const std::string& unit, const std::string& context) {
  std::ostringstream problem;
  if (!std::isfinite(value) || value < min || value > max) {
    problem << "value " << value << " " << unit << " " << context
            << " is physically impossible: expected " << min << " <= " << name << " <= " << max
            << " " << unit;
    throw InputError(file, 0, name, problem.str());
  }
  if (integer && value != std::round(value)) {
    problem << "value " << value << " " << context << " must be a whole number";
    throw InputError(file, 0, name, problem.str());
  }
}

double ReadParameter(const ConfigNode& parameters, const std::string& name, const std::string& unit,
                     double min, double max, bool integer, std::string* source) {
  const ConfigNode entry = parameters.Child(name);
  if (!entry.IsMap()) throw entry.Error("", "expected {value: NUMBER, unit: \"" + unit + "\"}");
  const double value = entry.Get<double>("value");
  const std::string file_unit = entry.Get<std::string>("unit");
  if (file_unit != unit) {
    throw entry.Error("unit", "unit '" + file_unit + "' does not match: expected '" + unit + "'");
  }
  *source = entry.Get<std::string>("source", std::string());
  try {
    CheckRange(entry.file(), "parameters." + name, value, min, max, integer, unit, "");
  } catch (const InputError& error) {
    throw entry.Error("value", error.problem());
  }
  return value;
}

std::string QuoteYaml(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted.push_back('\\');
    quoted.push_back(c);
  }
  return quoted + "\"";
}

}  // namespace detail

InputError PerturbationError(const ParameterPerturbation& perturbation, const std::string& file,
                             const std::string& fallback_key, const std::string& problem) {
  if (perturbation.where.file.empty()) return InputError(file, 0, fallback_key, problem);
  return perturbation.where.Error(problem);
}

InputError CrossParameterError(const ParameterSource& source, const std::string& key, const std::string& problem,
                               const std::vector<std::string>& involved) {
  for (auto p = source.perturbations.rbegin(); p != source.perturbations.rend(); ++p) {
    if (p->where.file.empty() || std::find(involved.begin(), involved.end(), p->name) == involved.end()) continue;
    return PerturbationError(*p, source.file, key,
                             problem + " after this perturbation of " + p->name + " (parameter file " + source.file + ")");
  }
  return InputError(source.file, 0, key, problem);
}

namespace detail {

std::string UnknownParameterProblem(const std::string& name, const std::vector<std::string>& names,
                                    const std::string& model_kind, const std::string& file) {
  const std::string problem = "no parameter '" + name + "' in the " + model_kind + " parameter set " + file;
  if (const std::string suggestion = DidYouMean(name, names); !suggestion.empty()) return problem + suggestion;
  std::string list;
  for (const auto& candidate : names) list += (list.empty() ? "" : ", ") + candidate;
  return problem + "; its parameters: " + list;
}

std::string PerturbedRangeProblem(const ParameterPerturbation& perturbation, double before, double after,
                                  double min, double max, bool integer, const std::string& unit,
                                  const std::string& file) {
  std::ostringstream problem;
  problem << "scale " << perturbation.scale << " and offset " << perturbation.offset << " make "
          << perturbation.name << " = " << after << " " << unit << " (from " << before << " " << unit << " in "
          << file << "), which is physically impossible: ";
  if (std::isfinite(after) && after >= min && after <= max && integer) {
    problem << "it must be a whole number";
  } else {
    problem << "expected " << min << " <= " << perturbation.name << " <= " << max << " " << unit;
  }
  return problem.str();
}

}  // namespace detail

std::vector<ParameterPerturbation> ReadPerturbations(const ConfigNode& perturb) {
  std::vector<ParameterPerturbation> list;
  if (!perturb.IsMap()) throw perturb.Error("", "expected {NAME: {scale: S, offset: O}, ...}");
  for (const std::string& name : perturb.Keys()) {
    const ConfigNode entry = perturb.Child(name);
    ParameterPerturbation perturbation;
    perturbation.name = name;
    perturbation.where = perturb.Location(name);
    perturbation.scale = entry.GetInRange("scale", 1.0, 0.0, 100.0, "a factor in [0, 100]");
    perturbation.offset = entry.Get<double>("offset", 0.0);
    list.push_back(perturbation);
  }
  return list;
}

}  // namespace heliadapt::model
