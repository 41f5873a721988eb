#pragma once
// The X-Cell 60 trimmed in hover, shared by the linearize and mfd benchmarks (trimmed once).
#include <memory>
#include <stdexcept>

#include <Eigen/Core>

#include "core/data_path.h"
#include "heli_model/model_factory.h"
#include "trim/trim.h"

namespace heliadapt::bench {

struct Hover {
  std::unique_ptr<model::Plant> plant;
  Eigen::VectorXd x0, u0;
};

inline const Hover& HoverPoint() {
  static const Hover hover = [] {
    const auto file = ResolveModelFile("xcell60");
    if (file.empty()) throw std::runtime_error("xcell60 parameter file not found");
    Hover h;
    h.plant = model::MakePlant(file);
    const auto trim = trim::SolveTrim(*h.plant, trim::MakeHoverManeuver(*h.plant), trim::TrimOptions());
    if (!trim.ok) throw std::runtime_error("hover trim failed: " + trim.message);
    h.x0 = trim.x0;
    h.u0 = trim.u0;
    return h;
  }();
  return hover;
}

}  // namespace heliadapt::bench
