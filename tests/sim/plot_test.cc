#include "sim/plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"

namespace heliadapt::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// A tiny XML check: tags balance, attribute quotes pair, '&' only starts the five entities.
// Returns an empty string when well-formed, else what is wrong.
std::string XmlProblem(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t i = 0;
  while (i < xml.size()) {
    if (xml[i] == '&') {
      bool known = false;
      for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
        known |= xml.compare(i, std::strlen(e), e) == 0;
      if (!known) return "bare & at " + std::to_string(i);
      ++i;
      continue;
    }
    if (xml[i] == '>') return "stray > at " + std::to_string(i);
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 5, "<?xml") == 0) {
      const auto end = xml.find("?>", i);
      if (end == std::string::npos) return "unterminated <?xml";
      i = end + 2;
      continue;
    }
    const auto end = xml.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = xml.substr(i + 1, end - i - 1);
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "odd quotes in <" + tag + ">";
    if (tag.find('<') != std::string::npos) return "< inside tag <" + tag + ">";
    if (!tag.empty() && tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) {
        return "</" + tag.substr(1) + "> closes " +
               (open.empty() ? std::string("nothing") : open.back());
      }
      open.pop_back();
    } else if (tag.empty() || tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
    i = end + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  return "";
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

// The points of every <path d="..."> in order, in pixels.
std::vector<std::vector<std::pair<double, double>>> Paths(const std::string& svg) {
  std::vector<std::vector<std::pair<double, double>>> paths;
  for (auto pos = svg.find("<path d=\""); pos != std::string::npos;
       pos = svg.find("<path d=\"", pos + 1)) {
    const auto begin = pos + 9, end = svg.find('"', begin);
    std::string d = svg.substr(begin, end - begin);
    for (char& c : d) {
      if (c == 'M' || c == 'L' || c == ',') c = ' ';
    }
    std::istringstream in(d);
    std::vector<std::pair<double, double>> points;
    double x, y;
    while (in >> x >> y) points.emplace_back(x, y);
    paths.push_back(std::move(points));
  }
  return paths;
}

PlotSpec ExampleSpec() {
  PlotSpec spec;
  spec.title = "Task 1: forward speed <u> & reference";
  spec.x_label = "t [s]";
  spec.y_label = "u [ft/s]";
  const char* names[] = {"reference model", "adaptive", "lq", "di"};
  for (int k = 0; k < 4; ++k) {
    PlotSeries s;
    s.label = names[k];
    for (int i = 0; i <= 2000; ++i) {
      const double t = 0.05 * i;
      s.x.push_back(t);
      s.y.push_back(28.0 + 12.0 * (1.0 - std::exp(-t / (2.0 + k))) + 0.3 * k * std::sin(t));
    }
    spec.series.push_back(std::move(s));
  }
  spec.markers.push_back({60.0, "adaptation stopped"});
  spec.windows.push_back({0.0, 20.0, "first cycle"});
  return spec;
}

TEST(PlotTest, SvgIsWellFormedAndHasEveryLabel) {
  const PlotSpec spec = ExampleSpec();
  const std::string svg = RenderSvg(spec);
  EXPECT_EQ(XmlProblem(svg), "");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("version=\"1.1\""), std::string::npos);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_NE(svg.find("Task 1: forward speed &lt;u&gt; &amp; reference"), std::string::npos);
  EXPECT_NE(svg.find(">t [s]<"), std::string::npos);
  EXPECT_NE(svg.find(">u [ft/s]<"), std::string::npos);
  for (const auto& s : spec.series)
    EXPECT_NE(svg.find(">" + s.label + "<"), std::string::npos) << s.label;
  EXPECT_NE(svg.find(">adaptation stopped<"), std::string::npos);
  EXPECT_NE(svg.find(">first cycle<"), std::string::npos);
  EXPECT_EQ(Count(svg, "<path d="), 4u);
  EXPECT_EQ(Lower(svg).find("nan"), std::string::npos);
  EXPECT_EQ(Lower(svg).find("inf"), std::string::npos);
}

TEST(PlotTest, XmlCheckCatchesBrokenDocuments) {  // the checker above must be able to fail
  EXPECT_NE(XmlProblem("<svg><g></svg>"), "");
  EXPECT_NE(XmlProblem("<svg><text>a & b</text></svg>"), "");
  EXPECT_NE(XmlProblem("<svg><rect x=\"1/></svg>"), "");
  EXPECT_EQ(XmlProblem("<svg><g><rect x=\"1\"/></g></svg>"), "");
}

TEST(PlotTest, NonFinitePointsBreakTheLineAndNeverReachTheSvg) {
  PlotSpec spec;
  PlotSeries s;
  s.label = "broken";
  s.x = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  s.y = {0, 1, kNaN, 3, 4, std::numeric_limits<double>::infinity(), 6, kNaN, 8, 9};
  s.x[8] = -std::numeric_limits<double>::infinity();  // x non-finite too: (8, 8) is dropped
  spec.series.push_back(s);
  spec.markers.push_back({kNaN, "never drawn"});
  const std::string svg = RenderSvg(spec);
  EXPECT_EQ(XmlProblem(svg), "");
  EXPECT_EQ(Lower(svg).find("nan"), std::string::npos);
  EXPECT_EQ(Lower(svg).find("inf"), std::string::npos);
  // Runs: {0,1}, {3,4}, {6}, {9}: two sub-paths and two isolated points as dots.
  const auto paths = Paths(svg);
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(paths[0].size(), 4u);
  EXPECT_EQ(Count(svg, " M"), 1u);
  EXPECT_EQ(Count(svg, "<circle"), 2u);
  EXPECT_EQ(svg.find("never drawn"), std::string::npos);
  // The y axis covers only the finite data 0..9.
  const PlotAxes axes = ComputePlotAxes(spec);
  EXPECT_LE(axes.y_min, 0.0);
  EXPECT_GE(axes.y_max, 9.0);
  EXPECT_LT(axes.y_max, 20.0);
}

bool IsNiceStep(double step) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double m = step / magnitude;
  return std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9;
}

TEST(PlotTest, TicksAreNiceNumbersCoveringTheRange) {
  const std::vector<std::pair<double, double>> ranges = {
      {0, 97}, {-0.33, 0.71}, {28, 40},       {1e-4, 3.7e-4}, {-12345, 67890},
      {5, 5},  {0, 0},        {8.53, 8.5301}, {-3, -2.2}};
  for (auto [lo, hi] : ranges) {
    const std::vector<double> ticks = NiceTicks(lo, hi, 6);
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    EXPECT_LE(ticks.front(), lo) << lo << " " << hi;
    EXPECT_GE(ticks.back(), hi) << lo << " " << hi;
    EXPECT_LE(ticks.size(), 13u) << lo << " " << hi;
    const double step = (ticks.back() - ticks.front()) / static_cast<double>(ticks.size() - 1);
    EXPECT_TRUE(IsNiceStep(step)) << step;
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      const double k = ticks[i] / step;
      EXPECT_NEAR(k, std::round(k), 1e-5) << ticks[i] << " is not a multiple of " << step;
      if (i > 0) {
        EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-6 * std::abs(step));
      }
    }
  }
  EXPECT_EQ(NiceTicks(0, 97, 6), (std::vector<double>{0, 20, 40, 60, 80, 100}));
  EXPECT_EQ(FormatTick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(FormatTick(-1e-17, 0.05), "0.00");
  EXPECT_EQ(FormatTick(40, 20), "40");
}

TEST(PlotTest, AxesCoverDataMarkersAndWindowsAndTickLabelsAppear) {
  PlotSpec spec = ExampleSpec();
  spec.markers.push_back({123.0, "late marker"});
  const PlotAxes axes = ComputePlotAxes(spec);
  EXPECT_LE(axes.x_min, 0.0);
  EXPECT_GE(axes.x_max, 123.0);
  EXPECT_LE(axes.y_min, 28.0);
  EXPECT_GE(axes.y_max, 40.0);
  EXPECT_EQ(axes.x_ticks.front(), axes.x_min);
  EXPECT_EQ(axes.x_ticks.back(), axes.x_max);
  const std::string svg = RenderSvg(spec);
  for (double t : axes.y_ticks) {
    EXPECT_NE(svg.find(">" + FormatTick(t, axes.y_ticks[1] - axes.y_ticks[0]) + "</text>"),
              std::string::npos)
        << t;
  }
}

TEST(PlotTest, DecimationKeepsTheExtremesOfALongTimeSeries) {
  PlotSpec spec;
  PlotSeries s;
  s.label = "long";
  const std::size_t n = 200000;
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back(1e-3 * static_cast<double>(i));
    s.y.push_back(std::sin(1e-3 * static_cast<double>(i)));
  }
  s.y[123457] = 5.0;  // one-sample spikes that a stride would miss
  s.y[150001] = -7.0;
  spec.series.push_back(s);
  const auto kept = DecimateIndices(s.x, s.y, 0, n, 0.0, 200.0, -7.0, 5.0, 700.0, 400.0);
  EXPECT_LT(kept.size(), 4u * 702u);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_NE(std::find(kept.begin(), kept.end(), 123457u), kept.end());
  EXPECT_NE(std::find(kept.begin(), kept.end(), 150001u), kept.end());
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), n - 1);

  const std::string svg = RenderSvg(spec);
  const PlotAxes axes = ComputePlotAxes(spec);
  const auto paths = Paths(svg);
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_LE(paths[0].size(), spec.max_points);
  double top = 1e9, bottom = -1e9;
  for (auto [x, y] : paths[0]) {
    top = std::min(top, y);
    bottom = std::max(bottom, y);
  }
  const double y_of_5 = axes.box_top_px + (axes.y_max - 5.0) * axes.y_px_per_unit();
  const double y_of_m7 = axes.box_top_px + (axes.y_max + 7.0) * axes.y_px_per_unit();
  EXPECT_NEAR(top, y_of_5, 0.01);
  EXPECT_NEAR(bottom, y_of_m7, 0.01);
}

TEST(PlotTest, DecimationOfACurveStaysWithinHalfAPixel) {
  PlotSpec spec;
  spec.equal_aspect = true;
  PlotSeries s;
  s.label = "circle";
  const int n = 100000;
  for (int i = 0; i <= n; ++i) {
    s.x.push_back(10.0 * std::cos(2 * kPi * i / n));
    s.y.push_back(10.0 * std::sin(2 * kPi * i / n));
  }
  spec.series.push_back(s);
  const PlotAxes axes = ComputePlotAxes(spec);
  const auto paths = Paths(RenderSvg(spec));
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_LT(paths[0].size(), 4000u);
  EXPECT_GT(paths[0].size(), 100u);
  double left = 1e9, right = -1e9;
  for (auto [x, y] : paths[0]) {
    left = std::min(left, x);
    right = std::max(right, x);
  }
  const double px_m10 = axes.box_left_px + (-10.0 - axes.x_min) * axes.x_px_per_unit();
  const double px_p10 = axes.box_left_px + (10.0 - axes.x_min) * axes.x_px_per_unit();
  EXPECT_NEAR(left, px_m10, 0.51);
  EXPECT_NEAR(right, px_p10, 0.51);
}

TEST(PlotTest, EqualAspectGivesEqualScales) {
  PlotSpec spec;
  spec.x_label = "Y_g [ft]";
  spec.y_label = "X_g [ft]";
  PlotSeries track;
  track.label = "ground track";
  for (int i = 0; i <= 500; ++i) {
    track.x.push_back(1000.0 * i / 500.0);
    track.y.push_back(100.0 * std::sin(kPi * i / 500.0));
  }
  spec.series.push_back(track);
  const PlotAxes plain = ComputePlotAxes(spec);
  EXPECT_GT(std::abs(plain.x_px_per_unit() / plain.y_px_per_unit() - 1.0), 0.5);  // can fail
  spec.equal_aspect = true;
  const PlotAxes axes = ComputePlotAxes(spec);
  EXPECT_NEAR(axes.x_px_per_unit() / axes.y_px_per_unit(), 1.0, 1e-12);
  EXPECT_LE(axes.x_min, 0.0);
  EXPECT_GE(axes.x_max, 1000.0);
  EXPECT_LE(axes.y_min, 0.0);
  EXPECT_GE(axes.y_max, 100.0);
  for (double t : axes.y_ticks) {
    EXPECT_GE(t, axes.y_min - 1e-9);
    EXPECT_LE(t, axes.y_max + 1e-9);
  }
  EXPECT_GE(axes.y_ticks.size(), 2u);
  EXPECT_EQ(XmlProblem(RenderSvg(spec)), "");
}

TEST(PlotTest, EightSeriesHaveDistinctColoursAndDashPatterns) {
  PlotSpec spec;
  for (int k = 0; k < 8; ++k) {
    PlotSeries s;
    s.label = "series " + std::to_string(k);
    s.x = {0.0, 1.0};
    s.y = {double(k), double(k) + 1};
    spec.series.push_back(s);
  }
  const std::string svg = RenderSvg(spec);
  std::set<std::string> colours, dashes;
  for (auto pos = svg.find("<g class=\"line\" stroke=\""); pos != std::string::npos;
       pos = svg.find("<g class=\"line\" stroke=\"", pos + 1)) {
    const auto begin = pos + 24;
    colours.insert(svg.substr(begin, svg.find('"', begin) - begin));
    const auto path = svg.find("<path", begin);
    const auto dash = svg.find("stroke-dasharray=\"", path);
    const auto path_end = svg.find("/>", path);
    dashes.insert(dash < path_end ? svg.substr(dash + 18, svg.find('"', dash + 18) - dash - 18)
                                  : "solid");
  }
  EXPECT_EQ(colours.size(), 8u);
  EXPECT_EQ(dashes.size(), 8u);

  spec.series[3].style = "wiggly";
  EXPECT_THROW(RenderSvg(spec), InputError);
  spec.series[3].style = "dotted";
  EXPECT_NE(RenderSvg(spec).find("stroke-dasharray=\"2,3\""), std::string::npos);
}

TraceTable ExampleTrace() {
  TraceTable trace;
  trace.AddColumn("t", "s");
  trace.AddColumn("u", "m/s");
  trace.AddColumn("w", "m/s");
  for (int i = 0; i < 100; ++i) {
    auto& row = trace.NewRow();
    row[0] = 0.1 * i;
    row[1] = std::cos(0.1 * i);
    row[2] = std::sin(0.1 * i);
  }
  return trace;
}

TEST(PlotTest, SeriesFromTraceColumnsAndWindows) {
  const TraceTable trace = ExampleTrace();
  const PlotSeries all = TimeSeriesFromTrace(trace, "u", "adaptive");
  EXPECT_EQ(all.label, "adaptive");
  ASSERT_EQ(all.x.size(), 100u);
  EXPECT_DOUBLE_EQ(all.y[10], std::cos(1.0));
  const PlotSeries window = TimeSeriesFromTrace(trace, "u", "adaptive", 1.0, 2.0);  // rows 10..19
  ASSERT_EQ(window.x.size(), 10u);
  EXPECT_DOUBLE_EQ(window.x.front(), 0.1 * 10);
  EXPECT_DOUBLE_EQ(window.x.back(), 0.1 * 19);
  const PlotSeries xy = XYSeriesFromTrace(trace, "u", "w", "circle", 5.0, 5.55);
  ASSERT_EQ(xy.x.size(), 6u);
  EXPECT_DOUBLE_EQ(xy.x[0], std::cos(5.0));
  EXPECT_DOUBLE_EQ(xy.y[0], std::sin(5.0));
  EXPECT_EQ(ColumnLabel(trace, "w"), "w [m/s]");
  EXPECT_THROW(TimeSeriesFromTrace(trace, "v", "x"), InputError);
  EXPECT_THROW(ColumnLabel(trace, "v"), InputError);
}

TraceTable ControllerTrace(double gain) {
  TraceTable trace;
  for (const char* name : {"t", "u", "u_ref", "w", "w_ref"})
    trace.AddColumn(name, name[0] == 't' ? "s" : "m/s");
  for (int i = 0; i < 200; ++i) {
    const double t = 0.1 * i;
    auto& row = trace.NewRow();
    row[0] = t;
    row[1] = gain * std::cos(t);
    row[2] = std::cos(t);
    row[3] = gain * std::sin(t);
    row[4] = std::sin(t);
  }
  return trace;
}

TEST(PlotTest, ComparisonFiguresHaveTheReferenceModelAndOneLinePerController) {
  const TraceTable adaptive = ControllerTrace(1.1), lq = ControllerTrace(0.8);
  ComparisonPlotOptions options;
  options.title = "U_g";
  options.adaptation_stop_s = 12.0;
  options.display_unit = "ft/s";
  options.display_scale = 1.0 / 0.3048;
  options.t0_s = 5.0;
  const PlotSpec time = ComparisonTimePlot({{"adaptive", &adaptive}, {"lq", &lq}}, "u", options);
  ASSERT_EQ(time.series.size(), 3u);
  EXPECT_EQ(time.series[0].label, "reference model");
  EXPECT_EQ(time.series[0].style, "dashed");
  EXPECT_EQ(time.series[1].label, "adaptive");
  EXPECT_EQ(time.series[2].label, "lq");
  EXPECT_NE(time.series[1].style, time.series[2].style);
  EXPECT_NE(time.series[1].color, time.series[2].color);
  EXPECT_EQ(time.y_label, "u [ft/s]");
  EXPECT_EQ(time.x_label, "t [s]");
  EXPECT_DOUBLE_EQ(time.series[2].x.front(), 5.0);
  EXPECT_DOUBLE_EQ(time.series[2].y.front(), 0.8 * std::cos(5.0) / 0.3048);
  ASSERT_EQ(time.markers.size(), 1u);
  EXPECT_EQ(time.markers[0].label, "adaptation stopped");
  EXPECT_EQ(XmlProblem(RenderSvg(time)), "");

  const PlotSpec xy = ComparisonXYPlot({{"adaptive", &adaptive}, {"lq", &lq}}, "u", "w", options);
  EXPECT_TRUE(xy.equal_aspect);
  ASSERT_EQ(xy.series.size(), 3u);
  EXPECT_EQ(xy.x_label, "u [ft/s]");
  EXPECT_EQ(xy.y_label, "w [ft/s]");
  EXPECT_DOUBLE_EQ(xy.series[1].x.front(), 1.1 * std::cos(5.0) / 0.3048);
  EXPECT_TRUE(xy.markers.empty());
  EXPECT_THROW(ComparisonTimePlot({{"adaptive", &adaptive}}, "q"), InputError);
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(PlotTest, WriteSvgWritesTheRenderedDocument) {
  const std::filesystem::path folder =
      std::filesystem::path(::testing::TempDir()) / "heliadapt_plot_test";
  PlotSpec time_plot = ExampleSpec();
  time_plot.series[0].style = "dashed";  // the reference model, as in the paper's figures
  time_plot.series[0].color = "#000000";
  time_plot.series[1].style = "solid";
  WriteSvg(folder / "time_plot.svg", time_plot);
  EXPECT_EQ(ReadFile(folder / "time_plot.svg"), RenderSvg(time_plot));

  // A ground track with equal aspect, first cycle against the eighth.
  PlotSpec track;
  track.title = "Task 4: ground track";
  track.x_label = "Y_g [ft]";
  track.y_label = "X_g [ft]";
  track.equal_aspect = true;
  for (int cycle : {1, 8}) {
    PlotSeries s;
    s.label = "cycle " + std::to_string(cycle);
    for (int i = 0; i <= 3600; ++i) {
      const double a = 2 * kPi * i / 3600.0;
      const double r = 60.0 + (cycle == 1 ? 6.5 : 2.0) * std::sin(3 * a);
      s.x.push_back(r * std::sin(a));
      s.y.push_back(r * (1 - std::cos(a)));
    }
    track.series.push_back(std::move(s));
  }
  WriteSvg(folder / "ground_track.svg", track);
  EXPECT_EQ(XmlProblem(ReadFile(folder / "ground_track.svg")), "");
}

}  // namespace
}  // namespace heliadapt::sim
