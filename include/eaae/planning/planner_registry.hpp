#pragma once
// The planners a mission can be given by name (config mission.global_planner and
// mission.local_planner). Adding one is its class in a file of its own and one line in
// src/planning/planner_registry.cpp; one may be registered at run time too (Registry).
#include <memory>
#include <string>
#include <vector>

#include "eaae/core/registry.hpp"
#include "eaae/planning/kinodynamic_planner.hpp"
#include "eaae/planning/local_planner.hpp"

namespace eaae {

using GlobalPlannerRegistry = Registry<GlobalPlanner, const PlannerParams&>;
using LocalPlannerRegistry = Registry<LocalPlanner, const LocalPlannerParams&>;
GlobalPlannerRegistry& GlobalPlanners();
LocalPlannerRegistry& LocalPlanners();
std::vector<std::string> GlobalPlannerNames();
std::vector<std::string> LocalPlannerNames();
/// ParameterError naming the unknown name and the registered ones.
std::unique_ptr<GlobalPlanner> MakeGlobalPlanner(const std::string& name,
                                                 const PlannerParams& params);
std::unique_ptr<LocalPlanner> MakeLocalPlanner(const std::string& name,
                                               const LocalPlannerParams& params);

}  // namespace eaae
