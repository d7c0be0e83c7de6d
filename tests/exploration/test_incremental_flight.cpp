// Item 1 of the tour issue after every frame of a recorded flight through `pillars`: the kept
// clusters partition the frontier as a from-scratch clustering does (every frontier voxel in
// exactly one cluster, every radius within the cut-off, largest first), and every kept
// cluster's viewpoints that the change log calls unchanged are those found afresh.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "eaae/exploration/decision.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae {
namespace {

void ExpectPartition(const std::vector<FrontierCluster>& clusters,
                     std::span<const std::int64_t> frontier, double cutoff_m, int frame) {
  const std::set<std::int64_t> want(frontier.begin(), frontier.end());
  std::set<std::int64_t> seen;
  for (size_t c = 0; c < clusters.size(); ++c) {
    const FrontierCluster& k = clusters[c];
    if (c > 0) {
      EXPECT_GE(clusters[c - 1].size(), k.size()) << "frame " << frame;
    }
    EXPECT_LE(k.radius_m, cutoff_m + 1e-9) << "frame " << frame;
    for (std::int64_t v : k.voxels) {
      EXPECT_TRUE(want.count(v)) << "frame " << frame << ": not frontier " << v;
      EXPECT_TRUE(seen.insert(v).second) << "frame " << frame << ": in two clusters " << v;
    }
  }
  EXPECT_EQ(seen.size(), want.size()) << "frame " << frame;
}

bool SameViewpoints(const std::vector<Viewpoint>& a, const std::vector<Viewpoint>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].p_W != b[i].p_W || a[i].yaw_rad != b[i].yaw_rad || a[i].visible != b[i].visible) {
      return false;
    }
  }
  return true;
}

TEST(IncrementalFlight, KeptClustersAndViewpointsMatchAfreshAfterEveryFrame) {
  const World world(io::LoadWorldSpec("pillars"));
  auto map = MakeOccupancyMap(MapParams{}, world.bounds());
  FrontierSet frontiers(map->geometry());
  Esdf esdf(map->geometry(), EsdfParams{});
  const DepthCamera camera{CameraParams{}};
  RandomStream sensor(1, "sensor"), rng(1, "clustering");
  DecisionParams params;
  params.incremental_clusters = DecisionParams::ClusterReuse::kOn;
  const QuadrotorParams quad;
  const DecisionMaker maker(params, quad);
  const auto policy = MakePolicy("eaae-tour");
  DecisionContext ctx;
  const Vec3 start = world.start_p_W();
  {
    ScanUpdate u;
    map->MarkFree(start, 1.0, &u);
    ctx.NoteMapUpdate(map->geometry(), u);
    frontiers.Update(*map, u.changed);
    esdf.Update(*map, u);
  }
  // The flight: out from the start along a loop between the pillars, turning as it goes.
  constexpr int kFrames = 90;
  constexpr int kDecideEvery = 10;
  int checked = 0, reused = 0;
  for (int f = 0; f < kFrames; ++f) {
    const double s = static_cast<double>(f) / kFrames;
    const Vec3 p = start + Vec3(4.0 * std::sin(2 * M_PI * s), 4.0 * (1.0 - std::cos(2 * M_PI * s)),
                                0.2 * std::sin(6 * M_PI * s));
    const double yaw = 4 * M_PI * s;
    const DepthFrame frame = camera.Capture(world, p, YawAttitude(yaw), sensor);
    ScanUpdate u;
    map->Integrate(frame.origin_W, frame.hits_W, frame.free_ends_W, &u);
    ctx.NoteMapUpdate(map->geometry(), u);
    frontiers.Update(*map, u.changed);
    esdf.Update(*map, u);
    if (f % kDecideEvery == kDecideEvery - 1) {
      QuadState uav;
      uav.p_WB = p;
      uav.omega_radps.setConstant(quad.HoverOmega());
      FlatState ref;
      ref.p_W = p;
      ref.yaw_rad = yaw;
      const Decision d =
          maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng, nullptr, &ctx);
      reused += static_cast<int>(d.views_reused);
    }
    if (!ctx.clusters) continue;
    // The clusters as the next decision would see them.
    IncrementalClusters next = *ctx.clusters;
    RandomStream probe(static_cast<std::uint64_t>(f), "probe");
    next.Update(frontiers.voxels(), params.clustering, probe);
    ExpectPartition(next.clusters(), frontiers.voxels(), params.clustering.max_radius_m, f);
    // Each kept cluster's viewpoints the log calls unchanged, against a fresh look.
    const MapCollisionChecker space = maker.ViewpointSpace(*map, esdf);
    for (const FrontierCluster& c : ctx.clusters->clusters()) {
      const auto it = ctx.views.find(c.id);
      if (it == ctx.views.end()) continue;
      const Aabb reach =
          ViewpointReach(c, params.viewpoints, space.reach_m(), map->geometry().resolution_m());
      if (ctx.changes->ChangedSince(reach.min_W, reach.max_W, it->second.stamp)) continue;
      const bool feasible = ClusterFeasible(*map, c, params.viewpoints.feasibility_radius_m);
      ASSERT_EQ(feasible, it->second.feasible) << "frame " << f << ", cluster " << c.id;
      if (feasible) {
        EXPECT_TRUE(SameViewpoints(RingViewpoints(*map, space, c, params.viewpoints),
                                   it->second.viewpoints))
            << "frame " << f << ", cluster " << c.id;
      }
      ++checked;
    }
  }
  // The checks ran on kept viewpoints, and decisions reused some.
  EXPECT_GT(checked, 50);
  EXPECT_GT(reused, 0);
}

}  // namespace
}  // namespace eaae
