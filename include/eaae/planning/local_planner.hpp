#pragma once
// Reactive local planner in the manner of EGO-Planner: a uniform cubic B-spline over a receding
// horizon along the trajectory being flown, its control points optimised (L-BFGS) for
// smoothness (jerk), clearance (ESDF distance and gradient), dynamic feasibility (velocity and
// acceleration control points inside the limits) and fidelity to the reference, with the knot
// interval stretched and the spline re-optimised when a limit is still broken. The result joins
// the rest of the reference C2-continuously at the horizon's end.
#include <string>

#include "eaae/core/trajectory.hpp"
#include "eaae/planning/collision_checker.hpp"

namespace eaae {

struct LocalPlannerParams {
  double horizon_m{7.0};          ///< path length ahead re-planned each time
  double knot_interval_s{0.15};   ///< B-spline knot spacing before re-allocation
  double smoothness_weight{1.0};  ///< on the squared jerk of the control polygon
  double collision_weight{50.0};  ///< on (safe_distance - clearance)^2 below the safe distance
  double feasibility_weight{10.0};
  double fidelity_weight{2.0};  ///< on the squared distance to the reference at the knots
  double safe_distance_m{0.5};  ///< clearance (to occupied voxels) the optimiser keeps
  double max_speed_mps{5.0};
  double max_acc_mps2{4.0};
  int max_iterations{60};
  int max_reallocations{3};
  double check_dt_s{0.05};  ///< collision sampling step of the result
  void Validate() const;
};

enum class LocalPlanStatus {
  kOk,
  kTooShort,     ///< less than three knot intervals of reference left: follow it as it is
  kInfeasible,   ///< limits still broken after the re-allocations
  kInCollision,  ///< the optimised spline leaves known free space
};
const char* ToString(LocalPlanStatus status);

struct LocalPlanResult {
  LocalPlanStatus status{LocalPlanStatus::kTooShort};
  /// The whole new reference from start.t_s: the optimised horizon, then the rest of the old
  /// reference shifted to join it. Empty unless status is kOk.
  Trajectory trajectory;
  Trajectory horizon;  ///< the optimised part alone
  int iterations{0};
  int reallocations{0};
  double initial_cost{0.0}, final_cost{0.0};
  double ms{0.0};
};

class LocalPlanner {
 public:
  explicit LocalPlanner(const LocalPlannerParams& params);
  const LocalPlannerParams& params() const { return params_; }
  /// Re-plans `reference` from its state at start_t_s over the next horizon_m of path.
  /// Thread-safe: const, all state local.
  LocalPlanResult Plan(const CollisionChecker& map, const Trajectory& reference,
                       double start_t_s) const;

 private:
  LocalPlannerParams params_;
};

}  // namespace eaae
