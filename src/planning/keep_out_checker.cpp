#include "eaae/planning/keep_out_checker.hpp"

#include <algorithm>
#include <limits>

namespace eaae {

double KeepOutChecker::BallDistance(const Vec3& p_W, Vec3* away_W) const {
  double best = std::numeric_limits<double>::infinity();
  const double clearance_m = base_.required_clearance_m();
  for (const KeepOut& k : keep_out_) {
    const Vec3 d = p_W - k.c_W;
    const double n = d.norm();
    const double surface_m = n - std::max(0.0, k.radius_m - clearance_m);
    if (surface_m < best) {
      best = surface_m;
      if (away_W != nullptr) *away_W = n > 1e-9 ? Vec3(d / n) : Vec3(Vec3::UnitZ());
    }
  }
  return best;
}

double KeepOutChecker::Clearance(const Vec3& p_W) const {
  const double map_m = base_.Clearance(p_W);
  if (keep_out_.empty()) return map_m;
  return std::min(map_m, BallDistance(p_W, nullptr));
}

double KeepOutChecker::ClearanceAndGradient(const Vec3& p_W, Vec3* gradient_W) const {
  const double map_m = base_.ClearanceAndGradient(p_W, gradient_W);
  if (keep_out_.empty()) return map_m;
  Vec3 away = Vec3::Zero();
  const double ball_m = BallDistance(p_W, &away);
  if (ball_m >= map_m) return map_m;
  if (gradient_W != nullptr) *gradient_W = away;
  return ball_m;
}

}  // namespace eaae
