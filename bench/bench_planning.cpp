// The planners on a known 12 x 8 x 3 m box with a row of pillars: the global kinodynamic planner
// across it, and one re-plan of the local B-spline planner's 7 m horizon along the result; and
// the global planner along a zigzag of known free space in the unknown; and across the built-in
// office from room to room through its doorways, the map known as the world is.
#include <benchmark/benchmark.h>

#include <limits>
#include <memory>
#include <utility>

#include "eaae/io/world_io.hpp"
#include "eaae/planning/kinodynamic_planner.hpp"
#include "eaae/planning/local_planner.hpp"

namespace eaae {
namespace {

struct Scene {
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<MapCollisionChecker> checker;
  FlatState start;
  Vec3 goal{9.0, 1.0, 1.5};
  Scene() {
    map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-2, -4, 0), Vec3(10, 4, 3)});
    const GridGeometry& g = map->geometry();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const Vec3 c = g.Center(i);
      bool pillar = false;
      for (double x : {2.0, 4.0, 6.0})
        pillar |= (c.head<2>() - Eigen::Vector2d(x, 0.3 * x - 1.0)).norm() < 0.3;
      map->SetLogOdds(i, pillar ? 3.5f : -2.0f);
    }
    esdf = std::make_unique<Esdf>(g, EsdfParams{});
    esdf->Recompute(*map);
    checker = std::make_unique<MapCollisionChecker>(*map, *esdf, 0.25, 0.15);
    start.p_W = Vec3(0, 0, 1.5);
  }
};

const Scene& TheScene() {
  static const Scene s;
  return s;
}

void BM_GlobalPlan(benchmark::State& state) {
  const Scene& s = TheScene();
  const KinodynamicPlanner planner{PlannerParams{}};
  for (auto _ : state) {
    const PlanResult r = planner.Plan(*s.checker, s.start, s.goal, 0.0);
    if (r.status != PlanStatus::kOk) state.SkipWithError("no plan");
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_GlobalPlan)->Unit(benchmark::kMillisecond);

void BM_LocalPlan7m(benchmark::State& state) {
  const Scene& s = TheScene();
  const PlanResult global =
      KinodynamicPlanner{PlannerParams{}}.Plan(*s.checker, s.start, s.goal, 0.0);
  if (global.status != PlanStatus::kOk) {
    state.SkipWithError("no global plan");
    return;
  }
  LocalPlannerParams p;
  const BsplineLocalPlanner planner{p};
  int iterations = 0, ok = 0;
  for (auto _ : state) {
    const LocalPlanResult r =
        planner.Plan(*s.checker, global.trajectory, global.trajectory.StartTime() + 0.3);
    iterations += r.iterations;
    ok += r.status == LocalPlanStatus::kOk ? 1 : 0;
    benchmark::DoNotOptimize(r);
  }
  state.counters["lbfgs_iterations"] =
      benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["ok"] = benchmark::Counter(ok, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_LocalPlan7m)->Unit(benchmark::kMillisecond);

// Known free space only along a zigzag 1.1 m across, unknown around it: the minimum-snap
// curves leave it at the turns, and the plan is the B-spline optimised along the search
// (PlannerParams::optimise_search, the argument: 0 off, 1 on).
void BM_GlobalPlan_ZigzagTube(benchmark::State& state) {
  static const auto scene = [] {
    auto m = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-2, -4, 0), Vec3(10, 4, 3)});
    const Aabb legs[] = {{Vec3(-0.55, -0.55, 0.95), Vec3(3.55, 0.55, 2.05)},
                         {Vec3(2.45, -0.55, 0.95), Vec3(3.55, 3.05, 2.05)},
                         {Vec3(2.45, 1.95, 0.95), Vec3(6.55, 3.05, 2.05)},
                         {Vec3(5.45, -2.05, 0.95), Vec3(6.55, 3.05, 2.05)},
                         {Vec3(5.45, -2.05, 0.95), Vec3(9.05, -0.95, 2.05)}};
    const GridGeometry& g = m->geometry();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      bool inside = false;
      for (const Aabb& b : legs) inside = inside || b.Contains(g.Center(i));
      m->SetLogOdds(i, inside ? -2.0f : std::numeric_limits<float>::quiet_NaN());
    }
    auto esdf = std::make_shared<Esdf>(g, EsdfParams{});
    esdf->Recompute(*m);
    std::shared_ptr<const OccupancyMap> map = std::move(m);
    return std::make_pair(map, esdf);
  }();
  const MapCollisionChecker checker(*scene.first, *scene.second, 0.25);
  PlannerParams p;
  p.optimise_search = state.range(0) != 0;
  const KinodynamicPlanner planner{p};
  FlatState start;
  start.p_W = Vec3(0, 0, 1.5);
  int ok = 0;
  for (auto _ : state) {
    const PlanResult r = planner.Plan(checker, start, Vec3(8.5, -1.5, 1.5), 0.0);
    ok += r.status == PlanStatus::kOk ? 1 : 0;
    benchmark::DoNotOptimize(r);
  }
  state.counters["ok"] = benchmark::Counter(ok, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_GlobalPlan_ZigzagTube)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The office known as it is (a voxel occupied when an obstacle's surface is within half a voxel
// of its centre), checked as a decision checks its candidates' trajectories; from the start's
// room to a far one (the argument picks the goal). Long searches: the search's cost an
// expansion is what this measures.
void BM_GlobalPlan_OfficeRooms(benchmark::State& state) {
  static const auto scene = [] {
    const World world(io::LoadWorldSpec("office"));
    auto m = MakeOccupancyMap(MapParams{}, world.bounds());
    const GridGeometry& g = m->geometry();
    const double half = 0.5 * g.resolution_m();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      m->SetLogOdds(i, world.Distance(g.Center(i), half) < half ? 3.5f : -2.0f);
    }
    auto esdf = std::make_shared<Esdf>(g, EsdfParams{});
    esdf->Recompute(*m);
    std::shared_ptr<const OccupancyMap> map = std::move(m);
    return std::make_pair(map, esdf);
  }();
  constexpr double kRadius_m = 0.25, kMargin_m = 0.15;
  const MapCollisionChecker checker(
      *scene.first, *scene.second, kRadius_m, kMargin_m, ClearanceSource::kEsdf,
      MapCollisionChecker::UnseenObstacleGrowth(scene.first->geometry(), kMargin_m), true);
  const KinodynamicPlanner planner{PlannerParams{}};
  FlatState start;
  start.p_W = Vec3(-2.8, -4.9, 1.3);
  const Vec3 goals[] = {Vec3(4.9, 3.2, 1.1), Vec3(-6.5, 4.0, 1.2), Vec3(6.5, -3.2, 1.5)};
  const Vec3 goal = goals[state.range(0)];
  int ok = 0;
  long expansions = 0;
  for (auto _ : state) {
    const PlanResult r = planner.Plan(checker, start, goal, 0.0);
    ok += r.status == PlanStatus::kOk ? 1 : 0;
    expansions += r.expansions;
    benchmark::DoNotOptimize(r);
  }
  state.counters["ok"] = benchmark::Counter(ok, benchmark::Counter::kAvgIterations);
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_GlobalPlan_OfficeRooms)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace eaae
