#pragma once
// A collision checker that also keeps the UAV's centre out of balls the map does not hold: a
// team's other UAVs, hovering or flying, where they were last heard of.
#include <vector>

#include "eaae/planning/collision_checker.hpp"

namespace eaae {

/// The UAV's centre must stay at least radius_m from c_W, m.
struct KeepOut {
  Vec3 c_W{Vec3::Zero()};
  double radius_m{0.0};
};

/// `base` with the balls of `keep_out` as obstacles: a ball counts as an obstacle sphere of
/// radius radius_m - base.required_clearance_m() (at least a point), so that IsFree's
/// clearance test holds exactly where the centre is radius_m from the ball's centre or farther.
/// Clearance and its gradient take the nearer of the map and the balls; the rest is the base's.
/// Both must outlive it; `keep_out` is read at every call (its owner updates it between plans,
/// never while one runs).
class KeepOutChecker final : public ForwardingChecker {
 public:
  KeepOutChecker(const CollisionChecker& base, const std::vector<KeepOut>& keep_out)
      : ForwardingChecker(base), keep_out_(keep_out) {}
  bool IsFree(const Vec3& p_W) const override { return Clear(p_W) && base_.IsFree(p_W); }
  bool IsLikelyFree(const Vec3& p_W) const override {
    return Clear(p_W) && base_.IsLikelyFree(p_W);
  }
  double Clearance(const Vec3& p_W) const override;
  double ClearanceAndGradient(const Vec3& p_W, Vec3* gradient_W) const override;

 private:
  /// Distance from p to the nearest ball as an obstacle surface, m (infinite without balls),
  /// and the unit vector away from it.
  double BallDistance(const Vec3& p_W, Vec3* away_W) const;
  bool Clear(const Vec3& p_W) const {
    return keep_out_.empty() || BallDistance(p_W, nullptr) >= base_.required_clearance_m();
  }
  const std::vector<KeepOut>& keep_out_;
};

}  // namespace eaae
