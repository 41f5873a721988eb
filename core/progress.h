#pragma once
// Progress of long work on a terminal: "LABEL: 40 / 120 s (33 %), 410x real time, ETA 0.2 s"
// (for another unit: "campaign: 200 / 2000 samples (10 %), 11.7 samples/s, ETA 154 s"),
// rewritten in place on standard error at most ten times a second, and only once the work has
// run for a second (short commands stay quiet). Silent when standard error is not a terminal,
// so logs and CI output stay clean.

#include <chrono>
#include <string>

namespace heliadapt {

class Progress {
 public:
  /// `total` units of `label` (e.g. simulated seconds); `unit` names them ("s"). `enabled`:
  /// the default asks whether standard error is a terminal.
  Progress(std::string label, double total, std::string unit = "", int enabled = -1);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `done` units so far; cheap when nothing is printed.
  void Update(double done);
  /// The line Update would print for `done` after `elapsed_s` of work (for tests).
  std::string Line(double done, double elapsed_s) const;
  bool enabled() const { return enabled_; }

 private:
  std::string label_, unit_;
  double total_;
  bool enabled_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace heliadapt
