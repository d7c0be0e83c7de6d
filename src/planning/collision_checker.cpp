#include "eaae/planning/collision_checker.hpp"

namespace eaae {

MapCollisionChecker::MapCollisionChecker(const OccupancyMap& map, const Esdf& esdf, double radius_m,
                                         double margin_m)
    : map_(map), esdf_(esdf), radius_(radius_m), clearance_(radius_m + margin_m) {}

bool MapCollisionChecker::IsFree(const Vec3& p) const {
  const Aabb& b = map_.geometry().bounds();
  // The bounds may be walls the map cannot hold (an enclosure lies just outside them).
  for (int i = 0; i < 3; ++i) {
    if (p[i] < b.min_W[i] + clearance_ || p[i] > b.max_W[i] - clearance_) return false;
  }
  if (esdf_.DistanceAt(p) < clearance_) return false;
  // Known free at the centre and at the sphere's six extreme points: no unseen obstacle there.
  if (map_.StateAt(p) != VoxelState::kFree) return false;
  for (int i = 0; i < 3; ++i) {
    for (double s : {-radius_, radius_}) {
      Vec3 q = p;
      q[i] += s;
      if (map_.StateAt(q) != VoxelState::kFree) return false;
    }
  }
  return true;
}

double MapCollisionChecker::UnknownShare(const Vec3& p) const {
  const double r = 2.0 * radius_;
  int unknown = 0, n = 0;
  for (int i = 0; i < 3; ++i) {
    for (double s : {-r, r}) {
      Vec3 q = p;
      q[i] += s;
      unknown += map_.StateAt(q) == VoxelState::kUnknown ? 1 : 0;
      ++n;
    }
  }
  return static_cast<double>(unknown) / n;
}

}  // namespace eaae
