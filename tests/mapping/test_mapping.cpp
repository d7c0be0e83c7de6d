#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <span>
#include <vector>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/io/map_io.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/esdf.hpp"
#include "eaae/mapping/explorable.hpp"
#include "eaae/mapping/frontiers.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae {
namespace {

const Aabb kBox{Vec3(-5, -5, 0), Vec3(5, 5, 3)};

std::unique_ptr<OccupancyMap> Map(MapBackend b = MapBackend::kNative, const Aabb& box = kBox) {
  MapParams p;
  p.backend = b;
  return MakeOccupancyMap(p, box);
}

// 100 frames along a flight through pillars: a loop with turns and altitude changes.
std::vector<DepthFrame> PillarsFlight(const World& w) {
  const DepthCamera cam{CameraParams{}};
  RandomStream rng(3, "sensor");
  std::vector<DepthFrame> frames;
  for (int k = 0; k < 100; ++k) {
    const double a = 2.0 * M_PI * k / 100.0;
    const Vec3 p(4.0 * std::cos(a) - 4.0, 2.0 * std::sin(a), 1.0 + 0.3 * std::sin(3 * a));
    frames.push_back(cam.Capture(w, p, YawAttitude(a + M_PI / 2), rng));
  }
  return frames;
}

TEST(GridGeometry, CoversVoxelCentresInsideTheBounds) {
  const GridGeometry g(Aabb{Vec3(-11, -11, 0), Vec3(11, 11, 2.5)}, 0.1);
  EXPECT_EQ(g.dims(), Index3(220, 220, 25));
  EXPECT_EQ(g.key_lo(), Index3(-110, -110, 0));
  EXPECT_NEAR((g.Center(Index3(0, 0, 0)) - Vec3(-10.95, -10.95, 0.05)).norm(), 0.0, 1e-12);
  const std::int64_t i = g.Linear(Index3(3, 4, 5));
  EXPECT_EQ(g.Coord(i), Index3(3, 4, 5));
  EXPECT_THROW(GridGeometry(Aabb{Vec3(-1e4, -1e4, 0), Vec3(1e4, 1e4, 10)}, 0.1, 2e9),
               ParameterError);
}

TEST(TraverseRay, SameKeysAsOctomapComputeRayKeys) {
  octomap::OcTree tree(0.1);
  RandomStream rng(11, "rays");
  octomap::KeyRay ray;
  for (int k = 0; k < 500; ++k) {
    const Vec3 o(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(0, 2));
    const Vec3 e = o + Vec3(rng.Uniform(-4, 4), rng.Uniform(-4, 4), rng.Uniform(-1, 1));
    // Float-representable points so both walk the same numbers.
    const Vec3 of = o.cast<float>().cast<double>(), ef = e.cast<float>().cast<double>();
    std::vector<Index3> ours;
    TraverseRay(of, ef, 0.1, [&](const Index3& key) { ours.push_back(key); });
    ASSERT_TRUE(tree.computeRayKeys(octomap::point3d(of.x(), of.y(), of.z()),
                                    octomap::point3d(ef.x(), ef.y(), ef.z()), ray));
    std::vector<Index3> theirs;
    for (const auto& key : ray) theirs.emplace_back(key[0] - 32768, key[1] - 32768, key[2] - 32768);
    // OctoMap works in float; allow a rare tie broken the other way.
    size_t same = 0;
    for (size_t i = 0; i < std::min(ours.size(), theirs.size()); ++i)
      same += ours[i] == theirs[i] ? 1 : 0;
    EXPECT_GE(same + 2, std::max(ours.size(), theirs.size())) << k;
  }
}

TEST(OccupancyMap, OneFrameFacingAWall) {
  WorldSpec s;
  s.bounds = kBox;
  s.boxes.push_back(Box{Vec3(3.5, 0, 1.5), Vec3(1, 10, 3), 0.0});  // face at x = 3
  const World w(s);
  const DepthCamera cam{CameraParams{}};
  RandomStream rng(1, "sensor");
  const DepthFrame f = cam.Capture(w, Vec3(0, 0, 1.5), YawAttitude(0.0), rng);
  for (MapBackend b : {MapBackend::kNative, MapBackend::kOctomap}) {
    auto map = Map(b);
    map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
    EXPECT_EQ(map->StateAt(Vec3(3.05, 0.05, 1.55)), VoxelState::kOccupied) << map->backend_name();
    EXPECT_EQ(map->StateAt(Vec3(3.05, 0.55, 1.25)), VoxelState::kOccupied);
    EXPECT_EQ(map->StateAt(Vec3(1.55, 0.05, 1.55)), VoxelState::kFree);
    EXPECT_EQ(map->StateAt(Vec3(2.85, 0.05, 1.55)), VoxelState::kFree);
    EXPECT_EQ(map->StateAt(Vec3(3.25, 0.05, 1.55)), VoxelState::kUnknown);   // behind the wall
    EXPECT_EQ(map->StateAt(Vec3(-1.05, 0.05, 1.55)), VoxelState::kUnknown);  // behind the camera
    const MapCounts c = map->Counts();
    EXPECT_EQ(c.total(), map->geometry().size());
    EXPECT_GT(c.occupied, 1000);
    // One update: a hit voxel holds the hit log-odds exactly.
    const float l = map->LogOdds(*map->geometry().IndexOf(Vec3(3.05, 0.05, 1.55)));
    EXPECT_NEAR(l, std::log(0.7 / 0.3), 1e-6);
  }
}

TEST(OccupancyMap, ACloneIsIndependentAndIntegratesAsTheOriginal) {
  WorldSpec s;
  s.bounds = kBox;
  s.boxes.push_back(Box{Vec3(3.5, 0, 1.5), Vec3(1, 10, 3), 0.0});
  const World w(s);
  const DepthCamera cam{CameraParams{}};
  RandomStream rng(1, "sensor");
  const DepthFrame f0 = cam.Capture(w, Vec3(0, 0, 1.5), YawAttitude(0.0), rng);
  const DepthFrame f1 = cam.Capture(w, Vec3(0, 0, 1.5), YawAttitude(M_PI / 2), rng);
  for (MapBackend b : {MapBackend::kNative, MapBackend::kOctomap}) {
    auto map = Map(b);
    map->Integrate(f0.origin_W, f0.hits_W, f0.free_ends_W, nullptr);
    const std::unique_ptr<OccupancyMap> copy = map->Clone();
    EXPECT_EQ(copy->backend_name(), map->backend_name());
    const MapCounts before = map->Counts();
    // The next frame into the copy only: the original keeps what it held.
    copy->Integrate(f1.origin_W, f1.hits_W, f1.free_ends_W, nullptr);
    EXPECT_EQ(map->Counts().free, before.free) << map->backend_name();
    EXPECT_GT(copy->Counts().free, before.free);
    // And the original given the same frame agrees with the copy voxel by voxel.
    map->Integrate(f1.origin_W, f1.hits_W, f1.free_ends_W, nullptr);
    for (std::int64_t i = 0; i < map->geometry().size(); ++i) {
      ASSERT_EQ(map->State(i), copy->State(i)) << i;
      const float a = map->LogOdds(i), c = copy->LogOdds(i);
      ASSERT_TRUE(std::isnan(a) ? std::isnan(c) : a == c) << i;  // NaN: unknown
    }
  }
}

TEST(OccupancyMap, ClearOccupiedFreesTheBodyAndReportsIt) {
  auto map = Map();
  const GridGeometry& g = map->geometry();
  const Vec3 body(1.05, 1.05, 1.05);
  const std::int64_t inside = *g.IndexOf(body + Vec3(0.1, 0, 0)),
                     outside = *g.IndexOf(body + Vec3(0.5, 0, 0));
  map->SetLogOdds(inside, map->clamp_max_log());
  map->SetLogOdds(outside, map->clamp_max_log());
  ScanUpdate u;
  map->ClearOccupied(body, 0.25, &u);
  EXPECT_EQ(map->State(inside), VoxelState::kFree);
  EXPECT_EQ(map->State(outside), VoxelState::kOccupied);
  ASSERT_EQ(u.changed.size(), 1u);
  EXPECT_EQ(u.changed[0], inside);
  EXPECT_EQ(u.newly_known, 0);
  EXPECT_EQ(map->State(*g.IndexOf(body)), VoxelState::kUnknown);  // unknown stays unknown
}

TEST(OccupancyMap, SpaceAssumedFreeIsNotRayConfirmedUntilARayCrossesIt) {
  for (const MapBackend b : {MapBackend::kNative, MapBackend::kOctomap}) {
    auto map = Map(b);
    const GridGeometry& g = map->geometry();
    const Vec3 start(0.05, 0.05, 1.05);
    ScanUpdate u;
    map->MarkFree(start, 1.0, &u);
    const std::int64_t near = *g.IndexOf(start + Vec3(0.3, 0, 0)),
                       beside = *g.IndexOf(start + Vec3(0, 0.5, 0));
    EXPECT_EQ(map->State(near), VoxelState::kFree);
    EXPECT_FALSE(map->RayConfirmedFree(near));
    // A ray along +x crosses `near` (the voxel beside it stays assumed only); hit, then missed
    // back to free, a voxel is free but not confirmed either (a surface grazing rays carve).
    const Vec3 hit = start + Vec3(2.0, 0, 0);
    map->Integrate(start, std::span<const Vec3>(&hit, 1), {}, nullptr);
    EXPECT_TRUE(map->RayConfirmedFree(near));
    EXPECT_FALSE(map->RayConfirmedFree(beside));
    const std::int64_t surface = *g.IndexOf(hit);
    const Vec3 beyond = hit + Vec3(1.0, 0, 0);
    map->Integrate(start, std::span<const Vec3>(&beyond, 1), {}, nullptr);
    map->Integrate(start, std::span<const Vec3>(&beyond, 1), {}, nullptr);
    map->Integrate(start, std::span<const Vec3>(&beyond, 1), {}, nullptr);
    ASSERT_EQ(map->State(surface), VoxelState::kFree);
    EXPECT_FALSE(map->RayConfirmedFree(surface));
    map->Integrate(start, std::span<const Vec3>(&beyond, 1), {}, nullptr);
    EXPECT_TRUE(map->RayConfirmedFree(surface));
  }
}

TEST(OccupancyMap, ClampsAndFollowsTheSensorModel) {
  auto map = Map();
  const Vec3 o(0.05, 0.05, 1.05), hit(2.05, 0.05, 1.05);
  for (int k = 0; k < 20; ++k) map->Integrate(o, std::span<const Vec3>(&hit, 1), {}, nullptr);
  const auto i_hit = *map->geometry().IndexOf(hit),
             i_free = *map->geometry().IndexOf(Vec3(1.05, 0.05, 1.05));
  EXPECT_NEAR(map->LogOdds(i_hit), std::log(0.971 / 0.029), 1e-5);
  EXPECT_NEAR(map->LogOdds(i_free), std::log(0.1192 / 0.8808), 1e-5);
}

TEST(OccupancyMap, BackendsAgreeAlongAFlightThroughPillars) {
  const World w(io::LoadWorldSpec("pillars"));
  const auto frames = PillarsFlight(w);
  auto native = Map(MapBackend::kNative, w.bounds());
  auto octo = Map(MapBackend::kOctomap, w.bounds());
  for (const DepthFrame& f : frames) {
    native->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
    octo->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
  }
  std::int64_t same = 0, known = 0;
  const std::int64_t n = native->geometry().size();
  for (std::int64_t i = 0; i < n; ++i) {
    const VoxelState a = native->State(i);
    same += a == octo->State(i) ? 1 : 0;
    known += a != VoxelState::kUnknown ? 1 : 0;
  }
  EXPECT_GT(known, 50000);
  EXPECT_GE(static_cast<double>(same) / static_cast<double>(n), 0.999);
  EXPECT_NEAR(ExploredFraction(*native), ExploredFraction(*octo), 1e-3);
  EXPECT_NEAR(EntropyBitsPerCell(*native), EntropyBitsPerCell(*octo), 1e-3);
}

TEST(OccupancyMap, ParallelRayWalksGiveTheSameUpdateInTheSameOrder) {
  const World w(io::LoadWorldSpec("pillars"));
  const auto frames = PillarsFlight(w);
  MapParams one, three;
  one.threads = 1;
  three.threads = 3;
  auto a = MakeOccupancyMap(one, w.bounds());
  auto b = MakeOccupancyMap(three, w.bounds());
  for (const DepthFrame& f : frames) {
    ScanUpdate ua, ub;
    a->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &ua);
    b->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &ub);
    ASSERT_EQ(ua.changed, ub.changed);  // the order frontier and ESDF updates see
    ASSERT_EQ(ua.updated_voxels, ub.updated_voxels);
    ASSERT_EQ(ua.newly_known, ub.newly_known);
    ASSERT_EQ(ua.touched_min, ub.touched_min);
    ASSERT_EQ(ua.touched_max, ub.touched_max);
  }
  std::int64_t known = 0;
  for (std::int64_t i = 0; i < a->geometry().size(); ++i) {
    const float la = a->LogOdds(i), lb = b->LogOdds(i);
    ASSERT_TRUE((la != la && lb != lb) || la == lb) << i;
    known += la == la ? 1 : 0;
  }
  EXPECT_GT(known, 50000);
  three.threads = 0;
  EXPECT_THROW(three.Validate(), ParameterError);
}

// The native walk (rays two at a time, in blocks over walkers) against its definition: each
// frame's end points merged by voxel in order of first occurrence, hits first, and each merged
// ray from the camera to its voxel's centre walked alone by TraverseRay; a frame's misses are
// the voxels those walks cross inside the grid, not hit in the frame, in order of first visit.
TEST(OccupancyMap, TheFramesMissesAreThoseOfEveryRayWalkedAloneInOrder) {
  const World w(io::LoadWorldSpec("pillars"));
  const auto frames = PillarsFlight(w);
  for (int threads : {1, 2}) {
    MapParams params;
    params.threads = threads;
    auto map = MakeOccupancyMap(params, w.bounds());
    const GridGeometry& g = map->geometry();
    for (size_t k = 0; k < frames.size(); k += 7) {
      const DepthFrame& f = frames[k];
      map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
      VoxelUpdate update;
      map->LastFrameUpdate(&update);
      std::set<std::array<int, 3>> ends;
      std::vector<Vec3> rays;
      std::set<std::int64_t> hit;
      for (const auto* list : {&f.hits_W, &f.free_ends_W}) {
        for (const Vec3& p : *list) {
          const Index3 key = g.KeyOf(p);
          if (!ends.insert({key.x(), key.y(), key.z()}).second) continue;
          rays.push_back((key.cast<double>().array() + 0.5) * g.resolution_m());
          if (list == &f.hits_W && g.InGrid(key - g.key_lo()))
            hit.insert(g.Linear(key - g.key_lo()));
        }
      }
      std::vector<std::int64_t> expected;
      std::set<std::int64_t> seen = hit;
      for (const Vec3& end : rays) {
        TraverseRay(f.origin_W, end, g.resolution_m(), [&](const Index3& key) {
          const Index3 c = key - g.key_lo();
          if (g.InGrid(c) && seen.insert(g.Linear(c)).second) expected.push_back(g.Linear(c));
        });
      }
      ASSERT_GT(expected.size(), 1000u) << k;
      ASSERT_EQ(update.miss, expected) << "threads " << threads << ", frame " << k;
      ASSERT_EQ(std::set<std::int64_t>(update.hit.begin(), update.hit.end()), hit);
    }
  }
}

// A teammate's map takes in a frame from its voxel update alone: the same log-odds at every
// voxel, and the same changes reported, as walking the frame's rays (both backends).
TEST(OccupancyMap, AFramesVoxelUpdateAppliedElsewhereGivesTheSameMap) {
  const World w(io::LoadWorldSpec("pillars"));
  const auto frames = PillarsFlight(w);
  for (MapBackend backend : {MapBackend::kNative, MapBackend::kOctomap}) {
    auto walked = Map(backend, w.bounds());
    auto applied = Map(backend, w.bounds());
    for (size_t k = 0; k < frames.size(); k += backend == MapBackend::kNative ? 1 : 10) {
      const DepthFrame& f = frames[k];
      ScanUpdate uw, ua;
      walked->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &uw);
      VoxelUpdate v;
      walked->LastFrameUpdate(&v);
      ASSERT_FALSE(v.empty());
      applied->Apply(v, &ua);
      std::vector<std::int64_t> cw = uw.changed, ca = ua.changed;
      std::sort(cw.begin(), cw.end());
      std::sort(ca.begin(), ca.end());
      ASSERT_EQ(cw, ca) << k;
      ASSERT_EQ(uw.updated_voxels, ua.updated_voxels) << k;
      ASSERT_EQ(uw.newly_known, ua.newly_known) << k;
      // The box of what changed lies inside the box reported.
      ASSERT_TRUE((ua.touched_min.array() >= uw.touched_min.array()).all()) << k;
      ASSERT_TRUE((ua.touched_max.array() <= uw.touched_max.array()).all()) << k;
    }
    std::int64_t known = 0;
    for (std::int64_t i = 0; i < walked->geometry().size(); ++i) {
      const float a = walked->LogOdds(i), b = applied->LogOdds(i);
      ASSERT_TRUE((a != a && b != b) || a == b) << i;
      known += a == a ? 1 : 0;
    }
    EXPECT_GT(known, 20000) << walked->backend_name();
  }
}

TEST(MapMetrics, ExploredFractionAndEntropy) {
  auto map = Map();
  EXPECT_EQ(ExploredFraction(*map), 0.0);
  EXPECT_DOUBLE_EQ(EntropyBitsPerCell(*map), 1.0);
  const std::int64_t n = map->geometry().size();
  for (std::int64_t i = 0; i < n / 2; ++i) map->SetLogOdds(i, 0.0f);  // p = 0.5: 1 bit, known
  EXPECT_NEAR(ExploredFraction(*map), 0.5, 1.0 / n);
  EXPECT_NEAR(EntropyBitsPerCell(*map), 1.0, 1e-9);
  const float l = static_cast<float>(std::log(0.9 / 0.1));
  for (std::int64_t i = 0; i < n; ++i) map->SetLogOdds(i, l);
  const double h = -(0.9 * std::log2(0.9) + 0.1 * std::log2(0.1));
  EXPECT_NEAR(EntropyBitsPerCell(*map), h, 1e-6);
  EXPECT_DOUBLE_EQ(ExploredFraction(*map), 1.0);
}

// ---------------------------------------------------------------------------------------------
TEST(Frontiers, HandBuiltMap) {
  auto map = Map(MapBackend::kNative, Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)});  // 10 x 10 x 10
  const GridGeometry& g = map->geometry();
  const float free_l = -1.0f, occ_l = 2.0f;
  // A free slab z = 0..4; above it unknown.
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x) map->SetLogOdds(g.Linear(Index3(x, y, z)), free_l);
  FrontierSet f(g);
  f.Recompute(*map);
  EXPECT_EQ(f.size(), 100u);  // the top layer of the slab
  EXPECT_TRUE(f.Contains(g.Linear(Index3(3, 3, 4))));
  EXPECT_FALSE(f.Contains(g.Linear(Index3(3, 3, 3))));
  // Cover one column's unknown neighbour with an obstacle: that voxel stops being a frontier.
  map->SetLogOdds(g.Linear(Index3(3, 3, 5)), occ_l);
  const std::int64_t changed = g.Linear(Index3(3, 3, 5));
  f.Update(*map, std::span<const std::int64_t>(&changed, 1));
  EXPECT_FALSE(f.Contains(g.Linear(Index3(3, 3, 4))));
  EXPECT_EQ(f.size(), 99u);
  // The grid's edges are not unknown: a fully free map has no frontier.
  for (std::int64_t i = 0; i < g.size(); ++i) map->SetLogOdds(i, free_l);
  f.Recompute(*map);
  EXPECT_EQ(f.size(), 0u);
}

TEST(Frontiers, IncrementalEqualsRecomputationAfterEveryFrame) {
  const World w(io::LoadWorldSpec("pillars"));
  const auto frames = PillarsFlight(w);
  auto map = Map(MapBackend::kNative, w.bounds());
  FrontierSet inc(map->geometry()), full(map->geometry());
  for (size_t k = 0; k < frames.size(); k += 1) {
    ScanUpdate u;
    map->Integrate(frames[k].origin_W, frames[k].hits_W, frames[k].free_ends_W, &u);
    inc.Update(*map, u.changed);
    if (k % 10 != 9 && k > 3) continue;  // a full recomputation is slow: check every 10th frame
    full.Recompute(*map);
    ASSERT_EQ(inc.size(), full.size()) << "frame " << k;
    for (std::int64_t i : full.voxels()) ASSERT_TRUE(inc.Contains(i)) << "frame " << k;
  }
  EXPECT_GT(inc.size(), 1000u);
}

// ---------------------------------------------------------------------------------------------
double BruteDistance(const OccupancyMap& map, std::int64_t i, double cap, bool unknown_occ) {
  const GridGeometry& g = map.geometry();
  const Vec3 p = g.Center(i);
  double best = cap;
  for (std::int64_t j = 0; j < g.size(); ++j) {
    const VoxelState s = map.State(j);
    if (s == VoxelState::kOccupied || (unknown_occ && s == VoxelState::kUnknown)) {
      best = std::min(best, (g.Center(j) - p).norm());
    }
  }
  return best;
}

// Hand-built maps in a 4 m cube, free but for what each case leaves unknown or occupied.
class ExplorableMaps : public ::testing::Test {
 protected:
  static constexpr float kFree = -1.0f, kOccupied = 2.0f, kUnknown = NAN;
  static constexpr double kBody_m = 0.25;
  ExplorableMaps() : map_(Map(MapBackend::kNative, Aabb{Vec3(0, 0, 0), Vec3(4, 4, 4)})) {
    for (std::int64_t i = 0; i < g().size(); ++i) map_->SetLogOdds(i, kFree);
  }
  const GridGeometry& g() const { return map_->geometry(); }
  // Every voxel with coordinates in [lo, hi] (inclusive) to log-odds l.
  void Fill(const Index3& lo, const Index3& hi, float l) {
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) map_->SetLogOdds(g().Linear(Index3(x, y, z)), l);
  }
  struct Answer {
    bool any;
    double volume_m3;
  };
  Answer Ask() {
    FrontierSet f(g());
    f.Recompute(*map_);
    Esdf esdf(g(), EsdfParams{});
    esdf.Recompute(*map_);
    const ExplorableSpace space(*map_, esdf, ExplorableParams{kBody_m, clearance_m_});
    return {space.AnyExplorable(f.voxels()), space.UnexploredVolumeM3(f.voxels())};
  }
  void ExpectNothingToExplore() {
    const Answer a = Ask();
    EXPECT_FALSE(a.any);
    EXPECT_EQ(a.volume_m3, 0.0);
  }
  std::unique_ptr<OccupancyMap> map_;
  double clearance_m_{kBody_m};
};

TEST_F(ExplorableMaps, AnyExplorableAnswersAsAFreshSpaceWhateverWasAskedBefore) {
  // Unknown boxes of many sizes, some behind occupied ones: the frontier's parts (runs of its
  // voxels, as clusters are) asked one after another of one space, forwards and backwards, get
  // the answers a fresh space gives each alone (the space remembers what it flooded).
  RandomStream rng(3, "test");
  for (int k = 0; k < 40; ++k) {
    const Index3 lo(rng.UniformInt(0, 35), rng.UniformInt(0, 35), rng.UniformInt(0, 35));
    const Index3 size(rng.UniformInt(1, 9), rng.UniformInt(1, 9), rng.UniformInt(1, 9));
    Fill(lo, (lo + size).cwiseMin(Index3::Constant(39)), k % 4 == 0 ? kOccupied : kUnknown);
  }
  FrontierSet f(g());
  f.Recompute(*map_);
  Esdf esdf(g(), EsdfParams{});
  esdf.Recompute(*map_);
  const ExplorableParams params{kBody_m, clearance_m_};
  std::vector<std::int64_t> voxels(f.voxels().begin(), f.voxels().end());
  std::sort(voxels.begin(), voxels.end());
  constexpr size_t kPart = 9;
  std::vector<std::span<const std::int64_t>> parts;
  for (size_t b = 0; b < voxels.size(); b += kPart) {
    parts.emplace_back(voxels.data() + b, std::min(kPart, voxels.size() - b));
  }
  std::vector<bool> alone;
  for (const auto& part : parts) {
    alone.push_back(ExplorableSpace(*map_, esdf, params).AnyExplorable(part));
  }
  const ExplorableSpace forwards(*map_, esdf, params), backwards(*map_, esdf, params);
  for (size_t k = 0; k < parts.size(); ++k) {
    ASSERT_EQ(forwards.AnyExplorable(parts[k]), alone[k]) << k;
  }
  for (size_t k = parts.size(); k-- > 0;) {
    ASSERT_EQ(backwards.AnyExplorable(parts[k]), alone[k]) << k;
  }
  const auto yes = std::count(alone.begin(), alone.end(), true);
  EXPECT_GT(yes, 20);
  EXPECT_GT(static_cast<long>(alone.size()) - yes, 20);
}

TEST_F(ExplorableMaps, AnUnknownCubeInFreeSpaceIsExploredWhole) {
  Fill(Index3(15, 15, 15), Index3(24, 24, 24), kUnknown);  // 1 m on a side, 1.5 m from the faces
  const Answer a = Ask();
  EXPECT_TRUE(a.any);
  EXPECT_NEAR(a.volume_m3, 1.0, 1e-9);  // every voxel of it lies within the body of a place
}

TEST_F(ExplorableMaps, ALoneUnseenVoxelIsNothingToExplore) {
  // A place (the body fits round it), but it holds 1e-3 m^3 of unknown space, not a body's.
  map_->SetLogOdds(g().Linear(Index3(20, 20, 20)), kUnknown);
  ExpectNothingToExplore();
  // Five voxels of a row: still less than the body's 0.065 m^3; a 5 x 5 x 3 block is more.
  Fill(Index3(18, 20, 20), Index3(22, 20, 20), kUnknown);
  EXPECT_FALSE(Ask().any);
  Fill(Index3(18, 18, 19), Index3(22, 22, 21), kUnknown);
  EXPECT_NEAR(Ask().volume_m3, 0.075, 1e-9);
}

TEST_F(ExplorableMaps, SliversAgainstAWallAreNot) {
  // A wall at x = 2 with 0.2 m of unknown space along it on one side: too thin for the body.
  Fill(Index3(20, 0, 0), Index3(20, 39, 39), kOccupied);
  Fill(Index3(18, 0, 0), Index3(19, 39, 39), kUnknown);
  ExpectNothingToExplore();
  // 0.5 m of it: places 0.3 m from the wall (centres 0.25 m from every occupied centre).
  Fill(Index3(15, 0, 0), Index3(19, 39, 39), kUnknown);
  EXPECT_TRUE(Ask().any);
}

TEST_F(ExplorableMaps, AnObstacleInteriorSeenThroughAGapIsNot) {
  // A 1 m crate: occupied faces, unknown inside (0.8 m: room for the body at its centre), and
  // one face voxel missing, so that the free voxel outside it is a frontier voxel.
  Fill(Index3(15, 15, 15), Index3(24, 24, 24), kOccupied);
  Fill(Index3(16, 16, 16), Index3(23, 23, 23), kUnknown);
  map_->SetLogOdds(g().Linear(Index3(15, 20, 20)), kUnknown);
  ExpectNothingToExplore();
  // The whole face open: the interior is a room the body could enter.
  Fill(Index3(15, 16, 16), Index3(15, 23, 23), kUnknown);
  EXPECT_TRUE(Ask().any);
}

TEST_F(ExplorableMaps, AHollowPillarIsAPocketUntilADoorOpensIt) {
  // A 0.8 m square pillar floor to ceiling: occupied faces, unknown inside (0.6 m: room for the
  // body at its centre), and a ray through a missing face voxel that carved free voxels across
  // the inside, where the body fits: frontier voxels inside it. The inside is a pocket: bounded,
  // known faces round it but for the floor and ceiling, and no way in for the body.
  Fill(Index3(15, 15, 0), Index3(22, 22, 39), kOccupied);
  Fill(Index3(16, 16, 0), Index3(21, 21, 39), kUnknown);
  Fill(Index3(15, 18, 20), Index3(21, 18, 20), kFree);
  const Answer pocket = Ask();
  EXPECT_EQ(pocket.volume_m3, 0.0);
  EXPECT_TRUE(pocket.any);  // the cheap test does not tell pockets apart
  // A 0.6 m door in a face: the body gets in from outside, and the inside is explorable.
  Fill(Index3(15, 16, 17), Index3(15, 21, 22), kFree);
  const Answer a = Ask();
  EXPECT_TRUE(a.any);
  EXPECT_GT(a.volume_m3, 0.5);  // most of the 1.44 m^3 inside (places keep 0.25 m off the faces)
  EXPECT_LT(a.volume_m3, 1.44);
}

TEST_F(ExplorableMaps, OnlySpaceWithThePlannersClearanceCounts) {
  // The hollow pillar with its door (above): 0.6 m inside, so a centre keeps at most 0.3 m
  // from the occupied faces' centres. The body (0.25 m) fits; a planner keeping 0.4 m does not.
  Fill(Index3(15, 15, 0), Index3(22, 22, 39), kOccupied);
  Fill(Index3(16, 16, 0), Index3(21, 21, 39), kUnknown);
  Fill(Index3(15, 16, 17), Index3(15, 21, 22), kFree);
  EXPECT_TRUE(Ask().any);
  clearance_m_ = 0.3;  // exactly the most there is
  EXPECT_TRUE(Ask().any);
  clearance_m_ = 0.4;
  ExpectNothingToExplore();
  // A 1 m wide inside (8 voxels between the faces' centres 0.9 m apart): 0.4 m fits at its
  // middle two rows of voxel centres, 0.4 and 0.5 m from the faces.
  Fill(Index3(15, 15, 0), Index3(24, 24, 39), kOccupied);
  Fill(Index3(16, 16, 0), Index3(23, 23, 39), kUnknown);
  Fill(Index3(15, 16, 10), Index3(15, 23, 29), kFree);
  EXPECT_TRUE(Ask().any);
  clearance_m_ = 0.45;
  ExpectNothingToExplore();
}

TEST_F(ExplorableMaps, TheBoundsAreWalls) {
  // Unknown space along an edge of the bounds, 0.2 m deep: its voxel centres lie 0.05 and
  // 0.15 m from the faces, too near for the body.
  Fill(Index3(0, 0, 0), Index3(1, 1, 39), kUnknown);
  EXPECT_FALSE(Ask().any);
  Fill(Index3(0, 0, 0), Index3(5, 5, 39), kUnknown);  // 0.6 m: centres 0.35 m in fit
  EXPECT_TRUE(Ask().any);
}

TEST(Esdf, MatchesBruteForceAndIncrementalMatchesFull) {
  const Aabb box{Vec3(0, 0, 0), Vec3(3, 3, 1)};
  auto map = Map(MapBackend::kNative, box);
  const GridGeometry& g = map->geometry();
  RandomStream rng(4, "esdf");
  EsdfParams params;
  params.max_distance_m = 0.8;
  Esdf inc(g, params);
  for (int round = 0; round < 3; ++round) {
    ScanUpdate u;
    for (int k = 0; k < 15; ++k) {
      const std::int64_t i = rng.UniformInt(0, static_cast<int>(g.size() - 1));
      map->SetLogOdds(i, rng.Bernoulli(0.5) ? 2.0f : -1.0f);
      u.changed.push_back(i);
    }
    inc.Update(*map, u);
  }
  Esdf full(g, params);
  full.Recompute(*map);
  for (std::int64_t i = 0; i < g.size(); i += 7) {
    const double expected = BruteDistance(*map, i, params.max_distance_m, false);
    ASSERT_NEAR(full.Distance(i), expected, 1e-5) << i;
    ASSERT_NEAR(inc.Distance(i), expected, 1e-5) << i;
  }
  // Unknown counted as occupied: an all-unknown map is at distance 0 everywhere.
  params.unknown_is_occupied = true;
  auto empty = Map(MapBackend::kNative, box);
  Esdf u(g, params);
  u.Recompute(*empty);
  EXPECT_EQ(u.Distance(0), 0.0f);
}

TEST(Esdf, ADistanceIsTheFloatOfItsWholeSquaredVoxelDistance) {
  // Each voxel holds its squared distance in voxels: the distance read is exactly
  // min(cap, sqrt(sq) * res) in float, sq the brute-force squared voxel distance.
  const Aabb box{Vec3(0, 0, 0), Vec3(3, 3, 1)};
  auto map = Map(MapBackend::kNative, box);
  const GridGeometry& g = map->geometry();
  RandomStream rng(9, "esdf codes");
  std::vector<Index3> obstacles;
  for (int k = 0; k < 12; ++k) {
    const std::int64_t i = rng.UniformInt(0, static_cast<int>(g.size() - 1));
    map->SetLogOdds(i, 2.0f);
    obstacles.push_back(g.Coord(i));
  }
  EsdfParams params;
  params.max_distance_m = 0.7;
  Esdf field(g, params);
  field.Recompute(*map);
  const float res = static_cast<float>(g.resolution_m()), cap = 0.7f;
  for (std::int64_t i = 0; i < g.size(); ++i) {
    int sq = 1 << 30;
    for (const Index3& o : obstacles) sq = std::min(sq, (o - g.Coord(i)).squaredNorm());
    const float expected = std::min(cap, std::sqrt(static_cast<float>(sq)) * res);
    ASSERT_EQ(field.Distance(i), expected) << i;
  }
  // 25.5 m is 255 voxels of 0.1 m: the most 16 bits of squared distance hold.
  params.max_distance_m = 20.0;
  EXPECT_NO_THROW((Esdf{g, params}));
  const GridGeometry fine(box, 0.05);
  EXPECT_THROW((Esdf{fine, params}), ParameterError);
}

TEST(Esdf, UpdatesFarApartAreRecomputedApartAndGiveTheWholeField) {
  // Two corners of a 12 m room change between flushes (two UAVs' frames): each is recomputed in
  // its own box, not the box round both, and the field is the full recomputation's, exactly.
  const Aabb box{Vec3(0, 0, 0), Vec3(12, 12, 1)};
  auto map = Map(MapBackend::kNative, box);
  const GridGeometry& g = map->geometry();
  EsdfParams params;
  params.max_distance_m = 0.5;
  Esdf inc(g, params);
  ScanUpdate near_origin, far_corner;
  for (const Vec3& p : {Vec3(1.0, 1.0, 0.5), Vec3(1.2, 1.0, 0.5)}) {
    const std::int64_t i = *g.IndexOf(p);
    map->SetLogOdds(i, 2.0f);
    near_origin.changed.push_back(i);
  }
  for (const Vec3& p : {Vec3(11.0, 11.0, 0.5), Vec3(11.0, 10.6, 0.5)}) {
    const std::int64_t i = *g.IndexOf(p);
    map->SetLogOdds(i, 2.0f);
    far_corner.changed.push_back(i);
  }
  inc.MarkDirty(*map, near_origin);
  inc.MarkDirty(*map, far_corner);
  ASSERT_TRUE(inc.dirty());
  // Each box: its flipped voxels' box grown by 5 voxels (0.5 m) on every side, clipped to the
  // 10 voxels of height: 13 x 11 x 10 and 11 x 15 x 10; the box round both would be 120 x 120 x 10.
  EXPECT_EQ(inc.Flush(*map), 13 * 11 * 10 + 11 * 15 * 10);
  EXPECT_FALSE(inc.dirty());
  Esdf full(g, params);
  full.Recompute(*map);
  for (std::int64_t i = 0; i < g.size(); ++i) ASSERT_EQ(inc.Distance(i), full.Distance(i)) << i;
  EXPECT_NEAR(inc.DistanceAt(Vec3(1.05, 1.45, 0.55)), 0.4, 1e-6);  // 4 voxels from (1.05, 1.05)
}

TEST(OccupiedReach, ReachesTheVoxelsWithinTheRadiusOfOnesAdded) {
  const Aabb box{Vec3(0, 0, 0), Vec3(2, 2, 1)};
  const GridGeometry g(box, 0.1);
  OccupiedReach reach(g, 0.25);
  const std::vector<Index3> ball = BallOffsets(0.1, 0.25);
  EXPECT_EQ(ball.size(), 81u);  // the offsets of squared length at most 6 (2.5 voxels)
  const std::int64_t a = *g.IndexOf(Vec3(1.05, 1.05, 0.55));
  const std::int64_t b = *g.IndexOf(Vec3(0.05, 0.05, 0.05));  // a corner: its ball is clipped
  reach.Add(a);
  reach.Add(b);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const double da = (g.Center(i) - g.Center(a)).norm(), db = (g.Center(i) - g.Center(b)).norm();
    ASSERT_EQ(reach.Reached(i), da <= 0.25 + 1e-9 || db <= 0.25 + 1e-9) << i;
  }
  EXPECT_THROW(OccupiedReach(g, 0.0), ParameterError);
}

TEST(Esdf, InterpolatesWithAGradientPointingAway) {
  const Aabb box{Vec3(0, 0, 0), Vec3(3, 3, 1)};
  auto map = Map(MapBackend::kNative, box);
  const GridGeometry& g = map->geometry();
  for (std::int64_t i = 0; i < g.size(); ++i) map->SetLogOdds(i, -1.0f);
  map->SetLogOdds(*g.IndexOf(Vec3(1.55, 1.55, 0.55)), 2.0f);
  Esdf e(g, EsdfParams{});
  e.Recompute(*map);
  Vec3 grad;
  EXPECT_NEAR(e.Interpolate(Vec3(2.05, 1.55, 0.55), &grad), 0.5, 1e-5);  // at a voxel centre
  // Between centres the gradient is the derivative of the interpolant and points away.
  const Vec3 p(2.02, 1.58, 0.57);
  const double d = e.Interpolate(p, &grad);
  for (int k = 0; k < 3; ++k) {
    Vec3 h = Vec3::Zero();
    h[k] = 1e-6;
    EXPECT_NEAR(grad[k], (e.Interpolate(p + h, nullptr) - e.Interpolate(p - h, nullptr)) / 2e-6,
                1e-4);
  }
  EXPECT_GT(d, 0.4);
  EXPECT_GT(grad.x(), 0.5);
  EXPECT_LT(std::abs(grad.y()), 0.5 * grad.x());
}

// ---------------------------------------------------------------------------------------------
TEST(MapIo, BtRoundTripsThroughLiboctomap) {
  const World w(io::LoadWorldSpec("pillars"));
  const auto frames = PillarsFlight(w);
  for (MapBackend b : {MapBackend::kNative, MapBackend::kOctomap}) {
    auto map = Map(b, w.bounds());
    for (size_t k = 0; k < 10; ++k)
      map->Integrate(frames[k].origin_W, frames[k].hits_W, frames[k].free_ends_W, nullptr);
    const std::string path = ::testing::TempDir() + "/map_" + map->backend_name() + ".bt";
    io::WriteBt(*map, path);
    const auto tree = io::ReadBt(path);
    std::int64_t checked = 0;
    map->ForEachKnown([&](std::int64_t i, float l) {
      const Vec3 c = map->geometry().Center(i);
      const octomap::OcTreeNode* n = tree->search(c.x(), c.y(), c.z());
      ASSERT_NE(n, nullptr);
      ASSERT_EQ(tree->isNodeOccupied(n), l >= 0.0f);
      ++checked;
    });
    EXPECT_GT(checked, 10000);
  }
}

}  // namespace
}  // namespace eaae
