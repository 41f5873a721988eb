#include "core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace heliadapt {

Progress::Progress(std::string label, double total, std::string unit, int enabled)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total > 0 ? total : 1.0),
      enabled_(enabled < 0 ? ::isatty(STDERR_FILENO) == 1 : enabled != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  if (enabled_ && printed_) std::fprintf(stderr, "\r%s: done%40s\n", label_.c_str(), "");
}

namespace {

// Counts as integers (2000, not 2e+03), anything else to three significant digits.
std::string Amount(double value) {
  std::ostringstream out;
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    out << static_cast<long long>(value);
  } else {
    out.precision(3);
    out << value;
  }
  return out.str();
}

}  // namespace

std::string Progress::Line(double done, double elapsed_s) const {
  std::ostringstream line;
  line.precision(3);
  line << label_ << ": " << Amount(done) << " / " << Amount(total_) << (unit_.empty() ? "" : " " + unit_) << " ("
       << static_cast<int>(100.0 * done / total_) << " %)";
  if (unit_ == "s" && elapsed_s > 0.0) {
    line << ", " << done / elapsed_s << "x real time";
  } else if (!unit_.empty() && elapsed_s > 0.0) {
    line << ", " << done / elapsed_s << " " << unit_ << "/s";
  }
  if (done > 0.0 && elapsed_s > 0.0) line << ", ETA " << elapsed_s * (total_ - done) / done << " s";
  return line.str();
}

void Progress::Update(double done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0 || std::chrono::duration<double>(now - last_print_).count() < 0.1) return;
  last_print_ = now;
  printed_ = true;
  std::fprintf(stderr, "\r%s   ", Line(done, elapsed).c_str());
  std::fflush(stderr);
}

}  // namespace heliadapt
