#pragma once
// Cluster feasibility and viewpoints (paper, section III-B): reject clusters whose centroid
// neighbourhood holds occupied voxels; sample viewpoints on rings around each centroid, keep
// those in known free space with clearance, yaw each toward the centroid, and score them by the
// cluster's frontier voxels they can see.
#include <optional>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/exploration/clustering.hpp"
#include "eaae/mapping/occupancy_map.hpp"
#include "eaae/planning/collision_checker.hpp"

namespace eaae {

struct ViewpointParams {
  double feasibility_radius_m{0.3};  ///< centroid neighbourhood that must hold no occupied voxel
  std::vector<double> ring_radii_m{1.0, 1.75, 2.5, 3.25};
  std::vector<double> ring_heights_m{0.0, -0.5, 0.5};  ///< relative to the centroid
  int samples_per_ring{8};
  double hfov_rad{1.0};
  double vfov_rad{0.7752};
  double range_max_m{5.0};
  int max_scored_points{40};  ///< frontier voxels sampled to score visibility
  /// Its fields in the `exploration` section (the camera's are set from the sensor).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"feasibility_radius_m", &feasibility_radius_m, Ge(0),
                   "centroid neighbourhood that must hold no occupied voxel, m"});
    a->Visit(Param{"samples_per_ring", &samples_per_ring, Closed(1, 360),
                   "viewpoint samples on each ring round a centroid"});
    a->Visit(Param{"max_scored_points", &max_scored_points, Ge(1),
                   "frontier voxels sampled to score a viewpoint's visibility"});
  }
  void Validate() const;
};

struct Viewpoint {
  Vec3 p_W{Vec3::Zero()};
  double yaw_rad{0.0};
  int visible{0};     ///< of the scored frontier voxels, how many it sees
  double score{0.0};  ///< visible share of the scored voxels
};

/// The paper's filter: no known occupied voxel within the radius of the centroid.
bool ClusterFeasible(const OccupancyMap& map, const FrontierCluster& c, double radius_m);

/// Viewpoints of a cluster, best first (most visible frontier voxels, then nearest the UAV):
/// SortViewpoints of RingViewpoints.
std::vector<Viewpoint> SampleViewpoints(const OccupancyMap& map, const CollisionChecker& free_space,
                                        const FrontierCluster& cluster, const Vec3& uav_p_W,
                                        const ViewpointParams& params);
/// The viewpoints that see some of the cluster, in sampling order: they depend on the cluster
/// and on the map inside ViewpointReach only, not on the UAV.
std::vector<Viewpoint> RingViewpoints(const OccupancyMap& map, const CollisionChecker& free_space,
                                      const FrontierCluster& cluster,
                                      const ViewpointParams& params);
/// Best first: most visible frontier voxels, then nearest the UAV (stable).
void SortViewpoints(std::vector<Viewpoint>* viewpoints, const Vec3& uav_p_W);
/// A box holding every voxel that ClusterFeasible and RingViewpoints read for the cluster:
/// its voxels and the rings, grown by `checker_reach_m` (how far from a point the free-space
/// checker's test of it reads) and one voxel.
Aabb ViewpointReach(const FrontierCluster& cluster, const ViewpointParams& params,
                    double checker_reach_m, double voxel_m);

/// True when the voxel centre `target` is in the camera's view from (p, yaw) with nothing
/// occupied in between (unknown does not block: the frontier borders it).
bool Sees(const OccupancyMap& map, const Vec3& p_W, double yaw_rad, const Vec3& target_W,
          const ViewpointParams& params);

}  // namespace eaae
