#pragma once
// Global kinodynamic planner (in the manner of Fast-Planner's kinodynamic A*, with the
// risk-aware cost of the paper's planner): a search over constant-acceleration primitives in
// known free space, then a minimum-snap trajectory through the pruned path, re-timed until it
// respects the speed, acceleration and yaw-rate limits and re-routed until it is free; where
// that fails, optionally a B-spline optimised along the search's arcs (Fast-Planner's back end)
// that keeps depth in known free space as well as clearance.
#include <string>

#include "eaae/core/trajectory.hpp"
#include "eaae/planning/planner.hpp"

namespace eaae {

struct PlannerParams {
  double max_speed_mps{5.0};  ///< Euclidean norm
  double max_acc_mps2{4.0};   ///< Euclidean norm
  double max_yaw_rate_radps{1.5};
  double primitive_duration_s{0.4};
  double time_weight{10.0};  ///< rho in cost = (|u|^2 + rho) tau + risk
  double risk_weight{4.0};
  double heuristic_weight{
      5.0};  ///< greedy inflation of the A* heuristic (Fast-Planner's lambda_heu)
  double safe_distance_m{0.6};  ///< clearance below which the risk cost grows
  double closed_set_resolution_m{0.2};
  double goal_tolerance_m{0.3};
  int max_expansions{30000};
  double timeout_ms{
      1000.0};  ///< wall-clock guard only: max_expansions is the limit that keeps runs repeatable
  double check_dt_s{0.05};  ///< collision sampling step along trajectories
  int max_refinements{15};
  /// Step of the geometric lattice search that takes over when the primitives cannot leave a
  /// tight spot (the map's resolution).
  double lattice_step_m{0.1};
  /// When the smoothing fails, fly the path as straight legs from rest to rest instead of
  /// failing (slower, always within the limits). Ways home always use it.
  bool stop_and_go_fallback{false};
  /// When the smoothing fails and the minimum snap through the search's nodes too, optimise a
  /// B-spline along the search's arcs for clearance and depth in known free space (both
  /// curves leave it between their waypoints) before giving up.
  bool optimise_search{true};
  /// The `planner` section's fields (eaae/core/params.hpp).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"max_speed_mps", &max_speed_mps, OpenClosed(0.1, 30), "speed limit, m/s"});
    a->Visit(
        Param{"max_acc_mps2", &max_acc_mps2, OpenClosed(0.1, 30), "acceleration limit, m/s^2"});
    a->Visit(Param{"max_yaw_rate_radps", &max_yaw_rate_radps, OpenClosed(0.05, 4),
                   "yaw rate limit, rad/s"});
    a->Visit(Param{"primitive_duration_s", &primitive_duration_s, Closed(0.05, 2),
                   "duration of one motion primitive, s"});
    a->Visit(Param{"time_weight", &time_weight, Gt(0),
                   "rho in cost = (u^2 + rho) tau + risk (u the control input)"});
    a->Visit(Param{"risk_weight", &risk_weight, Ge(0), "weight of the clearance risk cost"});
    a->Visit(Param{"heuristic_weight", &heuristic_weight, Closed(1, 20),
                   "greedy inflation of the A* heuristic"});
    a->Visit(Param{"safe_distance_m", &safe_distance_m, Gt(0),
                   "clearance below which the risk cost grows, m"});
    a->Visit(Param{"closed_set_resolution_m", &closed_set_resolution_m, Ge(0.05),
                   "cell of the search's closed set, m"});
    a->Visit(
        Param{"goal_tolerance_m", &goal_tolerance_m, Gt(0), "search ends this near the goal, m"});
    a->Visit(Param{"max_expansions", &max_expansions, Ge(10),
                   "node budget of one search (keeps runs repeatable)"});
    a->Visit(Param{"timeout_ms", &timeout_ms, Gt(0), "wall-clock guard of one search, ms"});
    a->Visit(Param{"check_dt_s", &check_dt_s, OpenClosed(0, 0.2),
                   "collision sampling step along trajectories, s"});
    a->Visit(Param{"max_refinements", &max_refinements, Ge(1),
                   "time re-allocations of the optimised trajectory"});
    a->Visit(Param{"lattice_step_m", &lattice_step_m, Closed(0.02, 1),
                   "step of the lattice search for tight starts, m"});
    a->Visit(Param{"stop_and_go_fallback", &stop_and_go_fallback, Finite(),
                   "when the smoothing fails, fly straight legs from rest to rest"});
    a->Visit(Param{"optimise_search", &optimise_search, Finite(),
                   "when the smoothing fails, optimise a B-spline along the search's arcs"});
  }
  void Validate() const;
};

class KinodynamicPlanner final : public GlobalPlanner {
 public:
  explicit KinodynamicPlanner(const PlannerParams& params);
  const PlannerParams& params() const { return params_; }
  std::string name() const override { return "kinodynamic"; }
  PlanResult Plan(const CollisionChecker& map, const GlobalPlanRequest& request) const override {
    return Plan(map, request.start, request.goal_W, request.goal_yaw_rad, request.control);
  }
  /// Plans from `start` (position, velocity, acceleration, yaw; at its time) to rest at `goal`
  /// with `goal_yaw`; kTimedOut when the expansions, the wall-clock guard or `control` ended the
  /// search. Thread-safe: const, all state local.
  PlanResult Plan(const CollisionChecker& map, const FlatState& start, const Vec3& goal_W,
                  double goal_yaw_rad, const PlanControl& control = {}) const;
  /// True when the trajectory keeps the limits and is free, sampled every check_dt_s (limits
  /// are checked at a finer step).
  bool IsValid(const CollisionChecker& map, const Trajectory& t) const;

 private:
  PlannerParams params_;
};

}  // namespace eaae
