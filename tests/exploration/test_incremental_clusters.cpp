// Incremental clusters against the properties of a from-scratch clustering of the same
// frontier: every voxel in exactly one cluster, radii within the cut-off, largest first; and
// kept clusters where nothing changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "eaae/core/random.hpp"
#include "eaae/exploration/clustering.hpp"

namespace eaae {
namespace {

// Voxel index i on a 200 x 200 x 30 lattice of 0.1 m.
Vec3 Center(std::int64_t i) {
  return 0.1 * Vec3(static_cast<double>(i % 200), static_cast<double>((i / 200) % 200),
                    static_cast<double>(i / 40000));
}
std::int64_t Index(int x, int y, int z) { return x + 200 * (y + 200 * z); }

// A wall's frontier: the voxels of a vertical rectangle.
void AddPatch(int x0, int x1, int y, int z0, int z1, std::set<std::int64_t>* s) {
  for (int x = x0; x <= x1; ++x)
    for (int z = z0; z <= z1; ++z) s->insert(Index(x, y, z));
}

void ExpectPartition(const std::vector<FrontierCluster>& clusters,
                     const std::set<std::int64_t>& frontier, double cutoff_m) {
  std::set<std::int64_t> seen;
  for (size_t c = 0; c < clusters.size(); ++c) {
    const FrontierCluster& k = clusters[c];
    ASSERT_EQ(k.voxels.size(), k.points_W.size());
    if (c > 0) {
      EXPECT_GE(clusters[c - 1].size(), k.size());
    }
    Vec3 mean = Vec3::Zero();
    for (size_t i = 0; i < k.size(); ++i) {
      EXPECT_TRUE(frontier.count(k.voxels[i])) << "not frontier: " << k.voxels[i];
      EXPECT_TRUE(seen.insert(k.voxels[i]).second) << "in two clusters: " << k.voxels[i];
      EXPECT_NEAR((k.points_W[i] - Center(k.voxels[i])).norm(), 0.0, 1e-12);
      mean += k.points_W[i];
    }
    mean /= static_cast<double>(k.size());
    EXPECT_NEAR((mean - k.centroid_W).norm(), 0.0, 1e-9);
    double radius = 0.0;
    for (const Vec3& p : k.points_W) radius = std::max(radius, (p - k.centroid_W).norm());
    EXPECT_NEAR(radius, k.radius_m, 1e-9);
    EXPECT_LE(k.radius_m, cutoff_m + 1e-9);
  }
  EXPECT_EQ(seen.size(), frontier.size());
}

TEST(IncrementalClusters, PartitionLikeFromScratchAndKeepWhatDidNotChange) {
  ClusteringParams params;  // cut-off 2.73 m
  RandomStream rng(1, "clustering");
  IncrementalClusters inc(&Center);
  // Two walls far apart.
  std::set<std::int64_t> frontier;
  AddPatch(10, 60, 20, 0, 20, &frontier);
  AddPatch(120, 190, 150, 0, 25, &frontier);
  std::vector<std::int64_t> v(frontier.begin(), frontier.end());
  inc.Update(v, params, rng);
  ExpectPartition(inc.clusters(), frontier, params.max_radius_m);
  EXPECT_EQ(inc.reclustered(), frontier.size());
  // The first wall is partly seen (a strip leaves the frontier) and grows at its end; the
  // second does not change.
  for (int x = 10; x <= 30; ++x)
    for (int z = 0; z <= 20; ++z) frontier.erase(Index(x, 20, z));
  AddPatch(61, 80, 20, 0, 20, &frontier);
  v.assign(frontier.begin(), frontier.end());
  std::shuffle(v.begin(), v.end(), rng.engine());  // any order
  const size_t before = inc.clusters().size();
  inc.Update(v, params, rng);
  ExpectPartition(inc.clusters(), frontier, params.max_radius_m);
  EXPECT_GT(inc.kept(), 0u);
  EXPECT_LT(inc.kept(), before);
  // Only the first wall's voxels were clustered again.
  std::set<std::int64_t> first_wall;
  AddPatch(31, 80, 20, 0, 20, &first_wall);
  EXPECT_LE(inc.reclustered(), first_wall.size());
  // The same frontier from scratch partitions it the same way in what matters.
  std::vector<Vec3> points;
  for (std::int64_t i : v) points.push_back(Center(i));
  RandomStream rng2(2, "clustering");
  ExpectPartition(DivisiveKMeans(points, v, params, rng2), frontier, params.max_radius_m);
  // Nothing changes: every cluster kept, nothing clustered again.
  const size_t now = inc.clusters().size();
  inc.Update(v, params, rng);
  EXPECT_EQ(inc.kept(), now);
  EXPECT_EQ(inc.reclustered(), 0u);
  // The frontier gone: no cluster left.
  inc.Update({}, params, rng);
  EXPECT_TRUE(inc.clusters().empty());
}

}  // namespace
}  // namespace eaae
