#include "design/gain_file.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_file.h"

namespace heliadapt::design {
namespace {

nlohmann::json VectorToJsonLocal(const Eigen::VectorXd& v) {
  nlohmann::json list = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) list.push_back(v[i]);
  return list;
}

nlohmann::json SignalsToJson(const SignalLayout& layout) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : layout.signals()) list.push_back({{"name", s.name}, {"unit", s.unit}});
  return list;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw InputError(file_, 0, key, problem);
  }
  const nlohmann::json& At(const nlohmann::json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object() || !object.contains(key)) Fail(path + key, "missing");
    return object.at(key);
  }
  std::string String(const nlohmann::json& object, const std::string& key, const std::string& path) const {
    const auto& value = At(object, key, path);
    if (!value.is_string()) Fail(path + key, "must be a string");
    return value.get<std::string>();
  }
  double Number(const nlohmann::json& value, const std::string& key) const {
    if (!value.is_number()) Fail(key, "must be a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) Fail(key, "must be finite");
    return x;
  }
  SignalLayout Signals(const nlohmann::json& value, const std::string& key) const {
    if (!value.is_array()) Fail(key, "must be a list of {name, unit}");
    std::vector<SignalInfo> signals;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "].";
      SignalInfo info{String(value[i], "name", item), String(value[i], "unit", item), ""};
      if (!seen.insert(info.name).second) Fail(item + "name", "duplicate signal name '" + info.name + "'");
      signals.push_back(info);
    }
    return SignalLayout(std::move(signals));
  }
  Eigen::VectorXd Vector(const nlohmann::json& value, const std::string& key, std::size_t size) const {
    if (!value.is_array()) Fail(key, "must be a list of numbers");
    if (value.size() != size)
      Fail(key, "has " + std::to_string(value.size()) + " entries, " + std::to_string(size) + " expected");
    Eigen::VectorXd v(static_cast<Eigen::Index>(size));
    for (std::size_t i = 0; i < size; ++i) v[static_cast<Eigen::Index>(i)] = Number(value[i], key + "[" + std::to_string(i) + "]");
    return v;
  }
  Eigen::MatrixXd Matrix(const nlohmann::json& value, const std::string& key, std::size_t rows, std::size_t cols) const {
    if (!value.is_array() || value.size() != rows)
      Fail(key, "must be a list of " + std::to_string(rows) + " rows");
    Eigen::MatrixXd M(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (std::size_t i = 0; i < rows; ++i)
      M.row(static_cast<Eigen::Index>(i)) = Vector(value[i], key + "[" + std::to_string(i) + "]", cols).transpose();
    return M;
  }
  Eigen::VectorXcd Poles(const nlohmann::json& value, const std::string& key) const {
    if (!value.is_array()) Fail(key, "must be a list of [re, im] pairs");
    Eigen::VectorXcd poles(static_cast<Eigen::Index>(value.size()));
    for (std::size_t i = 0; i < value.size(); ++i) {
      const Eigen::VectorXd pair = Vector(value[i], key + "[" + std::to_string(i) + "]", 2);
      poles[static_cast<Eigen::Index>(i)] = {pair[0], pair[1]};
    }
    return poles;
  }

 private:
  std::string file_;
};

/// A SAX consumer that builds nothing and keeps the first error, where it was found and the
/// key path of the value being read then (e.g. "points[0].matrices.K.values[0][1]").
class JsonErrorFinder : public nlohmann::json_sax<nlohmann::json> {
 public:
  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(false); }
  bool key(string_t& name) override {
    stack_.back().key = name;
    return true;
  }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(true); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t byte, const std::string& last_token, const nlohmann::json::exception& error) override {
    position = byte;
    problem = error.what();
    if (!last_token.empty() && problem.find(last_token) == std::string::npos) problem += " at '" + last_token + "'";
    for (const Frame& frame : stack_) {
      if (frame.is_array) {
        path += "[" + std::to_string(frame.index) + "]";
      } else if (!frame.key.empty()) {
        path += (path.empty() ? "" : ".") + frame.key;
      }
    }
    return false;
  }

  std::string problem;
  std::size_t position = 0;  ///< bytes read when the error was found
  std::string path;          ///< dotted key path of the value being read

 private:
  struct Frame {
    bool is_array = false;
    std::size_t index = 0;
    std::string key;
  };
  bool Value() {
    if (!stack_.empty() && stack_.back().is_array) ++stack_.back().index;
    return true;
  }
  bool Open(bool is_array) {
    stack_.push_back({is_array, 0, ""});
    return true;
  }
  bool Close() {
    stack_.pop_back();
    return Value();
  }
  std::vector<Frame> stack_;
};

void CheckNames(const SignalLayout& actual, const std::vector<std::string>& expected, const std::string& key,
                const std::string& file) {
  if (expected.empty()) return;
  const auto names = actual.Names();
  if (names != expected) {
    std::ostringstream problem;
    problem << "signals do not match the plant: file has [";
    for (std::size_t i = 0; i < names.size(); ++i) problem << (i ? ", " : "") << names[i];
    problem << "], plant has [";
    for (std::size_t i = 0; i < expected.size(); ++i) problem << (i ? ", " : "") << expected[i];
    problem << "]";
    throw InputError(file, 0, key, problem.str());
  }
}

}  // namespace

const GainMatrix* GainPoint::Find(const std::string& name) const {
  for (const auto& matrix : matrices)
    if (matrix.name == name) return &matrix;
  return nullptr;
}

nlohmann::json PolesToJson(const Eigen::VectorXcd& poles) {
  nlohmann::json list = nlohmann::json::array();
  for (Eigen::Index i = 0; i < poles.size(); ++i) list.push_back({poles[i].real(), poles[i].imag()});
  return list;
}

nlohmann::json GainFileToJson(const GainFile& file) {
  nlohmann::json json;
  json["schema"] = kGainSchema;
  json["kind"] = file.kind;
  json["heliadapt_version"] = file.heliadapt_version;
  json["model"] = file.model;
  json["design_options"] = file.design_options;
  json["controller"] = file.controller;
  if (file.schedule) {
    json["schedule"] = {{"variable", file.schedule->variable},
                        {"unit", file.schedule->unit},
                        {"interpolation", file.schedule->interpolation}};
  } else {
    json["schedule"] = nullptr;
  }
  nlohmann::json points = nlohmann::json::array();
  for (const auto& point : file.points) {
    nlohmann::json p;
    if (point.schedule_value) p["schedule_value"] = *point.schedule_value;
    p["trim"] = {{"states", SignalsToJson(point.states)},
                 {"inputs", SignalsToJson(point.inputs)},
                 {"x0", VectorToJsonLocal(point.x0)},
                 {"u0", VectorToJsonLocal(point.u0)}};
    nlohmann::json matrices = nlohmann::json::object();
    for (const auto& matrix : point.matrices) {
      nlohmann::json values = nlohmann::json::array();
      for (Eigen::Index i = 0; i < matrix.values.rows(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (Eigen::Index j = 0; j < matrix.values.cols(); ++j) row.push_back(matrix.values(i, j));
        values.push_back(row);
      }
      matrices[matrix.name] = {{"description", matrix.description},
                               {"rows", SignalsToJson(matrix.rows)},
                               {"cols", SignalsToJson(matrix.cols)},
                               {"unit_rule", "entry (i, j) in rows[i].unit / cols[j].unit"},
                               {"values", values}};
    }
    p["matrices"] = matrices;
    p["poles_requested"] = PolesToJson(point.poles_requested);
    p["poles_achieved"] = PolesToJson(point.poles_achieved);
    p["residuals"] = point.residuals;
    points.push_back(p);
  }
  json["points"] = points;
  return json;
}

void WriteGainFile(const std::filesystem::path& path, const GainFile& file) {
  WriteFileAtomically(path, GainFileToJson(file).dump(2) + "\n");
}

GainFile GainFileFromJson(const nlohmann::json& json, const std::string& label) {
  const Reader r(label);
  if (!json.is_object()) r.Fail("", "a gain file is a JSON object");
  const std::string schema = r.String(json, "schema", "");
  if (schema != kGainSchema)
    r.Fail("schema", "is '" + schema + "'; this heliadapt reads '" + std::string(kGainSchema) + "'");
  GainFile file;
  file.kind = r.String(json, "kind", "");
  if (std::find(GainKinds().begin(), GainKinds().end(), file.kind) == GainKinds().end())
    r.Fail("kind", "unknown controller kind '" + file.kind + "'");
  file.heliadapt_version = r.String(json, "heliadapt_version", "");
  file.model = r.At(json, "model", "");
  if (!file.model.is_object()) r.Fail("model", "must be an object");
  r.String(file.model, "kind", "model.");
  file.design_options = r.At(json, "design_options", "");
  file.controller = r.At(json, "controller", "");
  const auto& schedule = r.At(json, "schedule", "");
  if (!schedule.is_null()) {
    GainSchedule s;
    s.variable = r.String(schedule, "variable", "schedule.");
    s.unit = r.String(schedule, "unit", "schedule.");
    s.interpolation = r.String(schedule, "interpolation", "schedule.");
    if (s.interpolation != "linear" && s.interpolation != "nearest")
      r.Fail("schedule.interpolation", "must be 'linear' or 'nearest'");
    file.schedule = s;
  }
  const auto& points = r.At(json, "points", "");
  if (!points.is_array() || points.empty()) r.Fail("points", "must be a non-empty list");
  if (!file.schedule && points.size() != 1) r.Fail("points", "a file without a schedule has exactly one point");
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string base = "points[" + std::to_string(k) + "].";
    const auto& p = points[k];
    GainPoint point;
    if (file.schedule) {
      point.schedule_value = r.Number(r.At(p, "schedule_value", base), base + "schedule_value");
      if (k > 0 && !(*point.schedule_value > *file.points.back().schedule_value))
        r.Fail(base + "schedule_value", "schedule values must increase");
    }
    const auto& trim = r.At(p, "trim", base);
    point.states = r.Signals(r.At(trim, "states", base + "trim."), base + "trim.states");
    point.inputs = r.Signals(r.At(trim, "inputs", base + "trim."), base + "trim.inputs");
    const auto& x0 = r.At(trim, "x0", base + "trim.");
    const auto& u0 = r.At(trim, "u0", base + "trim.");
    point.x0 = x0.empty() ? Eigen::VectorXd() : r.Vector(x0, base + "trim.x0", point.states.size());
    point.u0 = u0.empty() ? Eigen::VectorXd() : r.Vector(u0, base + "trim.u0", point.inputs.size());
    const auto& matrices = r.At(p, "matrices", base);
    if (!matrices.is_object()) r.Fail(base + "matrices", "must be an object");
    for (const auto& [name, m] : matrices.items()) {
      const std::string key = base + "matrices." + name;
      GainMatrix matrix;
      matrix.name = name;
      matrix.description = r.String(m, "description", key + ".");
      matrix.rows = r.Signals(r.At(m, "rows", key + "."), key + ".rows");
      matrix.cols = r.Signals(r.At(m, "cols", key + "."), key + ".cols");
      matrix.values = r.Matrix(r.At(m, "values", key + "."), key + ".values", matrix.rows.size(), matrix.cols.size());
      point.matrices.push_back(std::move(matrix));
    }
    point.poles_requested = r.Poles(r.At(p, "poles_requested", base), base + "poles_requested");
    point.poles_achieved = r.Poles(r.At(p, "poles_achieved", base), base + "poles_achieved");
    point.residuals = r.At(p, "residuals", base);
    if (!point.residuals.is_object()) r.Fail(base + "residuals", "must be an object");
    for (const auto& [name, value] : point.residuals.items())
      if (!value.is_null()) r.Number(value, base + "residuals." + name);
    if (k > 0) {
      // Every point of a schedule has the same signals and matrices.
      const GainPoint& first = file.points.front();
      if (point.states.Names() != first.states.Names() || point.inputs.Names() != first.inputs.Names())
        r.Fail(base + "trim", "signals differ from points[0]");
      if (point.matrices.size() != first.matrices.size()) r.Fail(base + "matrices", "differ from points[0]");
      for (const auto& matrix : point.matrices) {
        const GainMatrix* other = first.Find(matrix.name);
        if (!other || other->rows.Names() != matrix.rows.Names() || other->cols.Names() != matrix.cols.Names())
          r.Fail(base + "matrices." + matrix.name, "differs in name or signals from points[0]");
      }
    }
    file.points.push_back(std::move(point));
  }
  return file;
}

GainFile LoadGainFile(const std::filesystem::path& path) {
  const std::string label = path.string();
  const std::string text = ReadInputFile(path, "gain file", kMaxGainFileBytes);
  // A SAX pass first: nlohmann's DOM parser reports a number beyond double's range (1e400) as
  // out_of_range without its position; the SAX interface hands every error over with it.
  JsonErrorFinder finder;
  if (!nlohmann::json::sax_parse(text, &finder)) {
    const auto end = text.begin() + static_cast<std::ptrdiff_t>(std::min(finder.position, text.size()));
    const int line = 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
    throw InputError(label, line, finder.path, "not valid JSON: " + finder.problem);
  }
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(label, 0, "", std::string("not valid JSON: ") + error.what());
  }
  try {
    return GainFileFromJson(json, label);
  } catch (const nlohmann::json::exception& error) {
    // Every field is type-checked before it is read; this names what slipped through.
    throw InputError(label, 0, "", std::string("unexpected content: ") + error.what());
  }
}

void CheckGainFileMatches(const GainFile& file, const GainFileExpectation& expected, const std::string& label) {
  if (!expected.kind.empty() && file.kind != expected.kind)
    throw InputError(label, 0, "kind", "is '" + file.kind + "', '" + expected.kind + "' expected");
  // file.model is an object whose "kind" is text (GainFileFromJson checked both).
  const std::string model_kind = file.model.at("kind").get<std::string>();
  if (!expected.model_kind.empty() && model_kind != expected.model_kind)
    throw InputError(label, 0, "model.kind",
                     "designed for a '" + model_kind + "' model, loading for a '" + expected.model_kind + "' model");
  if (expected.parameter_sha256) {
    const nlohmann::json provenance = file.model.value("provenance", nlohmann::json::object());
    if (!provenance.is_object()) throw InputError(label, 0, "model.provenance", "must be an object {file, sha256, ...}");
    const auto text = [&](const char* key) -> std::string {
      if (!provenance.contains(key)) return "?";
      if (!provenance[key].is_string())
        throw InputError(label, 0, std::string("model.provenance.") + key, "must be text, found " + provenance[key].dump());
      return provenance[key].get<std::string>();
    };
    const std::string sha = text("sha256");
    if (sha != *expected.parameter_sha256)
      throw InputError(label, 0, "model.provenance.sha256",
                       "the gains were designed for parameter file " + text("file") + " (sha256 " + sha +
                           "), not for the plant's (sha256 " + *expected.parameter_sha256 + ")");
  }
  for (std::size_t k = 0; k < file.points.size(); ++k) {
    const std::string base = "points[" + std::to_string(k) + "].";
    CheckNames(file.points[k].states, expected.states, base + "trim.states", label);
    CheckNames(file.points[k].inputs, expected.inputs, base + "trim.inputs", label);
    for (const auto& name : expected.required_matrices)
      if (!file.points[k].Find(name)) throw InputError(label, 0, base + "matrices." + name, "missing");
  }
}

GainFile LoadGainFileFor(const std::filesystem::path& path, const GainFileExpectation& expected) {
  GainFile file = LoadGainFile(path);
  CheckGainFileMatches(file, expected, path.string());
  return file;
}

GainPoint InterpolateSchedule(const GainFile& file, double value) {
  HELIADAPT_CHECK(!file.points.empty(), "gain file without points");
  if (!file.schedule || file.points.size() == 1) return file.points.front();
  const auto& points = file.points;
  if (value <= *points.front().schedule_value) return points.front();
  if (value >= *points.back().schedule_value) return points.back();
  std::size_t k = 1;
  while (*points[k].schedule_value < value) ++k;
  const GainPoint &a = points[k - 1], &b = points[k];
  const double t = (value - *a.schedule_value) / (*b.schedule_value - *a.schedule_value);
  if (file.schedule->interpolation == "nearest") return t < 0.5 ? a : b;
  GainPoint result = a;
  result.schedule_value = value;
  auto blend = [t](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) -> Eigen::MatrixXd {
    if (x.size() != y.size()) return x;
    return (1.0 - t) * x + t * y;
  };
  result.x0 = blend(a.x0, b.x0);
  result.u0 = blend(a.u0, b.u0);
  for (auto& matrix : result.matrices) matrix.values = blend(matrix.values, b.Find(matrix.name)->values);
  result.poles_requested.resize(0);
  result.poles_achieved.resize(0);
  result.residuals = nlohmann::json::object();
  return result;
}

}  // namespace heliadapt::design
