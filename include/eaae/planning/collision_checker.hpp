#pragma once
// The narrow, const, thread-safe view of the map that planners use.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "eaae/core/types.hpp"
#include "eaae/mapping/esdf.hpp"
#include "eaae/mapping/occupancy_map.hpp"

namespace eaae {

/// What a search reads of one point along a motion: IsLikelyFree, and where it holds, the
/// Clearance and the UnknownShare there.
struct SearchSample {
  bool likely_free{false};
  double clearance_m{0.0};    ///< only set when likely_free
  double unknown_share{1.0};  ///< only set when likely_free
};

class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  /// True when the UAV's sphere at p lies inside the bounds, in known free space, clear of
  /// occupied voxels: every voxel it touches is known free.
  virtual bool IsFree(const Vec3& p_W) const = 0;
  /// A cheaper test for searches: true whenever IsFree is (it may also pass points IsFree
  /// rejects, so whatever it admits is checked with IsFree before it is flown).
  virtual bool IsLikelyFree(const Vec3& p_W) const = 0;
  /// Distance from p to the nearest occupied voxel (capped by the ESDF), m.
  virtual double Clearance(const Vec3& p_W) const = 0;
  /// The same, interpolated between voxel centres, with its gradient (for optimisers).
  virtual double ClearanceAndGradient(const Vec3& p_W, Vec3* gradient_W) const = 0;
  /// Share (0..1) of unknown voxels among a few probes around p: the risk of unseen obstacles.
  virtual double UnknownShare(const Vec3& p_W) const = 0;
  /// The three answers a search asks of each point, as IsLikelyFree, Clearance and UnknownShare
  /// give them (checkers may answer them together, in fewer map reads).
  virtual SearchSample Sample(const Vec3& p_W) const {
    SearchSample s;
    s.likely_free = IsLikelyFree(p_W);
    if (!s.likely_free) return s;
    s.clearance_m = Clearance(p_W);
    s.unknown_share = UnknownShare(p_W);
    return s;
  }
  virtual const Aabb& bounds() const = 0;
  virtual double radius_m() const = 0;
  /// The least Clearance IsFree accepts, m.
  virtual double required_clearance_m() const = 0;
  /// How deep in known free space IsFree asks a point to lie: every voxel nearer than this is
  /// known free, m.
  virtual double required_known_depth_m() const = 0;
  /// Appends to *centres_W the centres of the voxels within radius_m of p (centre to centre)
  /// that are not known free: unknown, occupied, or outside the map. For optimisers that keep
  /// a curve in known free space.
  virtual void NotKnownFreeNear(const Vec3& p_W, double radius_m,
                                std::vector<Vec3>* centres_W) const = 0;
  /// The edge of the voxels NotKnownFreeNear reports, m.
  virtual double voxel_m() const = 0;
};

/// A checker that answers as `base` does (which must outlive it): decorators derive from it and
/// override what they change.
class ForwardingChecker : public CollisionChecker {
 public:
  explicit ForwardingChecker(const CollisionChecker& base) : base_(base) {}
  bool IsFree(const Vec3& p_W) const override { return base_.IsFree(p_W); }
  bool IsLikelyFree(const Vec3& p_W) const override { return base_.IsLikelyFree(p_W); }
  double Clearance(const Vec3& p_W) const override { return base_.Clearance(p_W); }
  double ClearanceAndGradient(const Vec3& p_W, Vec3* gradient_W) const override {
    return base_.ClearanceAndGradient(p_W, gradient_W);
  }
  double UnknownShare(const Vec3& p_W) const override { return base_.UnknownShare(p_W); }
  const Aabb& bounds() const override { return base_.bounds(); }
  double radius_m() const override { return base_.radius_m(); }
  double required_clearance_m() const override { return base_.required_clearance_m(); }
  double required_known_depth_m() const override { return base_.required_known_depth_m(); }
  void NotKnownFreeNear(const Vec3& p_W, double radius_m,
                        std::vector<Vec3>* centres_W) const override {
    base_.NotKnownFreeNear(p_W, radius_m, centres_W);
  }
  double voxel_m() const override { return base_.voxel_m(); }

 protected:
  const CollisionChecker& base_;
};

/// IsFree away from where the body is now (body_W); within 0.5 m of it IsLikelyFree: the
/// unknown voxels beside the body (a frontier next to a viewpoint) have been beside it all along.
inline bool IsFreeBesideBody(const CollisionChecker& map, const Vec3& p_W, const Vec3& body_W) {
  constexpr double kBodyZone_m = 0.5;
  return (p_W - body_W).norm() < kBodyZone_m ? map.IsLikelyFree(p_W) : map.IsFree(p_W);
}

/// Where MapCollisionChecker's clearance test (part of IsFree and IsLikelyFree) reads distances.
enum class ClearanceSource {
  kEsdf,  ///< the ESDF, which must be current (flushed) when the checker is asked
  /// the map itself: the same answers as a current ESDF gives, without recomputing it (for
  /// checks more frequent than the field is needed). Clearance and its gradient still read the
  /// ESDF.
  kMap,
};

/// A CollisionChecker over an occupancy map and its ESDF (both must outlive it and stay
/// unchanged while planners run).
class MapCollisionChecker final : public CollisionChecker {
 public:
  /// The body sphere grown by known_growth_m (by default half the margin) must lie in known
  /// free space (ray_confirmed_only: OccupancyMap::RayConfirmedFree, not merely free); the
  /// distance to occupied voxels must be at least radius_m + margin_m.
  MapCollisionChecker(const OccupancyMap& map, const Esdf& esdf, double radius_m,
                      double margin_m = 0.0, ClearanceSource source = ClearanceSource::kEsdf,
                      std::optional<double> known_growth_m = std::nullopt,
                      bool ray_confirmed_only = false);
  /// The growth of the known-free sphere that guards against obstacles not yet seen: half the
  /// margin, and at least one voxel diagonal. Rays grazing an obstacle carve the voxels its
  /// surface cuts, so free voxels reach into an unseen obstacle by up to a diagonal, while its
  /// inside, which no ray crosses, stays unknown: a sphere a diagonal wider reaches it.
  static double UnseenObstacleGrowth(const GridGeometry& grid, double margin_m) {
    return std::max(0.5 * margin_m, std::sqrt(3.0) * grid.resolution_m());
  }
  bool IsFree(const Vec3& p_W) const override;
  bool IsLikelyFree(const Vec3& p_W) const override;
  double Clearance(const Vec3& p_W) const override { return esdf_.DistanceAt(p_W); }
  double ClearanceAndGradient(const Vec3& p_W, Vec3* gradient_W) const override {
    return esdf_.Interpolate(p_W, gradient_W);
  }
  double UnknownShare(const Vec3& p_W) const override;
  SearchSample Sample(const Vec3& p_W) const override;
  const Aabb& bounds() const override { return map_.geometry().bounds(); }
  double radius_m() const override { return radius_; }
  double required_clearance_m() const override { return clearance_; }
  double required_known_depth_m() const override { return known_radius_; }
  void NotKnownFreeNear(const Vec3& p_W, double radius_m,
                        std::vector<Vec3>* centres_W) const override;
  double voxel_m() const override { return map_.geometry().resolution_m(); }
  /// How far from a point the tests of it read the map: the clearance or the known-free
  /// sphere, whichever is larger (the ESDF's value there depends on obstacles that near only).
  double reach_m() const { return std::max(clearance_, known_radius_); }

 private:
  // True when the ESDF, were it current, would read at least the clearance at p.
  bool ClearOfObstacles(const Vec3& p_W) const;
  // Within the bounds less the clearance.
  bool InsideBounds(const Vec3& p_W) const;
  // IsLikelyFree's tests of the map's states: p known free, and the 14 probes around it.
  bool KnownFreeAround(const Vec3& p_W, OccupancyMap::StateCursor* at) const;
  double UnknownShare(const Vec3& p_W, OccupancyMap::StateCursor* at) const;
  bool KnownFree(std::int64_t index) const {
    return ray_confirmed_only_ ? map_.RayConfirmedFree(index)
                               : map_.State(index) == VoxelState::kFree;
  }
  const OccupancyMap& map_;
  const Esdf& esdf_;
  double radius_;
  double clearance_;
  double known_radius_;  // the sphere that must be known free
  ClearanceSource source_;
  bool ray_confirmed_only_;
  // kMap: the voxel offsets whose obstacle would bring the ESDF's value under the clearance,
  // nearest first, as coordinates and as linear-index steps; none can be clear when the
  // field's cap itself is under the clearance.
  std::vector<Index3> near_offsets_;
  std::vector<std::int64_t> near_steps_;
  int near_reach_{0};  // the largest coordinate of any offset
  bool never_clear_{false};
};

}  // namespace eaae
