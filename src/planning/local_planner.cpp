#include "eaae/planning/local_planner.hpp"

#include <algorithm>
#include <cmath>

#include "bspline_problem.hpp"
#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"

namespace eaae {
namespace {

using bspline::Acc;
using bspline::ControlPoints;
using bspline::EndControlPoints;
using bspline::Pose;
using bspline::Rate;

bspline::Costs CostsOf(const LocalPlannerParams& P) {
  bspline::Costs c;
  c.smoothness_weight = P.smoothness_weight;
  c.collision_weight = P.collision_weight;
  c.safe_distance_m = P.safe_distance_m;
  c.feasibility_weight = P.feasibility_weight;
  c.fidelity_weight = P.fidelity_weight;
  c.max_speed_mps = P.max_speed_mps;
  c.max_acc_mps2 = P.max_acc_mps2;
  return c;
}

struct Peaks {
  double speed{0.0}, acc{0.0};
};
Peaks PeaksOf(const Trajectory& t) {
  Peaks pk;
  for (double s = t.StartTime(); s <= t.EndTime() + 1e-9; s += 0.01) {
    const FlatState f = t.Sample(std::min(s, t.EndTime()));
    pk.speed = std::max(pk.speed, f.v_W.norm());
    pk.acc = std::max(pk.acc, f.a_W.norm());
  }
  return pk;
}

// The end of the horizon: horizon_m of path ahead of start_t, or the reference's end.
double HorizonEnd(const Trajectory& reference, double start_t, double horizon_m) {
  constexpr double kStep_s = 0.02;
  double end_t = start_t, length = 0.0;
  Vec3 prev = reference.Sample(start_t).p_W;
  while (end_t < reference.EndTime() && length < horizon_m) {
    end_t = std::min(end_t + kStep_s, reference.EndTime());
    const Vec3 p = reference.Sample(end_t).p_W;
    length += (p - prev).norm();
    prev = p;
  }
  return end_t;
}

// The horizon keeps to known free space (beside the body at its start only obstacles count).
bool HorizonFree(const Trajectory& horizon, const CollisionChecker& map, const Vec3& body_W,
                 double check_dt_s) {
  for (double t = horizon.StartTime(); t <= horizon.EndTime() + 1e-9; t += check_dt_s) {
    if (!IsFreeBesideBody(map, horizon.Sample(std::min(t, horizon.EndTime())).p_W, body_W)) {
      return false;
    }
  }
  return true;
}

// How much nearer than at its start a plan parting from a mover may still come, m.
constexpr double kParting_m = 0.05;

}  // namespace

bool KeepsApart(const Trajectory& traj, double from_t_s, std::span<const MovingSphere> movers,
                double dt_s, double parting_m) {
  for (const MovingSphere& m : movers) {
    const double keep_m =
        std::min(m.radius_m, (traj.Sample(from_t_s).p_W - m.At(from_t_s)).norm() - parting_m);
    for (double t = from_t_s; t <= traj.EndTime() + 1e-9; t += dt_s) {
      if ((traj.Sample(t).p_W - m.At(t)).norm() < keep_m) return false;
    }
  }
  return true;
}

Vec3 AlongSamples(std::span<const Vec3> p_W, double t0_s, double dt_s, double t_s) {
  const double x = std::max(0.0, (t_s - t0_s) / dt_s);
  const auto i = static_cast<size_t>(x);
  if (i + 1 >= p_W.size()) return p_W.back();
  const double f = x - static_cast<double>(i);
  return (1.0 - f) * p_W[i] + f * p_W[i + 1];
}

void LocalPlannerParams::Validate() const {
  ValidateFields(*this, "local_planner");
  Require(std::isfinite(max_speed_mps) && max_speed_mps > 0.1, "local_planner.max_speed_mps",
          max_speed_mps, "> 0.1");
  Require(std::isfinite(max_acc_mps2) && max_acc_mps2 > 0.1, "local_planner.max_acc_mps2",
          max_acc_mps2, "> 0.1");
}

BsplineLocalPlanner::BsplineLocalPlanner(const LocalPlannerParams& params) : params_(params) {
  params_.Validate();
}

LocalPlanResult BsplineLocalPlanner::Plan(const CollisionChecker& map, const Trajectory& reference,
                                          double start_t,
                                          std::span<const MovingSphere> movers) const {
  const Stopwatch clock;
  const LocalPlannerParams& P = params_;
  LocalPlanResult result;
  if (reference.empty() || !reference.IsFinite()) return result;
  start_t = std::clamp(start_t, reference.StartTime(), reference.EndTime());
  const double end_t = HorizonEnd(reference, start_t, P.horizon_m);
  const double duration = end_t - start_t;
  const auto m = static_cast<Eigen::Index>(std::round(duration / P.knot_interval_s));
  if (m < 4) {
    result.ms = clock.ElapsedMs();
    return result;  // kTooShort
  }
  const FlatState s0 = reference.Sample(start_t), s1 = reference.Sample(end_t);
  double dt = duration / static_cast<double>(m);

  // Initial control points from the reference: the spline at knot k reproduces the reference
  // there to second order (x - a dt^2 / 6 at control point k + 1).
  ControlPoints Q(4, m + 3);
  bspline::Problem problem{CostsOf(P), &map, &Q, {}, dt, 3, m - 3};
  problem.movers = movers;
  problem.t0_s = start_t;
  for (Eigen::Index k = 0; k <= m; ++k) {
    const FlatState f = reference.Sample(start_t + static_cast<double>(k) * dt);
    problem.reference.push_back(f.p_W);
    Q.col(k + 1) = Pose(f) - Acc(f) * dt * dt / 6.0;
  }
  EndControlPoints(Pose(s0), Rate(s0), Acc(s0), dt, &Q, 0);
  EndControlPoints(Pose(s1), Rate(s1), Acc(s1), dt, &Q, m);

  std::vector<lbfgsfloatval_t> x(static_cast<size_t>(3 * problem.count));
  const lbfgs_parameter_t lp = bspline::SolverParameters(P.max_iterations);
  for (int attempt = 0; attempt <= P.max_reallocations; ++attempt) {
    problem.dt = dt;
    if (attempt == 0) {
      for (Eigen::Index k = 0; k < problem.count; ++k) {
        for (int r = 0; r < 3; ++r) x[static_cast<size_t>(3 * k + r)] = Q(r, problem.first + k);
      }
      result.initial_cost = problem.Evaluate(x.data(), nullptr);
    }
    result.final_cost = bspline::Minimize(&problem, Q, lp, &x);
    const Trajectory horizon = bspline::ToTrajectory(Q, dt, start_t);
    const Peaks pk = PeaksOf(horizon);
    const double ratio = std::max(pk.speed / P.max_speed_mps, std::sqrt(pk.acc / P.max_acc_mps2));
    if (!horizon.IsFinite()) break;
    if (ratio > 1.001) {
      if (attempt == P.max_reallocations) {
        result.status = LocalPlanStatus::kInfeasible;
        break;
      }
      // Time re-allocation: a longer knot interval, the ends re-fixed to the same states.
      ++result.reallocations;
      dt *= std::max(1.05, ratio);
      EndControlPoints(Pose(s0), Rate(s0), Acc(s0), dt, &Q, 0);
      EndControlPoints(Pose(s1), Rate(s1), Acc(s1), dt, &Q, m);
      continue;
    }
    if (!HorizonFree(horizon, map, s0.p_W, P.check_dt_s) ||
        !KeepsApart(horizon, horizon.StartTime(), movers, P.check_dt_s, kParting_m)) {
      result.status = LocalPlanStatus::kInCollision;
      break;
    }
    result.status = LocalPlanStatus::kOk;
    result.horizon = horizon;
    const Trajectory rest = reference.Slice(end_t, reference.EndTime());
    result.trajectory = rest.empty() ? horizon : horizon.FollowedBy(rest);
    break;
  }
  result.iterations = problem.iterations;
  result.ms = clock.ElapsedMs();
  return result;
}

}  // namespace eaae
