#include "eaae/planning/collision_checker.hpp"

#include <cmath>

namespace eaae {

MapCollisionChecker::MapCollisionChecker(const OccupancyMap& map, const Esdf& esdf, double radius_m,
                                         double margin_m)
    : map_(map),
      esdf_(esdf),
      radius_(radius_m),
      clearance_(radius_m + margin_m),
      known_radius_(radius_m + 0.5 * margin_m) {}

bool MapCollisionChecker::IsLikelyFree(const Vec3& p) const {
  const Aabb& b = map_.geometry().bounds();
  // The bounds may be walls the map cannot hold (an enclosure lies just outside them).
  for (int i = 0; i < 3; ++i) {
    if (p[i] < b.min_W[i] + clearance_ || p[i] > b.max_W[i] - clearance_) return false;
  }
  if (esdf_.DistanceAt(p) < clearance_) return false;
  // Known free at the centre and at 14 points on the known-free sphere (axes and diagonals).
  if (map_.StateAt(p) != VoxelState::kFree) return false;
  const double r = known_radius_;
  const double d = r / std::sqrt(3.0);
  static const double kDirs[14][3] = {
      {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
      {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
  for (int k = 0; k < 14; ++k) {
    const double s = k < 6 ? r : d;
    const Vec3 q = p + s * Vec3(kDirs[k][0], kDirs[k][1], kDirs[k][2]);
    if (map_.StateAt(q) != VoxelState::kFree) return false;
  }
  return true;
}

bool MapCollisionChecker::IsFree(const Vec3& p) const {
  if (!IsLikelyFree(p)) return false;
  // Every voxel the known-free sphere touches: the probes alone pass between the voxels of a
  // thin unseen obstacle (a goal 0.23 m from an unseen tree of radius 0.23 m passed them).
  const GridGeometry& g = map_.geometry();
  const double res = g.resolution_m();
  const double r2 = known_radius_ * known_radius_;
  const Index3 lo = g.CoordOf(p - Vec3::Constant(known_radius_));
  const Index3 hi = g.CoordOf(p + Vec3::Constant(known_radius_));
  const Vec3 origin = g.key_lo().cast<double>() * res;  // corner of coordinate (0, 0, 0)
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Index3 c(x, y, z);
        // Squared distance from p to the voxel's cube.
        const Vec3 cmin = origin + c.cast<double>() * res;
        const Vec3 near = p.cwiseMax(cmin).cwiseMin(cmin + Vec3::Constant(res));
        if ((near - p).squaredNorm() > r2) continue;
        if (!g.InGrid(c) || map_.State(g.Linear(c)) != VoxelState::kFree) return false;
      }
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
