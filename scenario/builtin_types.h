#pragma once
// The built-in controller types and the gain-file check they share (not installed).

#include <functional>
#include <memory>
#include <string>

#include "design/gain_file.h"
#include "scenario/registry.h"

namespace heliadapt::scenario {

/// Calls `add` for every built-in type, in report order.
void RegisterBuiltinControllerTypes(const std::function<void(std::shared_ptr<const ControllerType>)>& add);

/// Calls `add` for the MRAC family of seeds 002-004 (scenario/mrac_family_types.cc).
void RegisterMracFamilyControllerTypes(const std::function<void(std::shared_ptr<const ControllerType>)>& add);

/// Refuses (InputError at `label`) a gain file designed for another model (kind, parameter
/// file, perturbations, options), another number of operating points, other state or input
/// names, or another operating point than the scenario's design points.
void CheckGainFileAgainstScenario(const design::GainFile& file, const DesignContext& context, const std::string& label);

}  // namespace heliadapt::scenario
