#pragma once
// Reactive local planner in the manner of EGO-Planner: a uniform cubic B-spline over a receding
// horizon along the trajectory being flown, its control points optimised (L-BFGS) for
// smoothness (jerk), clearance (ESDF distance and gradient), dynamic feasibility (velocity and
// acceleration control points inside the limits) and fidelity to the reference, with the knot
// interval stretched and the spline re-optimised when a limit is still broken. The result joins
// the rest of the reference C2-continuously at the horizon's end.
#include <string>

#include "eaae/core/trajectory.hpp"
#include "eaae/planning/planner.hpp"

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
  /// The `local_planner` section's fields (eaae/core/params.hpp); the speed and acceleration
  /// limits are the global planner's.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"horizon_m", &horizon_m, Closed(1, 50), "path length re-planned each time, m"});
    a->Visit(Param{"knot_interval_s", &knot_interval_s, Closed(0.02, 1),
                   "B-spline knot spacing before re-allocation, s"});
    a->Visit(Param{"smoothness_weight", &smoothness_weight, Closed(0, 1e6),
                   "weight on the squared jerk of the control polygon"});
    a->Visit(Param{"collision_weight", &collision_weight, Closed(0, 1e6),
                   "weight on the squared clearance shortfall"});
    a->Visit(Param{"feasibility_weight", &feasibility_weight, Closed(0, 1e6),
                   "weight on velocity and acceleration beyond the limits"});
    a->Visit(Param{"fidelity_weight", &fidelity_weight, Closed(0, 1e6),
                   "weight on the squared distance to the reference"});
    a->Visit(Param{"safe_distance_m", &safe_distance_m, OpenClosed(0, 5),
                   "clearance the optimiser keeps, m (at least the collision radius plus margin)"});
    a->Visit(Param{"max_iterations", &max_iterations, Closed(1, 10000), "L-BFGS iterations"});
    a->Visit(Param{"max_reallocations", &max_reallocations, Closed(0, 20),
                   "knot-interval stretches when a limit is still broken"});
    a->Visit(Param{"check_dt_s", &check_dt_s, OpenClosed(0, 0.2),
                   "collision sampling step of the result, s"});
  }
  void Validate() const;
};

class BsplineLocalPlanner final : public LocalPlanner {
 public:
  explicit BsplineLocalPlanner(const LocalPlannerParams& params);
  const LocalPlannerParams& params() const { return params_; }
  std::string name() const override { return "bspline"; }
  LocalPlanResult Plan(const CollisionChecker& map,
                       const LocalPlanRequest& request) const override {
    return Plan(map, *request.reference, request.start_t_s, request.movers);
  }
  /// Re-plans `reference` from its state at start_t_s over the next horizon_m of path, kept
  /// apart from `movers` at the same times (LocalPlanRequest; kInCollision when it is not).
  /// Thread-safe: const, all state local.
  LocalPlanResult Plan(const CollisionChecker& map, const Trajectory& reference, double start_t_s,
                       std::span<const MovingSphere> movers = {}) const;

 private:
  LocalPlannerParams params_;
};

}  // namespace eaae
