#include "eaae/planning/local_planner.hpp"

#include <lbfgs.h>

#include <algorithm>
#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"

namespace eaae {
namespace {

using ControlPoints = Eigen::Matrix<double, 4, Eigen::Dynamic>;  // rows x, y, z, yaw

// The three control points that give a uniform cubic B-spline value x, rate v and second
// derivative a at a knot, with knot interval dt: x = (q0 + 4 q1 + q2) / 6,
// v = (q2 - q0) / (2 dt), a = (q0 - 2 q1 + q2) / dt^2.
void EndControlPoints(const Eigen::Vector4d& x, const Eigen::Vector4d& v, const Eigen::Vector4d& a,
                      double dt, ControlPoints* Q, Eigen::Index first) {
  const Eigen::Vector4d q1 = x - a * dt * dt / 6.0;
  Q->col(first) = q1 + 0.5 * a * dt * dt - dt * v;
  Q->col(first + 1) = q1;
  Q->col(first + 2) = q1 + 0.5 * a * dt * dt + dt * v;
}

Eigen::Vector4d Pose(const FlatState& f) {
  return Eigen::Vector4d(f.p_W.x(), f.p_W.y(), f.p_W.z(), f.yaw_rad);
}
Eigen::Vector4d Rate(const FlatState& f) {
  return Eigen::Vector4d(f.v_W.x(), f.v_W.y(), f.v_W.z(), f.yaw_rate_radps);
}
// Yaw acceleration is not part of a FlatState: zero at the ends.
Eigen::Vector4d Acc(const FlatState& f) {
  return Eigen::Vector4d(f.a_W.x(), f.a_W.y(), f.a_W.z(), 0.0);
}

// Each knot interval as a cubic polynomial piece: with u = tau / dt,
// p(u) = (q0 + 4 q1 + q2) / 6 + (q2 - q0) / 2 u + (q0 - 2 q1 + q2) / 2 u^2 + (-q0 + 3 q1 - 3 q2 +
// q3) / 6 u^3.
Trajectory ToTrajectory(const ControlPoints& Q, double dt, double t0) {
  std::vector<PolynomialSegment> segments;
  for (Eigen::Index i = 0; i + 3 < Q.cols(); ++i) {
    const auto q0 = Q.col(i), q1 = Q.col(i + 1), q2 = Q.col(i + 2), q3 = Q.col(i + 3);
    PolynomialSegment s;
    s.duration_s = dt;
    s.coeffs.col(0) = (q0 + 4.0 * q1 + q2) / 6.0;
    s.coeffs.col(1) = (q2 - q0) / (2.0 * dt);
    s.coeffs.col(2) = (q0 - 2.0 * q1 + q2) / (2.0 * dt * dt);
    s.coeffs.col(3) = (-q0 + 3.0 * q1 - 3.0 * q2 + q3) / (6.0 * dt * dt * dt);
    segments.push_back(s);
  }
  return Trajectory(std::move(segments), t0);
}

// The optimisation problem over the interior position control points 3 .. n - 4 (the three at
// each end fix the start state and the join with the rest of the reference).
struct Problem {
  const LocalPlannerParams* P;
  const CollisionChecker* map;
  ControlPoints* Q;
  std::vector<Vec3> reference;  // the reference's positions at the knots
  double dt{0.1};
  Eigen::Index first{3}, count{0};
  int iterations{0};

  // Cost and gradient at the current Q (its interior set from x first).
  double Evaluate(const double* x, double* g) {
    for (Eigen::Index k = 0; k < count; ++k)
      Q->block<3, 1>(0, first + k) = Vec3(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
    const Eigen::Index n = Q->cols();
    Eigen::Matrix3Xd G = Eigen::Matrix3Xd::Zero(3, n);
    auto q = [&](Eigen::Index i) { return Vec3(Q->block<3, 1>(0, i)); };
    double cost = 0.0;
    // Smoothness: squared third differences of the control polygon.
    for (Eigen::Index i = 0; i + 3 < n; ++i) {
      const Vec3 j = q(i + 3) - 3.0 * q(i + 2) + 3.0 * q(i + 1) - q(i);
      cost += P->smoothness_weight * j.squaredNorm();
      const Vec3 d = 2.0 * P->smoothness_weight * j;
      G.col(i + 3) += d;
      G.col(i + 2) -= 3.0 * d;
      G.col(i + 1) += 3.0 * d;
      G.col(i) -= d;
    }
    // Clearance at the free control points.
    for (Eigen::Index i = first; i < first + count; ++i) {
      Vec3 grad;
      const double c = map->ClearanceAndGradient(q(i), &grad);
      if (c < P->safe_distance_m) {
        const double e = P->safe_distance_m - c;
        cost += P->collision_weight * e * e;
        G.col(i) -= 2.0 * P->collision_weight * e * grad;
      }
    }
    // Feasibility: velocity and acceleration control points inside (slightly reduced) limits;
    // by the convex hull property the spline's own are then inside too.
    const double v2 = std::pow(0.95 * P->max_speed_mps, 2),
                 a2 = std::pow(0.95 * P->max_acc_mps2, 2);
    for (Eigen::Index i = 0; i + 1 < n; ++i) {
      const Vec3 v = (q(i + 1) - q(i)) / dt;
      const double e = v.squaredNorm() - v2;
      if (e > 0.0) {
        cost += P->feasibility_weight * e * e;
        const Vec3 d = P->feasibility_weight * 2.0 * e * 2.0 * v / dt;
        G.col(i + 1) += d;
        G.col(i) -= d;
      }
    }
    for (Eigen::Index i = 0; i + 2 < n; ++i) {
      const Vec3 a = (q(i + 2) - 2.0 * q(i + 1) + q(i)) / (dt * dt);
      const double e = a.squaredNorm() - a2;
      if (e > 0.0) {
        cost += P->feasibility_weight * e * e;
        const Vec3 d = P->feasibility_weight * 2.0 * e * 2.0 * a / (dt * dt);
        G.col(i + 2) += d;
        G.col(i + 1) -= 2.0 * d;
        G.col(i) += d;
      }
    }
    // Fidelity: the spline at the knots near the reference there.
    for (Eigen::Index k = 1; k + 1 < static_cast<Eigen::Index>(reference.size()); ++k) {
      const Vec3 e = (q(k) + 4.0 * q(k + 1) + q(k + 2)) / 6.0 - reference[static_cast<size_t>(k)];
      cost += P->fidelity_weight * e.squaredNorm();
      const Vec3 d = 2.0 * P->fidelity_weight * e / 6.0;
      G.col(k) += d;
      G.col(k + 1) += 4.0 * d;
      G.col(k + 2) += d;
    }
    if (g != nullptr) {
      for (Eigen::Index k = 0; k < count; ++k) {
        for (int r = 0; r < 3; ++r) g[3 * k + r] = G(r, first + k);
      }
    }
    return cost;
  }
};

lbfgsfloatval_t EvaluateCallback(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g,
                                 const int, const lbfgsfloatval_t) {
  return static_cast<Problem*>(instance)->Evaluate(x, g);
}

int ProgressCallback(void* instance, const lbfgsfloatval_t*, const lbfgsfloatval_t*,
                     const lbfgsfloatval_t, const lbfgsfloatval_t, const lbfgsfloatval_t,
                     const lbfgsfloatval_t, int, int, int) {
  ++static_cast<Problem*>(instance)->iterations;
  return 0;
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

lbfgs_parameter_t SolverParameters(int max_iterations) {
  lbfgs_parameter_t lp;
  lbfgs_parameter_init(&lp);
  lp.max_iterations = max_iterations;
  lp.epsilon = 1e-4;
  lp.past = 3;
  lp.delta = 1e-4;
  return lp;
}

// Runs L-BFGS from the free control points of Q (left in Q); the final cost.
double Minimize(Problem* problem, const ControlPoints& Q, const lbfgs_parameter_t& lp,
                std::vector<lbfgsfloatval_t>* x) {
  for (Eigen::Index k = 0; k < problem->count; ++k) {
    for (int r = 0; r < 3; ++r) (*x)[static_cast<size_t>(3 * k + r)] = Q(r, problem->first + k);
  }
  lbfgsfloatval_t fx = 0.0;
  if (problem->count > 0) {
    const int status = lbfgs(static_cast<int>(x->size()), x->data(), &fx, EvaluateCallback,
                             ProgressCallback, problem, const_cast<lbfgs_parameter_t*>(&lp));
    (void)status;  // any stop leaves the best point found in x; the checks after decide
    problem->Evaluate(x->data(), nullptr);  // Q from the final x
  }
  return fx;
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

}  // namespace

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
                                          double start_t) const {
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
  Problem problem{&P, &map, &Q, {}, dt, 3, m - 3};
  for (Eigen::Index k = 0; k <= m; ++k) {
    const FlatState f = reference.Sample(start_t + static_cast<double>(k) * dt);
    problem.reference.push_back(f.p_W);
    Q.col(k + 1) = Pose(f) - Acc(f) * dt * dt / 6.0;
  }
  EndControlPoints(Pose(s0), Rate(s0), Acc(s0), dt, &Q, 0);
  EndControlPoints(Pose(s1), Rate(s1), Acc(s1), dt, &Q, m);

  std::vector<lbfgsfloatval_t> x(static_cast<size_t>(3 * problem.count));
  const lbfgs_parameter_t lp = SolverParameters(P.max_iterations);
  for (int attempt = 0; attempt <= P.max_reallocations; ++attempt) {
    problem.dt = dt;
    if (attempt == 0) {
      for (Eigen::Index k = 0; k < problem.count; ++k) {
        for (int r = 0; r < 3; ++r) x[static_cast<size_t>(3 * k + r)] = Q(r, problem.first + k);
      }
      result.initial_cost = problem.Evaluate(x.data(), nullptr);
    }
    result.final_cost = Minimize(&problem, Q, lp, &x);
    const Trajectory horizon = ToTrajectory(Q, dt, start_t);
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
    if (!HorizonFree(horizon, map, s0.p_W, P.check_dt_s)) {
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
