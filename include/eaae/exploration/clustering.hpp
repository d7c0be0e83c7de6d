#pragma once
// Divisive k-means over frontier voxels (paper, section III-B): split by 2-means, recursively,
// until every cluster fits one view, r_max <= tan(FoV_h / 2) * d_max.
#include <cstdint>
#include <functional>
#include <span>
#include <unordered_map>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/core/random.hpp"
#include "eaae/core/types.hpp"

namespace eaae {

struct FrontierCluster {
  std::vector<std::int64_t> voxels;  ///< map indices of its frontier voxels
  std::vector<Vec3> points_W;        ///< their centres, same order
  Vec3 centroid_W{Vec3::Zero()};
  double radius_m{0.0};  ///< largest point-to-centroid distance
  /// Its name while IncrementalClusters keeps it (from 1, never reused); 0: not kept.
  std::uint64_t id{0};
  size_t size() const { return voxels.size(); }
};

struct ClusteringParams {
  double max_radius_m{2.73};  ///< tan(1.0 / 2) * 5.0
  int lloyd_iterations{12};
  /// Its fields in the `exploration` section (the cut-off is set from the camera).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"lloyd_iterations", &lloyd_iterations, Closed(1, 100),
                   "k-means iterations of each split"});
  }
  void Validate() const;
  /// The paper's cut-off for a camera: tan(hfov / 2) * range_max.
  static double CutoffFor(double hfov_rad, double range_max_m);
};

/// Arrays DivisiveKMeans reuses from one call to the next, so that a big frontier's are not
/// allocated, and their pages faulted in, afresh at each decision. One per thread.
struct ClusteringScratch {
  /// The points by axis, each set being split a contiguous range.
  struct Axes {
    std::vector<double> x, y, z;
    std::vector<int> id;  ///< index in the input
    void Resize(size_t n) { x.resize(n), y.resize(n), z.resize(n), id.resize(n); }
  };
  Axes points, moved;
  std::vector<char> side;
  std::vector<Vec3> input_W;  ///< for the caller: the points it clusters
};

/// Clusters the points (with their voxel indices); deterministic for the stream's state.
/// Every point lands in exactly one cluster; clusters come largest first. `scratch`: arrays to
/// reuse (none: fresh ones).
std::vector<FrontierCluster> DivisiveKMeans(std::span<const Vec3> points_W,
                                            std::span<const std::int64_t> voxels,
                                            const ClusteringParams& params, RandomStream& rng,
                                            ClusteringScratch* scratch = nullptr);

/// Clusters kept between decisions (in the manner of FUEL's incremental frontier clusters):
/// each update keeps every cluster whose voxels are all still frontier and that no new
/// frontier voxel lies near (within the cut-off of its centroid); the others are dissolved and
/// their remaining voxels clustered again with the new ones by DivisiveKMeans. The result has
/// the properties of a from-scratch clustering of the same set (every voxel in exactly one
/// cluster, every radius within the cut-off, largest first); its cost grows with what changed,
/// not with the frontier's size. A kept cluster keeps its id; each new one gets a new id.
class IncrementalClusters {
 public:
  /// `center`: a voxel index's centre in the world (the map geometry's).
  explicit IncrementalClusters(std::function<Vec3(std::int64_t)> center);
  /// Brings the clusters to the frontier voxels `voxels` (each once, any order).
  void Update(std::span<const std::int64_t> voxels, const ClusteringParams& params,
              RandomStream& rng);
  const std::vector<FrontierCluster>& clusters() const { return clusters_; }
  /// Voxels clustered again at the last update (the new and those of dissolved clusters).
  size_t reclustered() const { return reclustered_; }
  size_t kept() const { return kept_; }

 private:
  std::function<Vec3(std::int64_t)> center_;
  std::vector<FrontierCluster> clusters_;
  // Two bits a voxel up to the highest index seen (a quarter of a byte-a-voxel map's memory),
  // all 0 between updates.
  std::vector<std::uint64_t> frontier_bits_, held_bits_;
  size_t reclustered_{0}, kept_{0};
  std::uint64_t next_id_{1};
};

}  // namespace eaae
