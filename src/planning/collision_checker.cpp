#include "eaae/planning/collision_checker.hpp"

#include <cmath>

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
  // Known free at the centre and at 14 points around it (axes and diagonals) a little outside
  // the body: the ESDF only sees occupied voxels, so this is what keeps unseen obstacles (a
  // thin tree beside the path) off the body.
  if (map_.StateAt(p) != VoxelState::kFree) return false;
  const double r = radius_ + 0.5 * (clearance_ - radius_);
  const double d = r / std::sqrt(3.0);
  static const double kDirs[14][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1},
                                      {0, 0, -1}, {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1},
                                      {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
  for (int k = 0; k < 14; ++k) {
    const double s = k < 6 ? r : d;
    const Vec3 q = p + s * Vec3(kDirs[k][0], kDirs[k][1], kDirs[k][2]);
    if (map_.StateAt(q) != VoxelState::kFree) return false;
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
