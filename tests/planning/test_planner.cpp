#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "eaae/core/random.hpp"
#include "eaae/planning/keep_out_checker.hpp"
#include "eaae/planning/kinodynamic_planner.hpp"
#include "known_map.hpp"

namespace eaae {
namespace {

using testing::KnownMap;

// Expansions, not wall time, bound the search here, so results do not depend on machine speed
// (or on a sanitizer build).
PlannerParams TestParams() {
  PlannerParams p;
  p.timeout_ms = 60000.0;
  return p;
}

void ExpectGoodTrajectory(const KinodynamicPlanner& planner, const CollisionChecker& map,
                          const Trajectory& t, const FlatState& start, const Vec3& goal,
                          double goal_yaw) {
  ASSERT_FALSE(t.empty());
  const FlatState s0 = t.Sample(t.StartTime());
  EXPECT_NEAR((s0.p_W - start.p_W).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s0.v_W - start.v_W).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s0.a_W - start.a_W).norm(), 0.0, 1e-6);
  const FlatState s1 = t.Sample(t.EndTime());
  EXPECT_NEAR((s1.p_W - goal).norm(), 0.0, 1e-6);
  EXPECT_NEAR(s1.v_W.norm() + s1.a_W.norm(), 0.0, 1e-6);
  EXPECT_NEAR(WrapAngle(s1.yaw_rad - goal_yaw), 0.0, 1e-6);
  const PlannerParams& P = planner.params();
  for (double x = t.StartTime(); x <= t.EndTime(); x += 0.001) {  // 1 kHz
    const FlatState f = t.Sample(x);
    ASSERT_LE(f.v_W.norm(), P.max_speed_mps * 1.001) << x;
    ASSERT_LE(f.a_W.norm(), P.max_acc_mps2 * 1.001) << x;
    ASSERT_TRUE(map.IsFree(f.p_W)) << "collision at t = " << x << " p = " << f.p_W.transpose();
  }
}

// A 4 x 3 x 2 m map, free but for voxels drawn occupied and unknown with these shares.
std::unique_ptr<OccupancyMap> ScatteredMap(double occupied_share, double unknown_share,
                                           RandomStream* rng) {
  auto map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(0, 0, 0), Vec3(4, 3, 2)});
  for (std::int64_t i = 0; i < map->geometry().size(); ++i) {
    const double u = rng->Uniform(0.0, 1.0);
    map->SetLogOdds(i, u < occupied_share ? 3.5f
                       : u < occupied_share + unknown_share
                           ? std::numeric_limits<float>::quiet_NaN()
                           : -2.0f);
  }
  return map;
}

TEST(MapCollisionChecker, RejectsAnUnknownVoxelTheProbesMiss) {
  // One unknown voxel touching the known-free sphere (radius 0.25 m) at a place none of the 14
  // probes falls in: a thin unseen obstacle beside the body.
  const Vec3 p(2.05, 0.05, 1.55);
  const KnownMap m({}, {Aabb{Vec3(2.21, 0.11, 1.51), Vec3(2.29, 0.19, 1.59)}});
  EXPECT_TRUE(m.checker->IsLikelyFree(p));
  EXPECT_FALSE(m.checker->IsFree(p));
  // Moved 0.1 m away from it, the sphere no longer touches it.
  EXPECT_TRUE(m.checker->IsFree(p - Vec3(0.1, 0.1, 0.0)));
  // IsLikelyFree is a necessary condition of IsFree.
  const KnownMap clutter({Aabb{Vec3(4, -1, 0), Vec3(4.3, 1, 3)}},
                         {Aabb{Vec3(5, -1, 0), Vec3(5.2, 1, 3)}});
  for (double x = 3.0; x <= 6.0; x += 0.037) {
    const Vec3 q(x, 0.3, 1.5);
    if (clutter.checker->IsFree(q)) {
      EXPECT_TRUE(clutter.checker->IsLikelyFree(q)) << x;
    }
  }
}

TEST(MapCollisionChecker, ListsTheVoxelsNotKnownFreeNearAPoint) {
  // An occupied and an unknown box, and the map's edge (x = -2) within reach: the list equals
  // every voxel centre within the radius that is occupied, unknown or outside the grid.
  const KnownMap m({Aabb{Vec3(-1.4, -0.2, 0.8), Vec3(-1.0, 0.2, 1.2)}},
                   {Aabb{Vec3(-1.8, 0.3, 1.0), Vec3(-1.5, 0.6, 1.4)}});
  const GridGeometry& g = m.map->geometry();
  const double radius = 0.65;
  for (const Vec3& p : {Vec3(-1.62, 0.03, 1.07), Vec3(-1.2, 0.0, 1.0), Vec3(4.0, 0.0, 1.5)}) {
    std::vector<Vec3> listed;
    m.checker->NotKnownFreeNear(p, radius, &listed);
    std::vector<Vec3> expected;
    const Index3 c = g.CoordOf(p);
    for (int z = c.z() - 8; z <= c.z() + 8; ++z) {
      for (int y = c.y() - 8; y <= c.y() + 8; ++y) {
        for (int x = c.x() - 8; x <= c.x() + 8; ++x) {
          const Index3 k(x, y, z);
          if ((g.Center(k) - p).norm() > radius) continue;
          if (!g.InGrid(k) || m.map->State(g.Linear(k)) != VoxelState::kFree) {
            expected.push_back(g.Center(k));
          }
        }
      }
    }
    ASSERT_EQ(listed.size(), expected.size()) << p.transpose();
    for (size_t i = 0; i < listed.size(); ++i) {
      EXPECT_NEAR((listed[i] - expected[i]).norm(), 0.0, 1e-12) << i;
    }
  }
  // The first point has all three within reach; the last, in the open, none.
  std::vector<Vec3> first, open;
  m.checker->NotKnownFreeNear(Vec3(-1.62, 0.03, 1.07), radius, &first);
  int occupied = 0, unknown = 0, outside = 0;
  for (const Vec3& v : first) {
    const auto i = g.IndexOf(v);
    outside += i ? 0 : 1;
    occupied += i && m.map->State(*i) == VoxelState::kOccupied ? 1 : 0;
    unknown += i && m.map->State(*i) == VoxelState::kUnknown ? 1 : 0;
  }
  EXPECT_GT(occupied, 0);
  EXPECT_GT(unknown, 0);
  EXPECT_GT(outside, 0);
  m.checker->NotKnownFreeNear(Vec3(4.0, 0.0, 1.5), radius, &open);
  EXPECT_TRUE(open.empty());
  EXPECT_DOUBLE_EQ(m.checker->voxel_m(), 0.1);
  EXPECT_DOUBLE_EQ(m.checker->required_clearance_m(), 0.25);
}

TEST(MapCollisionChecker, MapClearanceAnswersAsACurrentEsdf) {
  // Scattered occupied and unknown voxels in free space; the checker reading the map must agree
  // with the one reading a recomputed ESDF at every point, for both obstacle rules, a cap under
  // the clearance, and near the grid's faces.
  RandomStream rng(7, "test");
  const auto map = ScatteredMap(0.004, 0.002, &rng);
  const GridGeometry& g = map->geometry();
  int decisive = 0, checked = 0;
  for (const bool unknown_is_occupied : {false, true}) {
    for (const double cap : {1.0, 0.3, 0.45}) {
      EsdfParams ep;
      ep.unknown_is_occupied = unknown_is_occupied;
      ep.max_distance_m = cap;
      Esdf esdf(g, ep);
      esdf.Recompute(*map);
      for (const double margin : {0.0, 0.2}) {
        const MapCollisionChecker by_esdf(*map, esdf, 0.25, margin, ClearanceSource::kEsdf);
        const MapCollisionChecker by_map(*map, esdf, 0.25, margin, ClearanceSource::kMap);
        for (int k = 0; k < 4000; ++k) {
          const Vec3 p(rng.Uniform(-0.1, 4.1), rng.Uniform(-0.1, 3.1), rng.Uniform(-0.1, 2.1));
          ASSERT_EQ(by_esdf.IsLikelyFree(p), by_map.IsLikelyFree(p)) << p.transpose();
          ASSERT_EQ(by_esdf.IsFree(p), by_map.IsFree(p)) << p.transpose();
          ++checked;
          const double d = esdf.DistanceAt(p);
          if (d >= 0.25 + 0.5 * margin && d < 0.25 + margin) ++decisive;
        }
      }
    }
  }
  EXPECT_EQ(checked, 48000);
  EXPECT_GT(decisive, 500);  // points where the clearance, not the known-free sphere, decides
}

TEST(MapCollisionChecker, ASearchSampleIsTheProbesAroundThePoint) {
  // Scattered occupied and unknown voxels, and points up to and past the grid's faces: a
  // sample answers as the rule the header states, read voxel by voxel with StateAt (the centre
  // and 14 points on the known-free sphere free, the clearance met; the share of unknown among
  // six probes two radii out), and as IsLikelyFree, Clearance and UnknownShare do.
  RandomStream rng(11, "test");
  const auto map = ScatteredMap(0.002, 0.01, &rng);
  const GridGeometry& g = map->geometry();
  Esdf esdf(g, EsdfParams{});
  esdf.Recompute(*map);
  constexpr double kRadius = 0.25, kMargin = 0.15, kGrowth = 0.18;
  int likely_free = 0, with_unknown = 0;
  for (const ClearanceSource source : {ClearanceSource::kEsdf, ClearanceSource::kMap}) {
    const MapCollisionChecker checker(*map, esdf, kRadius, kMargin, source, kGrowth);
    const double clearance = kRadius + kMargin, r = kRadius + kGrowth, d = r / std::sqrt(3.0);
    for (int k = 0; k < 20000; ++k) {
      const Vec3 p(rng.Uniform(-0.2, 4.2), rng.Uniform(-0.2, 3.2), rng.Uniform(-0.2, 2.2));
      const auto free_at = [&](const Vec3& q) { return map->StateAt(q) == VoxelState::kFree; };
      bool expected = true;
      for (int a = 0; a < 3; ++a) {
        expected = expected && p[a] >= checker.bounds().min_W[a] + clearance &&
                   p[a] <= checker.bounds().max_W[a] - clearance;
      }
      expected = expected && esdf.DistanceAt(p) >= clearance && free_at(p);
      int unknown = 0;
      for (int a = 0; a < 3; ++a) {
        for (const double s : {r, -r, 2 * kRadius, -2 * kRadius}) {
          Vec3 q = p;
          q[a] += s;
          if (std::abs(s) == r) expected = expected && free_at(q);
          if (std::abs(s) == 2 * kRadius) {
            unknown += map->StateAt(q) == VoxelState::kUnknown ? 1 : 0;
          }
        }
      }
      for (const double x : {d, -d})
        for (const double y : {d, -d})
          for (const double z : {d, -d}) expected = expected && free_at(p + Vec3(x, y, z));
      const SearchSample sample = checker.Sample(p);
      ASSERT_EQ(sample.likely_free, expected) << p.transpose();
      ASSERT_EQ(checker.IsLikelyFree(p), expected) << p.transpose();
      ASSERT_EQ(checker.UnknownShare(p), unknown / 6.0) << p.transpose();
      if (!expected) continue;
      ++likely_free;
      with_unknown += unknown > 0 ? 1 : 0;
      ASSERT_EQ(sample.clearance_m, checker.Clearance(p)) << p.transpose();
      ASSERT_EQ(sample.unknown_share, unknown / 6.0) << p.transpose();
    }
  }
  // Both answers are common among the points.
  EXPECT_GT(likely_free, 3000);
  EXPECT_LT(likely_free, 36000);
  EXPECT_GT(with_unknown, 500);
}

TEST(KinodynamicPlanner, GoesAroundAWallWithinTheLimits) {
  const KnownMap m({Aabb{Vec3(3, -4, 0), Vec3(3.4, 2.5, 3)}});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, -2, 1);
  const Vec3 goal(7, -2, 1.2);
  const PlanResult r = planner.Plan(*m.checker, start, goal, 1.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, goal, 1.0);
  EXPECT_GT(r.trajectory.PathLength(), 7.0 + 2 * 4.0);  // it went round the wall's end at y = 2.5
}

TEST(KinodynamicPlanner, AStopConditionEndsTheSearchAndTheGuardCanBeLeftToIt) {
  const KnownMap m({Aabb{Vec3(3, -4, 0), Vec3(3.4, 2.5, 3)}});
  FlatState start;
  start.p_W = Vec3(0, -2, 1);
  const Vec3 goal(7, -2, 1.2);
  const KinodynamicPlanner planner{TestParams()};
  // Asked every 128 expansions: a condition true from the start stops the search at the first
  // ask, where the way round the wall takes thousands.
  int asked = 0;
  PlanControl stop_now;
  stop_now.stop = [&asked] { return ++asked > 0; };
  const PlanResult stopped =
      planner.Plan(*m.checker, GlobalPlanRequest{start, goal, 1.0, stop_now});
  EXPECT_EQ(stopped.status, PlanStatus::kTimedOut) << ToString(stopped.status);
  EXPECT_EQ(stopped.expansions, 128);
  EXPECT_EQ(asked, 1);
  // A wall-clock guard of a nanosecond times the search out; with the guard left to the
  // caller's condition (never true here) the same search plans the way round.
  PlannerParams hurried = TestParams();
  hurried.timeout_ms = 1e-6;
  const KinodynamicPlanner quick{hurried};
  EXPECT_EQ(quick.Plan(*m.checker, start, goal, 1.0).status, PlanStatus::kTimedOut);
  PlanControl no_guard;
  no_guard.wall_clock_guard = false;
  const PlanResult r = quick.Plan(*m.checker, GlobalPlanRequest{start, goal, 1.0, no_guard});
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  EXPECT_EQ(r.expansions, planner.Plan(*m.checker, start, goal, 1.0).expansions);
}

TEST(KinodynamicPlanner, StartsFromAMovingState) {
  const KnownMap m({});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.t_s = 12.5;
  start.p_W = Vec3(0, 0, 1);
  start.v_W = Vec3(0, 2.0, 0);  // flying sideways
  start.a_W = Vec3(0.5, 0, 0);
  start.yaw_rad = 3.0;
  const Vec3 goal(6, 0, 1.5);
  const PlanResult r = planner.Plan(*m.checker, start, goal, -3.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  EXPECT_DOUBLE_EQ(r.trajectory.StartTime(), 12.5);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, goal, -3.0);
}

TEST(KinodynamicPlanner, FailuresAreStatusesAndQuick) {
  // Goal inside a closed box of obstacles: no path, reported quickly.
  const KnownMap m({Aabb{Vec3(5, -1.5, 0), Vec3(8, 1.5, 3)}}, {});
  KnownMap enclosed(
      {Aabb{Vec3(5, -1.5, 0), Vec3(5.3, 1.5, 3)}, Aabb{Vec3(7.7, -1.5, 0), Vec3(8, 1.5, 3)},
       Aabb{Vec3(5, -1.5, 0), Vec3(8, -1.2, 3)}, Aabb{Vec3(5, 1.2, 0), Vec3(8, 1.5, 3)}});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, 0, 1);
  const PlanResult r = planner.Plan(*enclosed.checker, start, Vec3(6.5, 0, 1.5), 0.0);
  EXPECT_TRUE(r.status == PlanStatus::kNoPath || r.status == PlanStatus::kTimedOut)
      << ToString(r.status);
  EXPECT_TRUE(r.trajectory.empty());
  // Bounded work: the search gives up at its expansion cap (speed itself is benchmarked).
  EXPECT_LE(r.expansions, planner.params().max_expansions + 1);
  EXPECT_EQ(planner.Plan(*m.checker, start, Vec3(6.5, 0, 1.5), 0.0).status,
            PlanStatus::kGoalInCollision);
  FlatState inside = start;
  inside.p_W = Vec3(6.5, 0, 1.5);
  EXPECT_EQ(planner.Plan(*m.checker, inside, Vec3(0, 0, 1), 0.0).status,
            PlanStatus::kStartInCollision);
  FlatState nan = start;
  nan.v_W.x() = std::nan("");
  EXPECT_EQ(planner.Plan(*m.checker, nan, Vec3(0, 2, 1), 0.0).status, PlanStatus::kNoPath);
}

TEST(KinodynamicPlanner, ClimbsOutOfAShaftThePrimitivesCannotLeave) {
  // The start at the bottom of a shaft 0.8 m across (the 0.25 m body has 0.15 m to spare each
  // side), open only above: every primitive either hits a wall or ends in the start's own
  // closed cell. The lattice search climbs out, and the trajectory keeps the body free.
  const KnownMap m({Aabb{Vec3(-0.65, -0.65, 0), Vec3(-0.45, 0.65, 1.6)},
                    Aabb{Vec3(0.45, -0.65, 0), Vec3(0.65, 0.65, 1.6)},
                    Aabb{Vec3(-0.65, -0.65, 0), Vec3(0.65, -0.45, 1.6)},
                    Aabb{Vec3(-0.65, 0.45, 0), Vec3(0.65, 0.65, 1.6)}});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, 0, 0.8);
  const Vec3 goal(3, 0, 2.2);
  const PlanResult r = planner.Plan(*m.checker, start, goal, 0.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status) << " after " << r.expansions;
  EXPECT_TRUE(r.lattice_search);
  EXPECT_LE(r.expansions, planner.params().max_expansions + 1);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, goal, 0.0);
}

TEST(KinodynamicPlanner, AStopConditionEndsTheLatticeSearchToo) {
  // The shaft again, and the goal in a sealed box elsewhere: the primitives' search runs out of
  // free space within its first 128 expansions, and the lattice search that takes over would
  // flood the whole room for a way in. It asks the same stop condition at the next multiple of
  // 128 (a decision's spent budget reaches it too).
  std::vector<Aabb> walls = {Aabb{Vec3(-0.65, -0.65, 0), Vec3(-0.45, 0.65, 1.6)},
                             Aabb{Vec3(0.45, -0.65, 0), Vec3(0.65, 0.65, 1.6)},
                             Aabb{Vec3(-0.65, -0.65, 0), Vec3(0.65, -0.45, 1.6)},
                             Aabb{Vec3(-0.65, 0.45, 0), Vec3(0.65, 0.65, 1.6)}};
  const Vec3 lo(6, -1, 0.5), hi(8, 1, 2.5);  // the sealed box, walls 0.2 m thick
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 a = lo, b = hi;
    b[axis] = lo[axis] + 0.2;
    walls.push_back(Aabb{a, b});
    a = lo, b = hi;
    a[axis] = hi[axis] - 0.2;
    walls.push_back(Aabb{a, b});
  }
  const KnownMap m(walls);
  const Vec3 goal(7, 0, 1.5);
  ASSERT_TRUE(m.checker->IsFree(goal));
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, 0, 0.8);
  const PlanResult unstopped = planner.Plan(*m.checker, start, goal, 0.0);
  EXPECT_EQ(unstopped.status, PlanStatus::kNoPath) << ToString(unstopped.status);
  EXPECT_GT(unstopped.expansions, 1000);
  PlanControl stop;
  stop.stop = [] { return true; };
  const PlanResult r = planner.Plan(*m.checker, start, goal, 0.0, stop);
  EXPECT_EQ(r.status, PlanStatus::kTimedOut) << ToString(r.status);
  EXPECT_EQ(r.expansions, 128);
}

TEST(KinodynamicPlanner, StaysInKnownSpace) {
  // A block of unknown space in the straight line: the trajectory keeps out of it.
  const KnownMap m({}, {Aabb{Vec3(2, -1.5, 0), Vec3(4, 1.5, 3)}});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, 0, 1);
  const PlanResult r = planner.Plan(*m.checker, start, Vec3(6, 0, 1), 0.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, Vec3(6, 0, 1), 0.0);
}

// Known free space only in a tube of square section `width_m` along the polyline `corners`
// (at height 1.5 m), unknown everywhere else: the curve must keep its body's known-free sphere
// inside the tube.
struct KnownTube {
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<MapCollisionChecker> checker;
  KnownTube(const std::vector<Vec3>& corners, double width_m) {
    map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-2, -4, 0), Vec3(10, 4, 3)});
    const GridGeometry& g = map->geometry();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const Vec3 c = g.Center(i);
      bool inside = false;
      for (size_t k = 1; k < corners.size(); ++k) {
        const Vec3 lo = corners[k - 1].cwiseMin(corners[k]) - Vec3::Constant(0.5 * width_m);
        const Vec3 hi = corners[k - 1].cwiseMax(corners[k]) + Vec3::Constant(0.5 * width_m);
        inside = inside || Aabb{lo, hi}.Contains(c);
      }
      map->SetLogOdds(i, inside ? -2.0f : std::numeric_limits<float>::quiet_NaN());
    }
    esdf = std::make_unique<Esdf>(g, EsdfParams{});
    esdf->Recompute(*map);
    checker = std::make_unique<MapCollisionChecker>(*map, *esdf, 0.25);
  }
};

TEST(KinodynamicPlanner, OptimisesAlongTheSearchWhereTheMinimumSnapLeavesKnownSpace) {
  // A zigzag tube 1.1 m across: the body's known-free sphere (0.42 m) has 0.13 m to spare each
  // side. The minimum-snap curves through the pruned path and through the search's nodes
  // swing out of the tube at the turns; the B-spline along the search's arcs, pushed by its
  // depth in known free space, keeps inside.
  const KnownTube m({Vec3(0, 0, 1.5), Vec3(3, 0, 1.5), Vec3(3, 2.5, 1.5), Vec3(6, 2.5, 1.5),
                     Vec3(6, -1.5, 1.5), Vec3(8.5, -1.5, 1.5)},
                    1.1);
  FlatState start;
  start.p_W = Vec3(0, 0, 1.5);
  const Vec3 goal(8.5, -1.5, 1.5);
  PlannerParams params = TestParams();
  params.optimise_search = false;
  const PlanResult without = KinodynamicPlanner{params}.Plan(*m.checker, start, goal, 0.0);
  EXPECT_EQ(without.status, PlanStatus::kOptimizationFailed) << ToString(without.status);
  params.optimise_search = true;
  const KinodynamicPlanner planner{params};
  const PlanResult r = planner.Plan(*m.checker, start, goal, 0.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status) << " after " << r.expansions;
  EXPECT_TRUE(r.optimised_search);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, goal, 0.0);
  EXPECT_TRUE(planner.IsValid(*m.checker, r.trajectory));
}

}  // namespace
}  // namespace eaae

namespace eaae {
namespace {

// Free everywhere, 5 m from anything, asking 0.3 m: the map's side of KeepOutChecker.
class OpenSpace final : public CollisionChecker {
 public:
  bool IsFree(const Vec3&) const override { return true; }
  bool IsLikelyFree(const Vec3&) const override { return true; }
  double Clearance(const Vec3&) const override { return 5.0; }
  double ClearanceAndGradient(const Vec3&, Vec3* g) const override {
    *g = Vec3::UnitY();
    return 5.0;
  }
  double UnknownShare(const Vec3&) const override { return 0.0; }
  const Aabb& bounds() const override { return bounds_; }
  double radius_m() const override { return 0.25; }
  double required_clearance_m() const override { return 0.3; }
  double required_known_depth_m() const override { return 0.3; }
  void NotKnownFreeNear(const Vec3&, double, std::vector<Vec3>*) const override {}
  double voxel_m() const override { return 0.1; }

 private:
  Aabb bounds_{Vec3(-10, -10, -10), Vec3(10, 10, 10)};
};

TEST(KeepOutChecker, KeepsTheCentreOutOfEachBallAndTakesTheNearerClearance) {
  const OpenSpace open;
  std::vector<KeepOut> balls;
  const KeepOutChecker c(open, balls);
  EXPECT_TRUE(c.IsFree(Vec3::Zero()));  // no balls: the map's answers
  EXPECT_EQ(c.Clearance(Vec3::Zero()), 5.0);
  balls.push_back(KeepOut{Vec3::Zero(), 1.0});
  EXPECT_FALSE(c.IsFree(Vec3(0.99, 0, 0)));
  EXPECT_TRUE(c.IsFree(Vec3(0, 1.01, 0)));
  EXPECT_FALSE(c.IsLikelyFree(Vec3(0, 0, -0.5)));
  // As an obstacle ball of 1.0 - 0.3 m: clearance 2 - 0.7 at 2 m, pointing away.
  Vec3 g = Vec3::Zero();
  EXPECT_NEAR(c.ClearanceAndGradient(Vec3(2, 0, 0), &g), 1.3, 1e-12);
  EXPECT_NEAR((g - Vec3::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.Clearance(Vec3(2, 0, 0)), 1.3, 1e-12);
  // Far from the ball the map is nearer.
  EXPECT_EQ(c.ClearanceAndGradient(Vec3(8, 0, 0), &g), 5.0);
  EXPECT_EQ(g, Vec3::UnitY());
  // A ball smaller than the clearance is a point: free from 0.3 m on.
  balls.back().radius_m = 0.1;
  EXPECT_FALSE(c.IsFree(Vec3(0.29, 0, 0)));
  EXPECT_TRUE(c.IsFree(Vec3(0.31, 0, 0)));
}

}  // namespace
}  // namespace eaae
