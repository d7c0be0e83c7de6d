#pragma once
// The uniform cubic B-spline optimisation both planners share (in the manner of EGO-Planner and
// Fast-Planner's back end): control points moved by L-BFGS for smoothness (jerk of the control
// polygon), clearance (ESDF distance and gradient), dynamic feasibility (velocity and
// acceleration control points inside the limits), fidelity to a reference at the knots and,
// when asked, depth in known free space (distance to the nearest voxel not known free).
#include <lbfgs.h>

#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "eaae/core/trajectory.hpp"
#include "eaae/planning/collision_checker.hpp"
#include "eaae/planning/planner.hpp"

namespace eaae::bspline {

using ControlPoints = Eigen::Matrix<double, 4, Eigen::Dynamic>;  // rows x, y, z, yaw

/// The three control points from `first` that give the spline value x, rate v and second
/// derivative a at a knot, with knot interval dt: x = (q0 + 4 q1 + q2) / 6,
/// v = (q2 - q0) / (2 dt), a = (q0 - 2 q1 + q2) / dt^2.
void EndControlPoints(const Eigen::Vector4d& x, const Eigen::Vector4d& v, const Eigen::Vector4d& a,
                      double dt, ControlPoints* Q, Eigen::Index first);
/// Position and yaw, their rates, and the acceleration with zero yaw acceleration.
Eigen::Vector4d Pose(const FlatState& f);
Eigen::Vector4d Rate(const FlatState& f);
Eigen::Vector4d Acc(const FlatState& f);

/// The spline as one cubic polynomial piece per knot interval, starting at t0_s.
Trajectory ToTrajectory(const ControlPoints& Q, double dt_s, double t0_s);

/// Distance from a point to the nearest voxel the checker does not hold known free, with its
/// gradient, read through a cache of each visited cell's nearby voxels: an optimiser asks about
/// the same few cells many times. Not thread-safe (one per optimisation).
class KnownFreeDepth {
 public:
  /// Distances are exact up to reach_m and reach_m beyond it.
  KnownFreeDepth(const CollisionChecker& map, double reach_m);
  /// The distance, m, from p to the nearest point of a voxel not known free (0 inside one),
  /// and the unit direction in which it grows (zero beyond the reach).
  double At(const Vec3& p_W, Vec3* gradient_W);

 private:
  struct Voxel {
    Vec3 centre_W;
    double from_cell_m;  // from the centre of the cell it is listed for
  };
  const std::vector<Voxel>& Near(const Vec3& p_W);
  const CollisionChecker& map_;
  double reach_m_, voxel_m_;
  std::unordered_map<std::uint64_t, std::vector<Voxel>> cells_;  // cell -> voxels near it
  std::vector<Vec3> scratch_;
  std::vector<Index3> keys_;  // scratch_'s cells
  std::unordered_set<std::uint64_t> listed_;
};

/// The cost terms' weights and thresholds.
struct Costs {
  double smoothness_weight{1.0};
  double collision_weight{50.0};  ///< on (safe_distance - clearance)^2 below the safe distance
  double safe_distance_m{0.5};
  double feasibility_weight{10.0};
  double fidelity_weight{2.0};
  double max_speed_mps{5.0};
  double max_acc_mps2{4.0};
  /// On (known_depth - depth)^2 below known_depth, with `known` set: depth in known free space,
  /// at the curve's knots and half-way between them (where clearance is costed once more).
  double known_weight{0.0};
  double known_depth_m{0.0};
};

/// The optimisation problem over the position control points first .. first + count - 1 (the
/// others fix the ends).
struct Problem {
  Costs costs;
  const CollisionChecker* map{nullptr};
  ControlPoints* Q{nullptr};
  std::vector<Vec3> reference;  // the reference's positions at the knots
  double dt{0.1};
  Eigen::Index first{3}, count{0};
  KnownFreeDepth* known{nullptr};  // the depth term only when set
  int iterations{0};
  /// Iterations stop early (the best point so far kept) once this returns true.
  const PlanControl* control{nullptr};
  /// Bodies the curve keeps apart from at the same times: at knot k (time t0_s + k dt) on
  /// (radius + margin - distance)^2 below radius + margin, at the collision weight.
  std::span<const MovingSphere> movers{};
  double t0_s{0.0};

  /// Cost and gradient at the current Q, its free points set from x first.
  double Evaluate(const double* x, double* g);
};

/// L-BFGS settings: at most max_iterations, stopping on a small gradient or no progress.
lbfgs_parameter_t SolverParameters(int max_iterations);

/// Runs L-BFGS from the free control points of Q and leaves the best point found in Q; the
/// final cost. `x` is scratch of 3 count values.
double Minimize(Problem* problem, const ControlPoints& Q, const lbfgs_parameter_t& lp,
                std::vector<lbfgsfloatval_t>* x);

}  // namespace eaae::bspline
