#pragma once
// Global kinodynamic planner (in the manner of Fast-Planner's kinodynamic A*, with the
// risk-aware cost of the paper's planner): a search over constant-acceleration primitives in
// known free space, then a minimum-snap trajectory through the pruned path, re-timed until it
// respects the speed, acceleration and yaw-rate limits and re-routed until it is free.
#include <string>

#include "eaae/core/trajectory.hpp"
#include "eaae/planning/collision_checker.hpp"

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
  void Validate() const;
};

enum class PlanStatus {
  kOk,
  kNoPath,
  kStartInCollision,
  kGoalInCollision,
  kTimedOut,
  kOptimizationFailed
};
const char* ToString(PlanStatus status);

struct PlanResult {
  PlanStatus status{PlanStatus::kNoPath};
  Trajectory trajectory;  ///< empty unless status is kOk
  int expansions{0};
  bool lattice_search{false};  ///< the path came from the geometric search (a tight start)
  double search_ms{0.0};
  double optimisation_ms{0.0};
};

class KinodynamicPlanner {
 public:
  explicit KinodynamicPlanner(const PlannerParams& params);
  const PlannerParams& params() const { return params_; }
  /// Plans from `start` (position, velocity, acceleration, yaw; at its time) to rest at `goal`
  /// with `goal_yaw`. Thread-safe: const, all state local.
  PlanResult Plan(const CollisionChecker& map, const FlatState& start, const Vec3& goal_W,
                  double goal_yaw_rad) const;
  /// True when the trajectory keeps the limits and is free, sampled every check_dt_s (limits
  /// are checked at a finer step).
  bool IsValid(const CollisionChecker& map, const Trajectory& t) const;

 private:
  PlannerParams params_;
};

}  // namespace eaae
