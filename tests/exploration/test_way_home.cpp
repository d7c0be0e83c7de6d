// The way home the battery relies on, across the built-in hall with its ground truth as a fully
// known map: from anywhere free, a trajectory home that starts where asked, ends at rest at
// home, keeps the planner's limits and is free.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "eaae/core/random.hpp"
#include "eaae/dynamics/models.hpp"
#include "eaae/exploration/decision.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/planning/kinodynamic_planner.hpp"
#include "eaae/world/world.hpp"

namespace eaae {
namespace {

// The hall's voxels occupied where an obstacle reaches into them, free elsewhere.
struct KnownHall {
  World world{io::LoadWorldSpec("hall")};
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<MapCollisionChecker> checker;
  KnownHall() {
    map = MakeOccupancyMap(MapParams{}, world.bounds());
    const GridGeometry& g = map->geometry();
    const double half_diagonal = 0.5 * std::sqrt(3.0) * g.resolution_m();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const bool hit = world.Distance(g.Center(i), half_diagonal) < half_diagonal;
      map->SetLogOdds(i, hit ? map->clamp_max_log() : -2.0f);
    }
    esdf = std::make_unique<Esdf>(g, EsdfParams{});
    esdf->Recompute(*map);
    const DecisionParams d;
    checker = std::make_unique<MapCollisionChecker>(
        *map, *esdf, QuadrotorParams{}.collision_radius_m, d.clearance_margin_m);
  }
};

const KnownHall& Hall() {
  static const KnownHall hall;
  return hall;
}

void ExpectFlyable(const Trajectory& t, const FlatState& from, const Vec3& home,
                   const KnownHall& hall, const PlannerParams& P) {
  ASSERT_FALSE(t.empty());
  const FlatState s0 = t.Sample(t.StartTime()), s1 = t.Sample(t.EndTime());
  EXPECT_NEAR((s0.p_W - from.p_W).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s0.v_W - from.v_W).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s1.p_W - home).norm(), 0.0, 1e-6);
  EXPECT_NEAR(s1.v_W.norm() + s1.a_W.norm(), 0.0, 1e-6);
  const double body_m = QuadrotorParams{}.collision_radius_m;
  for (double x = t.StartTime(); x <= t.EndTime(); x += 0.002) {
    const FlatState f = t.Sample(x);
    ASSERT_LE(f.v_W.norm(), P.max_speed_mps * 1.001) << x;
    ASSERT_LE(f.a_W.norm(), P.max_acc_mps2 * 1.001) << x;
    ASSERT_LE(std::abs(f.yaw_rate_radps), P.max_yaw_rate_radps * 1.001) << x;
    ASSERT_FALSE(hall.world.InCollision(f.p_W, body_m)) << x << ": " << f.p_W.transpose();
  }
  // The planner's own contract: free in the map at its check step.
  for (double x = t.StartTime(); x <= t.EndTime(); x += P.check_dt_s) {
    ASSERT_TRUE(hall.checker->IsFree(t.Sample(x).p_W)) << x;
  }
}

void ExpectWayHome(const DecisionMaker::HomeLeg& leg, const FlatState& from, const Vec3& home,
                   const KnownHall& hall, const PlannerParams& P) {
  ASSERT_EQ(leg.status, PlanStatus::kOk)
      << ToString(leg.status) << " from " << from.p_W.transpose();
  EXPECT_GT(leg.energy_j, 0.0);
  ExpectFlyable(leg.trajectory, from, home, hall, P);
}

// A seeded start in the hall at least 10 m from home, free, and (moving at speed_mps in a
// random horizontal direction) free for a second ahead: a UAV on a planned trajectory is not
// flying into a wall it has seen.
FlatState FreeStart(const KnownHall& hall, double speed_mps, RandomStream& rng) {
  const Aabb& b = hall.world.bounds();
  for (;;) {
    FlatState from;
    from.p_W = Vec3(rng.Uniform(b.min_W.x(), b.max_W.x()), rng.Uniform(b.min_W.y(), b.max_W.y()),
                    rng.Uniform(0.8, 2.5));
    const double heading = rng.Uniform(-M_PI, M_PI);
    from.v_W = speed_mps * Vec3(std::cos(heading), std::sin(heading), 0.0);
    from.yaw_rad = heading;
    bool clear_ahead = true;
    for (double t = 0.0; t <= 1.0 && clear_ahead; t += 0.05) {
      clear_ahead = hall.checker->IsFree(from.p_W + t * from.v_W);
    }
    if (clear_ahead && (from.p_W - hall.world.start_p_W()).norm() >= 10.0) return from;
  }
}

// Under AddressSanitizer (ten times slower) the first of every kSanitizedShare starts only: the
// same code paths for the sanitizers, and the Release build flies every start.
// GCC defines __SANITIZE_ADDRESS__; clang 14 only answers __has_feature.
#if defined(__has_feature)
#define EAAE_TEST_ASAN __has_feature(address_sanitizer)
#else
#define EAAE_TEST_ASAN defined(__SANITIZE_ADDRESS__)
#endif
#if EAAE_TEST_ASAN || defined(__SANITIZE_ADDRESS__)
constexpr int kSanitizedShare = 4;
#else
constexpr int kSanitizedShare = 1;
#endif

// 40 seeded starts at least 10 m from home, at rest: before the stop-and-go fallback 2 of them
// had no way home (the smoothing's refinements ran out).
TEST(WayHome, FromAnywhereFreeInTheHallAtRest) {
  const KnownHall& hall = Hall();
  const QuadrotorParams quad;
  DecisionParams params;
  params.planner.timeout_ms = 1e6;  // the expansion budget bounds the search, not the clock
  const DecisionMaker maker(params, quad);
  RandomStream rng(1, "way-home");
  for (int i = 0; i < 40 / kSanitizedShare; ++i) {
    const FlatState from = FreeStart(hall, 0.0, rng);
    const auto leg = maker.PlanHome(*hall.checker, from, HoverState(quad, from.p_W, from.yaw_rad),
                                    hall.world.start_p_W(), hall.world.start_yaw_rad());
    ExpectWayHome(leg, from, hall.world.start_p_W(), hall, params.planner);
  }
}

// The same from the motion of a UAV flying at 2 m/s.
TEST(WayHome, FromAnywhereFreeInTheHallInMotion) {
  const KnownHall& hall = Hall();
  const QuadrotorParams quad;
  DecisionParams params;
  params.planner.timeout_ms = 1e6;
  const DecisionMaker maker(params, quad);
  RandomStream rng(2, "way-home");
  for (int i = 0; i < 20 / kSanitizedShare; ++i) {
    const FlatState from = FreeStart(hall, 2.0, rng);
    QuadState uav = HoverState(quad, from.p_W, from.yaw_rad);
    uav.v_WB_W = from.v_W;
    const auto leg = maker.PlanHome(*hall.checker, from, uav, hall.world.start_p_W(),
                                    hall.world.start_yaw_rad());
    ExpectWayHome(leg, from, hall.world.start_p_W(), hall, params.planner);
  }
}

// With a single refinement the smoothing fails on most long paths. Without the B-spline along
// the search: the search's own nodes at its timing, or else the stop-and-go fallback, fly them,
// from rest and from motion, the stop-and-go legs stopping at rest between them. With it (the
// default), from the same starts: it flies what the refinement and the search's own timing
// cannot, so that the stop-and-go is not needed. (One test: the hall is built once.)
TEST(WayHome, StopAndGoOrTheSplineAlongTheSearchFlyWhatTheSmoothingCannot) {
  const KnownHall& hall = Hall();
  PlannerParams p;
  p.max_refinements = 1;
  p.max_expansions *= DecisionMaker::kHomeSearchBudget;
  p.timeout_ms = 1e6;
  p.stop_and_go_fallback = true;
  const KinodynamicPlanner with_spline(p);
  p.optimise_search = false;
  const KinodynamicPlanner planner(p);
  RandomStream rng(3, "way-home");
  int fallbacks = 0, followed = 0, with_stops = 0;  // one straight leg has no stop inside
  int optimised = 0, stop_and_go_after_spline = 0;
  for (int i = 0; i < 12; ++i) {
    const FlatState from = FreeStart(hall, i % 2 == 0 ? 0.0 : 2.0, rng);
    const PlanResult r = planner.Plan(*hall.checker, from, hall.world.start_p_W(), 0.0);
    ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status) << " from " << from.p_W.transpose();
    ExpectFlyable(r.trajectory, from, hall.world.start_p_W(), hall, p);
    EXPECT_FALSE(r.stop_and_go && r.followed_search);
    EXPECT_FALSE(r.optimised_search);
    followed += r.followed_search ? 1 : 0;
    fallbacks += r.followed_search || r.stop_and_go ? 1 : 0;
    const PlanResult s = with_spline.Plan(*hall.checker, from, hall.world.start_p_W(), 0.0);
    ASSERT_EQ(s.status, PlanStatus::kOk) << ToString(s.status) << " from " << from.p_W.transpose();
    ExpectFlyable(s.trajectory, from, hall.world.start_p_W(), hall, with_spline.params());
    EXPECT_FALSE(s.optimised_search && (s.stop_and_go || s.followed_search));
    optimised += s.optimised_search ? 1 : 0;
    stop_and_go_after_spline += s.stop_and_go ? 1 : 0;
    if (!r.stop_and_go) continue;
    // Between the legs the UAV stops: somewhere inside, speed and acceleration are zero.
    int stops = 0;
    const Trajectory& t = r.trajectory;
    for (size_t k = 0; k + 1 < t.segments().size(); ++k) {
      double end = t.StartTime();
      for (size_t j = 0; j <= k; ++j) end += t.segments()[j].duration_s;
      const FlatState f = t.Sample(end);
      stops += f.v_W.norm() < 1e-6 && f.a_W.norm() < 1e-6 ? 1 : 0;
    }
    with_stops += stops > 0 ? 1 : 0;
  }
  EXPECT_GE(fallbacks, 6);
  EXPECT_GE(followed, 1);
  EXPECT_GE(with_stops, 3);
  EXPECT_GE(optimised, 4);  // 5 of the 12 at the commit that added it
  EXPECT_EQ(stop_and_go_after_spline, 0);
}

}  // namespace
}  // namespace eaae
