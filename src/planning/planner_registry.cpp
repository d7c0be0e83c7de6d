#include "eaae/planning/planner_registry.hpp"

namespace eaae {

GlobalPlannerRegistry& GlobalPlanners() {
  using R = GlobalPlannerRegistry;
  static R registry(
      "global planner",
      {
          {"kinodynamic",
           "kinodynamic A* over acceleration primitives, then a minimum-snap trajectory kept free "
           "and within the limits",
           R::Of<KinodynamicPlanner>()},
      });
  return registry;
}

LocalPlannerRegistry& LocalPlanners() {
  using R = LocalPlannerRegistry;
  static R registry(
      "local planner",
      {
          {"bspline",
           "EGO-Planner-style B-spline over the horizon ahead, optimised by L-BFGS for smoothness, "
           "clearance, feasibility and fidelity",
           R::Of<BsplineLocalPlanner>()},
      });
  return registry;
}

std::vector<std::string> GlobalPlannerNames() { return GlobalPlanners().Names(); }

std::vector<std::string> LocalPlannerNames() { return LocalPlanners().Names(); }

std::unique_ptr<GlobalPlanner> MakeGlobalPlanner(const std::string& name,
                                                 const PlannerParams& params) {
  return GlobalPlanners().Make(name, params);
}

std::unique_ptr<LocalPlanner> MakeLocalPlanner(const std::string& name,
                                               const LocalPlannerParams& params) {
  return LocalPlanners().Make(name, params);
}

}  // namespace eaae
