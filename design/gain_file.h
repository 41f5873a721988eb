#pragma once
// Gain files: the versioned JSON format every design writes and every controller loads
// (schema "heliadapt.gains/1", documented in docs/gain_file_format.md).
//
// A file holds one controller kind, the model it was designed for (kind, parameter file and
// its SHA-256, perturbations), the design options, and one operating point (or, for a gain
// schedule, several, each with its scheduling-variable value and the interpolation rule).
// Each point carries its trim (x0, u0 with signal names and units), its named matrices (each
// with the names and units of the signals of its rows and columns: entry (i, j) has unit
// row_unit_i / col_unit_j), requested and achieved poles as (re, im) pairs and residuals.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/signals.h"

namespace heliadapt::design {

inline constexpr const char* kGainSchema = "heliadapt.gains/1";

/// The controller kinds a gain file may hold.
inline const std::vector<std::string>& GainKinds() {
  static const std::vector<std::string> kinds = {"lq", "dynamic_inversion", "fixed_pp", "bezout"};
  return kinds;
}

struct GainMatrix {
  std::string name;         ///< e.g. "K"
  std::string description;  ///< the equation it enters
  SignalLayout rows;        ///< signals the product is in (e.g. the inputs)
  SignalLayout cols;        ///< signals it multiplies (e.g. the states)
  Eigen::MatrixXd values;   ///< rows.size() x cols.size()
};

struct GainPoint {
  std::optional<double> schedule_value;  ///< value of the scheduling variable (schedules only)
  SignalLayout states, inputs;
  Eigen::VectorXd x0, u0;                ///< trim, in `states` / `inputs` (may be empty)
  std::vector<GainMatrix> matrices;
  Eigen::VectorXcd poles_requested, poles_achieved;
  nlohmann::json residuals = nlohmann::json::object();  ///< name -> number
  /// The matrix named `name`; nullptr when absent.
  const GainMatrix* Find(const std::string& name) const;
};

struct GainSchedule {
  std::string variable;              ///< e.g. "u" (a state name) or "psi_dot"
  std::string unit;
  std::string interpolation = "linear";  ///< "linear" (clamped at the ends) or "nearest"
};

struct GainFile {
  std::string kind;
  std::string heliadapt_version;
  nlohmann::json model = nlohmann::json::object();    ///< {"kind", "provenance": {...}}
  nlohmann::json design_options = nlohmann::json::object();
  nlohmann::json controller = nlohmann::json::object();  ///< kind-specific scalars (nu, r_q...)
  std::optional<GainSchedule> schedule;
  std::vector<GainPoint> points;  ///< one, or the schedule's points in increasing value
};

nlohmann::json GainFileToJson(const GainFile& file);
/// Writes the file whole or not at all (core/atomic_file.h).
void WriteGainFile(const std::filesystem::path& path, const GainFile& file);

/// Parses and validates (schema version, kind, dimensions against the signal lists, names
/// unique, all numbers finite, schedule values increasing). Throws InputError(file, 0, key,
/// problem) naming the JSON key path.
GainFile GainFileFromJson(const nlohmann::json& json, const std::string& file_label);
/// Largest gain file read: 64 MiB (a schedule of a thousand points of 30-state designs is a
/// few MiB).
inline constexpr std::size_t kMaxGainFileBytes = std::size_t{64} << 20;
/// Reads and validates a gain file. Every problem is an InputError naming the file (and the
/// line for JSON syntax or a number beyond double's range, the key for content): also a
/// folder, a device or a file over kMaxGainFileBytes; no exception of the JSON library escapes.
GainFile LoadGainFile(const std::filesystem::path& path);

/// What a loader requires of a file (empty fields are not checked).
struct GainFileExpectation {
  std::string kind;
  std::string model_kind;
  std::vector<std::string> states, inputs;
  std::optional<std::string> parameter_sha256;  ///< set to refuse a design for another file
  std::vector<std::string> required_matrices;
};

/// Throws InputError(file_label, 0, key, problem) when `file` does not fit `expected`.
void CheckGainFileMatches(const GainFile& file, const GainFileExpectation& expected,
                          const std::string& file_label);
GainFile LoadGainFileFor(const std::filesystem::path& path, const GainFileExpectation& expected);

/// The point's matrices interpolated at `value` by the file's rule (a single-point file
/// returns its point). Matrices are interpolated entry by entry, x0/u0 likewise.
GainPoint InterpolateSchedule(const GainFile& file, double value);

/// [[re, im], ...]
nlohmann::json PolesToJson(const Eigen::VectorXcd& poles);

}  // namespace heliadapt::design
