// docs/cpp_quickstart.md, compiled against the installed package: a whole comparison in C++.
#include <iostream>
#include <string>

#include "core/config.h"
#include "scenario/config.h"
#include "scenario/evaluation.h"
#include "scenario/report.h"
#include "scenario/scenario.h"

int main(int argc, char** argv) {
  using namespace heliadapt;
  if (argc != 3) {
    std::cerr << "usage: quickstart CONFIG.yaml OUT_DIR\n";
    return 2;
  }
  const std::string path = argv[1], out_dir = argv[2];

  auto config   = scenario::ReadScenarioConfig(ConfigNode::LoadFile(path));
  auto prepared = scenario::Scenario::Prepare(config);      // plants, trims, linear models
  if (!prepared.ok()) {
    std::cerr << prepared.failure() << ": " << prepared.message() << "\n";
    return 3;
  }
  auto designs  = prepared.Design();                        // or prepared.LoadDesigns(gain files)
  auto flown    = prepared.Fly(designs);                    // typed traces and statuses
  auto verdict  = scenario::Evaluate(flown, config);        // metrics per phase/cycle, claims
  scenario::WriteReports(verdict, out_dir);                 // report.md, plots, traces

  for (const auto& c : verdict.controllers) {
    const auto* w = c.whole.Find("w");
    std::cout << c.name << ": " << (c.flight && !c.flight->result.diverged ? "ok" : "failed");
    if (w) std::cout << ", rms error in w " << w->metrics.rms_error << " m/s";
    std::cout << "\n";
  }
  for (const auto& claim : verdict.claims) {
    std::cout << claim.claim->text << ": " << scenario::ClaimVerdictName(claim.verdict()) << "\n";
  }
  return verdict.failures.empty() ? 0 : 3;
}
