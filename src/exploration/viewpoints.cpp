#include "eaae/exploration/viewpoints.hpp"

#include <algorithm>
#include <cmath>

#include "eaae/core/error.hpp"

namespace eaae {

void ViewpointParams::Validate() const {
  ValidateFields(*this, "exploration");
  Require(!ring_radii_m.empty() && !ring_heights_m.empty(), "exploration.viewpoint rings",
          static_cast<double>(ring_radii_m.size()), "non-empty");
  for (double r : ring_radii_m)
    Require(std::isfinite(r) && r > 0.0, "exploration.ring_radii_m", r, "> 0");
  for (double h : ring_heights_m)
    Require(std::isfinite(h), "exploration.ring_heights_m", h, "finite");
}

bool ClusterFeasible(const OccupancyMap& map, const FrontierCluster& c, double radius_m) {
  const GridGeometry& g = map.geometry();
  const Index3 lo = g.CoordOf(c.centroid_W - Vec3::Constant(radius_m));
  const Index3 hi = g.CoordOf(c.centroid_W + Vec3::Constant(radius_m));
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Index3 v(x, y, z);
        if (!g.InGrid(v)) continue;
        if ((g.Center(v) - c.centroid_W).norm() > radius_m + 0.5 * g.resolution_m()) continue;
        if (map.State(g.Linear(v)) == VoxelState::kOccupied) return false;
      }
    }
  }
  return true;
}

bool Sees(const OccupancyMap& map, const Vec3& p, double yaw, const Vec3& target,
          const ViewpointParams& params) {
  const Vec3 d = target - p;
  const double range = d.norm();
  if (range > params.range_max_m || range < 1e-6) return false;
  // Camera frame of a level body with this yaw: x forward, y left, z up.
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double fx = c * d.x() + s * d.y(), fy = -s * d.x() + c * d.y();
  if (fx <= 0.0) return false;
  if (std::abs(std::atan2(fy, fx)) > 0.5 * params.hfov_rad) return false;
  if (std::abs(std::atan2(d.z(), fx)) > 0.5 * params.vfov_rad) return false;
  bool blocked = false;
  const Index3 target_key = map.geometry().KeyOf(target);
  TraverseRay(p, target, map.geometry().resolution_m(), [&](const Index3& key) {
    if (blocked || key == target_key) return;
    const Index3 cc = key - map.geometry().key_lo();
    if (map.geometry().InGrid(cc) && map.State(map.geometry().Linear(cc)) == VoxelState::kOccupied)
      blocked = true;
  });
  return !blocked;
}

std::vector<Viewpoint> SampleViewpoints(const OccupancyMap& map, const CollisionChecker& free_space,
                                        const FrontierCluster& cluster, const Vec3& uav_p,
                                        const ViewpointParams& params) {
  std::vector<Viewpoint> out = RingViewpoints(map, free_space, cluster, params);
  SortViewpoints(&out, uav_p);
  return out;
}

void SortViewpoints(std::vector<Viewpoint>* viewpoints, const Vec3& uav_p) {
  std::stable_sort(viewpoints->begin(), viewpoints->end(),
                   [&](const Viewpoint& x, const Viewpoint& y) {
                     if (x.visible != y.visible) return x.visible > y.visible;
                     return (x.p_W - uav_p).squaredNorm() < (y.p_W - uav_p).squaredNorm();
                   });
}

Aabb ViewpointReach(const FrontierCluster& cluster, const ViewpointParams& params,
                    double checker_reach_m, double voxel_m) {
  double ring_r = 0.0, ring_lo = 0.0, ring_hi = 0.0;
  for (double r : params.ring_radii_m) ring_r = std::max(ring_r, r);
  for (double h : params.ring_heights_m) {
    ring_lo = std::min(ring_lo, h);
    ring_hi = std::max(ring_hi, h);
  }
  Vec3 lo = cluster.centroid_W - Vec3(ring_r, ring_r, -ring_lo);
  Vec3 hi = cluster.centroid_W + Vec3(ring_r, ring_r, ring_hi);
  // The feasibility test's ball lies within the feasibility radius of the centroid.
  lo = lo.cwiseMin(cluster.centroid_W - Vec3::Constant(params.feasibility_radius_m));
  hi = hi.cwiseMax(cluster.centroid_W + Vec3::Constant(params.feasibility_radius_m));
  for (const Vec3& p : cluster.points_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 grow = Vec3::Constant(checker_reach_m + voxel_m);
  return Aabb{lo - grow, hi + grow};
}

std::vector<Viewpoint> RingViewpoints(const OccupancyMap& map, const CollisionChecker& free_space,
                                      const FrontierCluster& cluster,
                                      const ViewpointParams& params) {
  // Score against an evenly spread subset of the cluster's voxels.
  std::vector<Vec3> targets;
  const size_t n = cluster.points_W.size();
  const size_t stride = std::max<size_t>(1, n / static_cast<size_t>(params.max_scored_points));
  for (size_t i = 0; i < n; i += stride) targets.push_back(cluster.points_W[i]);
  std::vector<Viewpoint> out;
  for (double h : params.ring_heights_m) {
    for (double r : params.ring_radii_m) {
      for (int k = 0; k < params.samples_per_ring; ++k) {
        const double a = 2.0 * M_PI * k / params.samples_per_ring;
        const Vec3 p = cluster.centroid_W + Vec3(r * std::cos(a), r * std::sin(a), h);
        if (!free_space.IsFree(p)) continue;
        Viewpoint v;
        v.p_W = p;
        v.yaw_rad = std::atan2(cluster.centroid_W.y() - p.y(), cluster.centroid_W.x() - p.x());
        for (const Vec3& t : targets) v.visible += Sees(map, p, v.yaw_rad, t, params) ? 1 : 0;
        if (v.visible == 0) continue;
        v.score = static_cast<double>(v.visible) / static_cast<double>(targets.size());
        out.push_back(v);
      }
    }
  }
  return out;
}

}  // namespace eaae
