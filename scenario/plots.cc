// The plots of a comparison: every commanded output against time (command, controllers,
// reference models), and the scenario's own plot requests (time series or x-y, in display units,
// with the nominal path of the position reference on x-y plots).
#include <cmath>
#include <limits>

#include "scenario/internal.h"
#include "scenario/report_parts.h"
#include "sim/markdown.h"
#include "sim/plot.h"

namespace heliadapt::scenario {
namespace {

// The trace column that holds a tracked output as the controller saw it.
int OutputColumn(const sim::TraceTable& trace, const std::string& name) {
  const int out = trace.Find(name + "_out");
  return out >= 0 ? out : trace.Find(name);
}

// "q + theta - 0.1 u" for a postcompensator row of more than one term (empty otherwise).
std::string Definition(const ScenarioConfig& config, const std::string& output) {
  for (const PostcompensatorSpec::Row& row : config.mfd.postcompensator.rows) {
    if (row.name != output || row.terms.size() < 2) continue;
    std::string text;
    for (const auto& [name, weight] : row.terms) {
      const double magnitude = std::abs(weight);
      text += text.empty() ? (weight < 0 ? "-" : "") : (weight < 0 ? " - " : " + ");
      if (magnitude != 1.0) text += sim::FormatSignificant(magnitude, 3) + " ";
      text += name;
    }
    return text;
  }
  return {};
}

// The command's display unit and scale (shown value = scale * SI value) for an output.
void DisplayOptions(const ScenarioConfig& config, const std::string& output, sim::ComparisonPlotOptions* options) {
  for (const sim::CommandSignal& command : config.scenario->commands) {
    if (command.name != output) continue;
    if (const auto factor = DisplayFactor(command.display_unit); factor && *factor != 1.0) {
      options->display_unit = command.display_unit;
      options->display_scale = 1.0 / *factor;
    }
  }
  // The NED down position reads as altitude, upward.
  if (output == "z" && config.sim_plant->states().Find("z") >= 0) {
    options->display_name = "altitude (-z)";
    options->display_unit = options->display_unit.empty() ? "m" : options->display_unit;
    options->display_scale = -options->display_scale;
  }
}

sim::PlotSeries Scaled(sim::PlotSeries s, double x_factor, double y_factor) {
  for (double& v : s.x) v /= x_factor;
  for (double& v : s.y) v /= y_factor;
  return s;
}

sim::PlotSpec RequestedPlot(const Verdict& verdict, const PlotRequest& request) {
  const ScenarioSpec& spec = *verdict.config->scenario;
  sim::PlotSpec plot;
  const double xf = DisplayFactor(request.x_unit).value_or(1.0), yf = DisplayFactor(request.unit).value_or(1.0);
  plot.title = request.title.empty() ? request.y + " vs " + request.x : request.title;
  for (std::size_t k = 0; k < verdict.controllers.size(); ++k) {
    const ControllerFigures& c = verdict.controllers[k];
    if (!c.flight) continue;
    const sim::TraceTable& trace = c.flight->result.trace;
    const int y = OutputColumn(trace, request.y);
    if (y < 0 || (request.x != "t" && OutputColumn(trace, request.x) < 0)) continue;
    const std::string y_column = trace.names()[y];
    const std::string y_unit = request.unit.empty() ? trace.units()[y] : request.unit;
    plot.y_label = request.y + " [" + y_unit + "]";
    if (request.x == "t") {
      plot.x_label = "t [s]";
      plot.series.push_back(Scaled(sim::TimeSeriesFromTrace(trace, y_column, c.name, request.t0_s, request.t1_s), 1.0, yf));
      sim::ControllerStyle(k, &plot.series.back());
    } else {
      const int x = OutputColumn(trace, request.x);
      const std::string x_unit = request.x_unit.empty() ? trace.units()[x] : request.x_unit;
      plot.x_label = request.x + " [" + x_unit + "]";
      plot.equal_aspect = request.x_unit == request.unit;
      plot.series.push_back(Scaled(
          sim::XYSeriesFromTrace(trace, trace.names()[x], y_column, c.name, request.t0_s, request.t1_s), xf, yf));
      sim::ControllerStyle(k, &plot.series.back());
    }
  }
  const auto reference = verdict.flown->nominal.find(spec.position_reference);
  if (reference != verdict.flown->nominal.end() && reference->second.simulated && request.x != "t") {
    const sim::TraceTable& trace = reference->second.result.trace;
    const int x = OutputColumn(trace, request.x), y = OutputColumn(trace, request.y);
    if (x >= 0 && y >= 0) {
      plot.series.push_back(Scaled(sim::XYSeriesFromTrace(trace, trace.names()[x], trace.names()[y],
                                                          "nominal (" + reference->first + " on the design model)",
                                                          request.t0_s, request.t1_s),
                                   xf, yf));
      plot.series.back().color = "#999999";
      plot.series.back().style = "dotted";
    }
  }
  const double stop = spec.options.adaptation_stop_s;
  if (request.x == "t" && std::isfinite(stop) && stop >= request.t0_s && stop <= request.t1_s) {
    plot.markers.push_back({stop, "adaptation stopped"});
  }
  return plot;
}

std::string PlotFileName(const PlotRequest& request) {
  if (!request.file.empty()) return request.file;
  std::string file = request.y + "_vs_" + request.x;
  if (request.windowed()) file += "_" + Fixed(request.t0_s, 0) + "_" + Fixed(request.t1_s, 0) + "s";
  return file + ".svg";
}

}  // namespace

// Each controller's error against the command (y - command), where a slow command hides it.
sim::PlotSpec ErrorPlot(const Verdict& verdict, const std::string& output, const sim::ComparisonPlotOptions& options) {
  sim::PlotSpec plot;
  const std::string shown = options.display_name.empty() ? output : options.display_name;
  plot.title = shown + ": error against the command (" + shown + " - command)";
  plot.x_label = "t [s]";
  for (std::size_t k = 0; k < verdict.controllers.size(); ++k) {
    const ControllerFigures& c = verdict.controllers[k];
    if (!c.flight) continue;
    const sim::TraceTable& trace = c.flight->result.trace;
    const int y = OutputColumn(trace, output), r = trace.Find(output + "_cmd");
    if (y < 0 || r < 0) continue;
    sim::PlotSeries series;
    series.label = c.name;
    for (std::size_t i = 0; i < trace.num_rows(); ++i) {
      series.x.push_back(trace.at(i, 0));
      series.y.push_back((trace.at(i, y) - trace.at(i, r)) * options.display_scale);
    }
    sim::ControllerStyle(k, &series);
    plot.y_label = "error [" + (options.display_unit.empty() ? trace.units()[y] : options.display_unit) + "]";
    plot.series.push_back(std::move(series));
  }
  if (std::isfinite(options.adaptation_stop_s)) plot.markers.push_back({options.adaptation_stop_s, "adaptation stopped"});
  return plot;
}

// One controller's demands on every limited input, as a fraction of the way from the middle of
// its limits to a limit (+-1 at the limits, drawn dotted), so inputs of different units share
// one axis and a demand beyond a limit shows at once. Empty when no input is limited.
sim::PlotSpec InputPlot(const ControllerFigures& c, const model::Plant& plant, double adaptation_stop_s) {
  sim::PlotSpec plot;
  plot.title = c.name + ": input demands, fraction of the way to the limit (+-1: at the limits)";
  plot.x_label = "t [s]";
  plot.y_label = "(U - middle) / half range [1]";
  const sim::TraceTable& trace = c.flight->result.trace;
  const Eigen::VectorXd low = plant.InputLowerBounds(), high = plant.InputUpperBounds();
  for (int i = 0; i < plant.num_inputs(); ++i) {
    const int column = trace.Find(plant.inputs()[i].name);
    if (column < 0 || !std::isfinite(low[i]) || !std::isfinite(high[i]) || !(high[i] > low[i])) continue;
    const double middle = 0.5 * (low[i] + high[i]), half = 0.5 * (high[i] - low[i]);
    sim::PlotSeries series;
    series.label = plant.inputs()[i].name;
    series.style = "solid";
    for (std::size_t r = 0; r < trace.num_rows(); ++r) {
      series.x.push_back(trace.at(r, 0));
      series.y.push_back((trace.at(r, column) - middle) / half);
    }
    plot.series.push_back(std::move(series));
  }
  if (plot.series.empty() || trace.num_rows() == 0) return {};
  const double t0 = trace.at(0, 0), t1 = trace.at(trace.num_rows() - 1, 0);
  for (const double level : {1.0, -1.0}) {
    plot.series.push_back({level > 0 ? "upper limit" : "lower limit", {t0, t1}, {level, level}, "dotted", "#000000"});
  }
  if (std::isfinite(adaptation_stop_s)) plot.markers.push_back({adaptation_stop_s, "adaptation stopped"});
  return plot;
}

std::vector<std::filesystem::path> WritePlots(const Verdict& verdict, const std::filesystem::path& dir) {
  const ScenarioSpec& spec = *verdict.config->scenario;
  std::filesystem::create_directories(dir / "plots");
  std::vector<std::filesystem::path> files;
  const double stop = spec.options.adaptation_stop_s;
  for (const auto& name : verdict.plotted_outputs) {
    std::vector<sim::NamedTrace> traces;
    for (std::size_t k = 0; k < verdict.controllers.size(); ++k) {
      const ControllerFigures& c = verdict.controllers[k];
      if (!c.flight) continue;
      const sim::TraceTable& trace = c.flight->result.trace;
      if (OutputColumn(trace, name) >= 0 && trace.Find(name + "_cmd") >= 0) {
        traces.push_back({c.name, &trace, static_cast<int>(k)});
      }
    }
    if (traces.empty()) continue;
    sim::ComparisonPlotOptions options;
    const std::string definition = Definition(*verdict.config, name);
    options.title = name + (definition.empty() ? "" : " = " + definition) + ": command, controllers, reference model";
    options.adaptation_stop_s = std::isfinite(stop) ? stop : std::numeric_limits<double>::quiet_NaN();
    DisplayOptions(*verdict.config, name, &options);
    const std::filesystem::path path = std::filesystem::path("plots") / (name + ".svg");
    sim::WriteSvg(dir / path, sim::ComparisonTimePlot(traces, name, options));
    files.push_back(path);
    const std::filesystem::path error_path = std::filesystem::path("plots") / (name + "_error.svg");
    sim::WriteSvg(dir / error_path, ErrorPlot(verdict, name, options));
    files.push_back(error_path);
  }
  for (const ControllerFigures& c : verdict.controllers) {
    if (!c.flight) continue;
    const sim::PlotSpec plot = InputPlot(c, *verdict.config->sim_plant, stop);
    if (plot.series.empty()) continue;
    const std::filesystem::path path = std::filesystem::path("plots") / ("inputs_" + c.name + ".svg");
    sim::WriteSvg(dir / path, plot);
    files.push_back(path);
  }
  for (const PlotRequest& request : spec.plots) {
    const sim::PlotSpec plot = RequestedPlot(verdict, request);
    if (plot.series.empty()) continue;
    const std::filesystem::path path = std::filesystem::path("plots") / PlotFileName(request);
    sim::WriteSvg(dir / path, plot);
    files.push_back(path);
  }
  return files;
}

}  // namespace heliadapt::scenario
