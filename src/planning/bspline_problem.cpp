#include "bspline_problem.hpp"

#include <algorithm>
#include <cmath>

#include "cell_key.hpp"

namespace eaae::bspline {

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

KnownFreeDepth::KnownFreeDepth(const CollisionChecker& map, double reach_m)
    : map_(map), reach_m_(reach_m), voxel_m_(map.voxel_m()) {}

// A point of a cell lies within sqrt(3) / 2 voxels of its centre, and a voxel's points within
// as much of the voxel's: every voxel within the reach of the point has its centre within
// reach + sqrt(3) voxels of the cell's centre. Of those only the ones with a face on free space
// can hold the nearest point to a free point (a voxel whose six neighbours are listed is
// inside); they are kept nearest first.
const std::vector<KnownFreeDepth::Voxel>& KnownFreeDepth::Near(const Vec3& p) {
  const Index3 c = (p / voxel_m_).array().floor().cast<int>();
  auto [it, fresh] = cells_.try_emplace(PackCell(c));
  if (!fresh) return it->second;
  const Vec3 centre = (c.cast<double>().array() + 0.5) * voxel_m_;
  const double radius = reach_m_ + std::sqrt(3.0) * voxel_m_;
  scratch_.clear();
  map_.NotKnownFreeNear(centre, radius, &scratch_);
  keys_.clear();
  listed_.clear();
  for (const Vec3& v : scratch_) {
    keys_.push_back((v / voxel_m_).array().floor().cast<int>());
    listed_.insert(PackCell(keys_.back()));
  }
  static const Index3 kFaces[6] = {Index3(1, 0, 0),  Index3(-1, 0, 0), Index3(0, 1, 0),
                                   Index3(0, -1, 0), Index3(0, 0, 1),  Index3(0, 0, -1)};
  for (size_t j = 0; j < scratch_.size(); ++j) {
    const Vec3& v = scratch_[j];
    const Index3& k = keys_[j];
    bool surface = false;
    for (const Index3& f : kFaces) {
      // A neighbour beyond the radius was not asked about: it may be free.
      const Vec3 n = v + voxel_m_ * f.cast<double>();
      surface = surface || (n - centre).norm() > radius || listed_.count(PackCell(k + f)) == 0;
    }
    if (surface) it->second.push_back(Voxel{v, (v - centre).norm()});
  }
  std::sort(it->second.begin(), it->second.end(),
            [](const Voxel& a, const Voxel& b) { return a.from_cell_m < b.from_cell_m; });
  return it->second;
}

double KnownFreeDepth::At(const Vec3& p, Vec3* gradient) {
  const double half = 0.5 * voxel_m_;
  const double slack = std::sqrt(3.0) * voxel_m_;  // see Near
  double best = reach_m_;
  gradient->setZero();
  for (const Voxel& voxel : Near(p)) {
    if (voxel.from_cell_m - slack >= best) break;  // the rest are farther still
    const Vec3& v = voxel.centre_W;
    // From the voxel's nearest point to p.
    const Vec3 away = (p - v).array().sign() * ((p - v).array().abs() - half).max(0.0);
    const double d = away.norm();
    if (d >= best) continue;
    best = d;
    if (d > 1e-12) {
      *gradient = away / d;
    } else {
      const Vec3 out = p - v;  // inside the voxel: out through its centre's side
      *gradient = out.norm() > 1e-12 ? Vec3(out.normalized()) : Vec3::UnitZ();
    }
  }
  return best;
}

double Problem::Evaluate(const double* x, double* g) {
  for (Eigen::Index k = 0; k < count; ++k)
    Q->block<3, 1>(0, first + k) = Vec3(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
  const Costs& C = costs;
  const Eigen::Index n = Q->cols();
  Eigen::Matrix3Xd G = Eigen::Matrix3Xd::Zero(3, n);
  auto q = [&](Eigen::Index i) { return Vec3(Q->block<3, 1>(0, i)); };
  double cost = 0.0;
  // Smoothness: squared third differences of the control polygon.
  for (Eigen::Index i = 0; i + 3 < n; ++i) {
    const Vec3 j = q(i + 3) - 3.0 * q(i + 2) + 3.0 * q(i + 1) - q(i);
    cost += C.smoothness_weight * j.squaredNorm();
    const Vec3 d = 2.0 * C.smoothness_weight * j;
    G.col(i + 3) += d;
    G.col(i + 2) -= 3.0 * d;
    G.col(i + 1) += 3.0 * d;
    G.col(i) -= d;
  }
  // Clearance at the free control points.
  for (Eigen::Index i = first; i < first + count; ++i) {
    Vec3 grad;
    const double c = map->ClearanceAndGradient(q(i), &grad);
    if (c < C.safe_distance_m) {
      const double e = C.safe_distance_m - c;
      cost += C.collision_weight * e * e;
      G.col(i) -= 2.0 * C.collision_weight * e * grad;
    }
  }
  // Feasibility: velocity and acceleration control points inside (slightly reduced) limits;
  // by the convex hull property the spline's own are then inside too.
  const double v2 = std::pow(0.95 * C.max_speed_mps, 2), a2 = std::pow(0.95 * C.max_acc_mps2, 2);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const Vec3 v = (q(i + 1) - q(i)) / dt;
    const double e = v.squaredNorm() - v2;
    if (e > 0.0) {
      cost += C.feasibility_weight * e * e;
      const Vec3 d = C.feasibility_weight * 2.0 * e * 2.0 * v / dt;
      G.col(i + 1) += d;
      G.col(i) -= d;
    }
  }
  for (Eigen::Index i = 0; i + 2 < n; ++i) {
    const Vec3 a = (q(i + 2) - 2.0 * q(i + 1) + q(i)) / (dt * dt);
    const double e = a.squaredNorm() - a2;
    if (e > 0.0) {
      cost += C.feasibility_weight * e * e;
      const Vec3 d = C.feasibility_weight * 2.0 * e * 2.0 * a / (dt * dt);
      G.col(i + 2) += d;
      G.col(i + 1) -= 2.0 * d;
      G.col(i) += d;
    }
  }
  // Fidelity: the spline at the knots near the reference there.
  for (Eigen::Index k = 1; k + 1 < static_cast<Eigen::Index>(reference.size()); ++k) {
    const Vec3 e = (q(k) + 4.0 * q(k + 1) + q(k + 2)) / 6.0 - reference[static_cast<size_t>(k)];
    cost += C.fidelity_weight * e.squaredNorm();
    const Vec3 d = 2.0 * C.fidelity_weight * e / 6.0;
    G.col(k) += d;
    G.col(k + 1) += 4.0 * d;
    G.col(k + 2) += d;
  }
  // Apart from the movers: the curve at each knot against where each mover is then. The
  // distance counts its part along the two's relative motion (reference against mover) shrunk
  // so that the cost reaches kDodge_s of that motion ahead and behind: pushed in plain distance,
  // a mover passing the other way at speed acts on a few knots only and drives them along the
  // way (braking, then speeding), which the limits resist; shrunk, the push starts early enough
  // for a dodge within the limits, and mostly sideways.
  if (!movers.empty()) {
    constexpr double kDodge_s = 1.0;
    const auto last = static_cast<Eigen::Index>(reference.size()) - 1;
    for (Eigen::Index k = 0; k + 2 < n && k <= last; ++k) {
      const Vec3 p = (q(k) + 4.0 * q(k + 1) + q(k + 2)) / 6.0;
      const double t = t0_s + static_cast<double>(k) * dt;
      const Eigen::Index k0 = std::max<Eigen::Index>(0, k - 1), k1 = std::min(last, k + 1);
      const Vec3 v_ref = (reference[static_cast<size_t>(k1)] - reference[static_cast<size_t>(k0)]) /
                         (static_cast<double>(k1 - k0) * dt);
      for (const MovingSphere& m : movers) {
        const double keep_m = m.radius_m + m.margin_m;
        const Vec3 v_m = (m.At(t + 0.5 * m.dt_s) - m.At(t - 0.5 * m.dt_s)) / m.dt_s;
        const Vec3 w = v_ref - v_m;
        const double reach_m = keep_m + w.norm() * kDodge_s;
        const double along = keep_m / reach_m;  // 1 for two at rest to each other
        const Vec3 u = w.norm() > 1e-9 ? Vec3(w.normalized()) : Vec3::Zero();
        const Eigen::Matrix3d S =
            Eigen::Matrix3d::Identity() - (1.0 - along * along) * u * u.transpose();
        const Vec3 away = p - m.At(t);
        const Vec3 Sa = S * away;
        const double d = std::sqrt(away.dot(Sa));
        if (d >= keep_m || d <= 0.0) continue;
        const double e = keep_m - d;
        cost += C.collision_weight * e * e;
        const Vec3 push = -2.0 * C.collision_weight * e * Sa / d / 6.0;
        G.col(k) += push;
        G.col(k + 1) += 4.0 * push;
        G.col(k + 2) += push;
      }
    }
  }
  // Depth in known free space (and clearance once more) on the curve itself, at each knot and
  // half-way between: the curve cuts inside its control polygon at turns.
  if (known != nullptr) {
    static constexpr double kAtKnot[4] = {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0, 0.0};
    static constexpr double kAtHalf[4] = {1.0 / 48.0, 23.0 / 48.0, 23.0 / 48.0, 1.0 / 48.0};
    for (Eigen::Index i = 0; i + 3 < n; ++i) {
      for (const double* w : {kAtKnot, kAtHalf}) {
        Vec3 p = Vec3::Zero();
        for (int k = 0; k < 4; ++k) p += w[k] * q(i + k);
        Vec3 push = Vec3::Zero();
        Vec3 grad;
        const double depth = known->At(p, &grad);
        if (depth < C.known_depth_m) {
          const double e = C.known_depth_m - depth;
          cost += C.known_weight * e * e;
          push += 2.0 * C.known_weight * e * grad;
        }
        const double c = map->ClearanceAndGradient(p, &grad);
        if (c < C.safe_distance_m) {
          const double e = C.safe_distance_m - c;
          cost += C.collision_weight * e * e;
          push += 2.0 * C.collision_weight * e * grad;
        }
        for (int k = 0; k < 4; ++k) G.col(i + k) -= w[k] * push;
      }
    }
  }
  if (g != nullptr) {
    for (Eigen::Index k = 0; k < count; ++k) {
      for (int r = 0; r < 3; ++r) g[3 * k + r] = G(r, first + k);
    }
  }
  return cost;
}

namespace {

lbfgsfloatval_t EvaluateCallback(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g,
                                 const int, const lbfgsfloatval_t) {
  return static_cast<Problem*>(instance)->Evaluate(x, g);
}

int ProgressCallback(void* instance, const lbfgsfloatval_t*, const lbfgsfloatval_t*,
                     const lbfgsfloatval_t, const lbfgsfloatval_t, const lbfgsfloatval_t,
                     const lbfgsfloatval_t, int, int, int) {
  auto* problem = static_cast<Problem*>(instance);
  ++problem->iterations;
  return problem->control != nullptr && problem->control->Stopped() ? 1 : 0;
}

}  // namespace

lbfgs_parameter_t SolverParameters(int max_iterations) {
  lbfgs_parameter_t lp;
  lbfgs_parameter_init(&lp);
  lp.max_iterations = max_iterations;
  lp.epsilon = 1e-4;
  lp.past = 3;
  lp.delta = 1e-4;
  return lp;
}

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

}  // namespace eaae::bspline
