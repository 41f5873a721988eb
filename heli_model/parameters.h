#pragma once
// Physical parameter sets loaded from files: parameters are const structs, loaded from
// files, and the state lives outside the model. A model declares its parameters once, as a table of ParameterSpec
// (name, unit, member, physical range, meaning); loading, printing, perturbation and
// round-tripping all work from that table, so a parameter cannot exist in the struct and be
// missing from the file format.
//
// File format (YAML, schema heliadapt.params/1):
//   schema: heliadapt.params/1
//   model: helicopter            # which model the set is for
//   name: X-Cell 60 class        # free text
//   parameters:
//     m_e: {value: 8.40, unit: kg, source: "est. (tank about 0.5 l)"}
//     ...
// Every parameter of the table must be present, no other may be, and `unit` must equal the
// table's unit exactly (no silent unit conversion).

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/config.h"
#include "core/sha256.h"

namespace heliadapt::model {

template <typename Params>
struct ParameterSpec {
  const char* name;         ///< key in the file, e.g. "m_e"
  const char* unit;         ///< exact unit text, e.g. "kg", "kg m^2", "1"
  double Params::*member;   ///< where the value lives
  double min;               ///< smallest physically possible value (inclusive)
  double max;               ///< largest physically possible value (inclusive)
  const char* description;  ///< meaning, one line
  bool integer = false;     ///< value must be a whole number (blade counts)
};

/// One perturbation of a named parameter: value = value * scale + offset (paper section IV:
/// +2 % and +20 % on mass and Iyy are scale 1.02 and 1.2).
struct ParameterPerturbation {
  std::string name;
  double scale = 1.0;
  double offset = 0.0;  ///< in the parameter's own unit
  /// Where it was given (a configuration's `perturb:` entry, key e.g. "model.perturb.Iyy"),
  /// so that an unknown name or an impossible result is reported there; empty file when it was
  /// made in code (uncertainty-box corners).
  ConfigLocation where{};
};

/// The InputError for `problem` at the configuration entry of `perturbation`, or, when it
/// was not read from a configuration, at `file` (the parameter file) and key `fallback_key`.
InputError PerturbationError(const ParameterPerturbation& perturbation, const std::string& file,
                             const std::string& fallback_key, const std::string& problem);

/// Metadata of a loaded parameter set.
struct ParameterSource {
  std::string file;                     ///< path it was loaded from
  std::string name;                     ///< the file's `name`
  std::string sha256;                   ///< hash of the file's bytes (gain files record it)
  std::vector<std::string> sources;     ///< per-parameter `source` text, table order
  std::vector<ParameterPerturbation> perturbations;  ///< applied after loading
};

/// Reads the whole file (a regular file of at most kMaxConfigBytes, core/input_file.h); throws
/// InputError when it cannot be read.
std::string ReadWholeFile(const std::filesystem::path& path);

/// A parameter file read and parsed once: MakePlant reads its `model:` to choose the model and
/// hands the same document to the model's loader (a parse of the 6.5 kB helicopter file costs
/// about as much as the whole trim computation).
struct ParameterFile {
  std::filesystem::path path;
  std::string bytes;   ///< the file's bytes (hashed into ParameterSource::sha256)
  ConfigNode root;     ///< the parsed document
  /// Reads and parses `path`. Throws InputError when it cannot be read or is not YAML.
  static ParameterFile Read(const std::filesystem::path& path);
};

namespace detail {
/// Shared, table-independent part of the loader: validates the header and returns the
/// `parameters` node. Throws InputError.
ConfigNode OpenParameterFile(const ConfigNode& root, const std::string& model_kind,
                             std::string* set_name);
double ReadParameter(const ConfigNode& parameters, const std::string& name, const std::string& unit,
                     double min, double max, bool integer, std::string* source);
void CheckRange(const std::string& file, const std::string& name, double value, double min,
                double max, bool integer, const std::string& unit, const std::string& context);
}  // namespace detail

/// Loads a parameter file for `model_kind` against `table`. Throws InputError naming the file,
/// line and key for a missing, unknown, mis-united, non-finite or out-of-range value.
template <typename Params, std::size_t N>
Params LoadParameters(const ParameterFile& file, const std::string& model_kind,
                      const ParameterSpec<Params> (&table)[N], ParameterSource* source) {
  const std::filesystem::path& path = file.path;
  const std::string& bytes = file.bytes;
  const ConfigNode& root = file.root;
  std::string set_name;
  const ConfigNode parameters = detail::OpenParameterFile(root, model_kind, &set_name);
  Params params{};
  ParameterSource meta;
  meta.file = path.string();
  meta.name = set_name;
  meta.sha256 = Sha256Hex(bytes);
  for (const auto& spec : table) {
    std::string text;
    params.*spec.member = detail::ReadParameter(parameters, spec.name, spec.unit, spec.min,
                                                spec.max, spec.integer, &text);
    meta.sources.push_back(text);
  }
  root.CheckAllKeysUsed();
  if (source != nullptr) *source = std::move(meta);
  return params;
}

/// LoadParameters on the file at `path`, read and parsed here.
template <typename Params, std::size_t N>
Params LoadParameters(const std::filesystem::path& path, const std::string& model_kind,
                      const ParameterSpec<Params> (&table)[N], ParameterSource* source) {
  return LoadParameters(ParameterFile::Read(path), model_kind, table, source);
}

namespace detail {
/// "no parameter 'NAME' in the MODEL parameter set FILE" with the closest names of `names`.
std::string UnknownParameterProblem(const std::string& name, const std::vector<std::string>& names,
                                    const std::string& model_kind, const std::string& file);
/// The value after a perturbation is outside [min, max] or not whole: what, from what, why.
std::string PerturbedRangeProblem(const ParameterPerturbation& perturbation, double before, double after,
                                  double min, double max, bool integer, const std::string& unit,
                                  const std::string& file);
}  // namespace detail

/// Applies perturbations by name (value * scale + offset). Throws InputError at the
/// perturbation's configuration entry (PerturbationError; the parameter file `where` when it
/// has none) for an unknown name or a result outside the physical range.
template <typename Params, std::size_t N>
void ApplyPerturbations(const std::vector<ParameterPerturbation>& perturbations,
                        const ParameterSpec<Params> (&table)[N], const std::string& model_kind,
                        const std::string& where, Params* params, ParameterSource* source) {
  for (const auto& perturbation : perturbations) {
    const ParameterSpec<Params>* found = nullptr;
    for (const auto& spec : table) {
      if (perturbation.name == spec.name) found = &spec;
    }
    if (found == nullptr) {
      std::vector<std::string> names;
      for (const auto& spec : table) names.push_back(spec.name);
      throw PerturbationError(perturbation, where, "perturb." + perturbation.name,
                              detail::UnknownParameterProblem(perturbation.name, names, model_kind, where));
    }
    double& value = params->*found->member;
    const double before = value;
    value = value * perturbation.scale + perturbation.offset;
    const bool whole = !found->integer || value == std::round(value);
    if (!std::isfinite(value) || value < found->min || value > found->max || !whole) {
      throw PerturbationError(perturbation, where, found->name,
                              detail::PerturbedRangeProblem(perturbation, before, value, found->min, found->max,
                                                            found->integer, found->unit, where));
    }
    if (source != nullptr) source->perturbations.push_back(perturbation);
  }
}

/// The InputError for a broken cross-parameter constraint (`problem`, about `key`) that
/// involves the parameters `involved`: at the configuration entry of the last perturbation of
/// one of them when there is one (the perturbation broke it), else at source.file and `key`.
InputError CrossParameterError(const ParameterSource& source, const std::string& key, const std::string& problem,
                               const std::vector<std::string>& involved);

/// Reads `perturb: {NAME: {scale: S, offset: O}, ...}` from a configuration node.
std::vector<ParameterPerturbation> ReadPerturbations(const ConfigNode& perturb);

/// {"NAME": {"value", "unit", "description", "source"}...}
template <typename Params, std::size_t N>
nlohmann::json ParametersToJson(const Params& params, const ParameterSpec<Params> (&table)[N],
                                const ParameterSource* source) {
  nlohmann::json json = nlohmann::json::object();
  for (std::size_t i = 0; i < N; ++i) {
    const auto& spec = table[i];
    json[spec.name] = {{"value", params.*spec.member}, {"unit", spec.unit},
                       {"description", spec.description}};
    if (source != nullptr && i < source->sources.size()) json[spec.name]["source"] = source->sources[i];
  }
  return json;
}

/// Writes a parameter file that LoadParameters reads back to the same values (round trip).
template <typename Params, std::size_t N>
std::string ParametersToYaml(const Params& params, const ParameterSpec<Params> (&table)[N],
                             const std::string& model_kind, const std::string& set_name,
                             const ParameterSource* source);

}  // namespace heliadapt::model

#include "heli_model/parameters_inl.h"
