// The whole EAAE decision cycle on `pillars` (paper: 1.9-3.3 s of trajectory generation alone
// per cycle on an i7-13700H): at the start after a yaw sweep, and on a half-explored map.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "eaae/exploration/decision.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/explorable.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae {
namespace {

struct Scene {
  std::unique_ptr<World> world;
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<FrontierSet> frontiers;
  std::unique_ptr<Esdf> esdf;
  Vec3 uav;
  double explored{0.0};
};

void Sweep(Scene& s, const DepthCamera& cam, RandomStream& rng, const Vec3& p) {
  for (int k = 0; k < 72; ++k) {
    const DepthFrame f = cam.Capture(*s.world, p, YawAttitude(2 * M_PI * k / 72), rng);
    ScanUpdate u;
    s.map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &u);
    s.frontiers->Update(*s.map, u.changed);
    s.esdf->Update(*s.map, u);
  }
}

// Yaw sweeps at the start, then (half_explored) at open spots between the pillars until
// half the volume is known.
Scene MakeScene(bool half_explored) {
  Scene s;
  s.world = std::make_unique<World>(io::LoadWorldSpec("pillars"));
  s.map = MakeOccupancyMap(MapParams{}, s.world->bounds());
  s.frontiers = std::make_unique<FrontierSet>(s.map->geometry());
  s.esdf = std::make_unique<Esdf>(s.map->geometry(), EsdfParams{});
  const DepthCamera cam{CameraParams{}};
  RandomStream rng(1, "sensor");
  s.uav = s.world->start_p_W();
  ScanUpdate u;
  s.map->MarkFree(s.uav, 1.0, &u);
  s.frontiers->Update(*s.map, u.changed);
  s.esdf->Update(*s.map, u);
  Sweep(s, cam, rng, s.uav);
  if (half_explored) {
    // Open spots between the pillars.
    for (const Vec3& p : {Vec3(5, 5, 1), Vec3(-5, 5, 1), Vec3(-5, -5, 1), Vec3(5, -5, 1),
                          Vec3(0, 7.5, 1), Vec3(0, -7.5, 1), Vec3(7.5, 0, 1), Vec3(-7.5, 0, 1)}) {
      {
        if (ExploredFraction(*s.map) >= 0.5) break;
        s.map->MarkFree(p, 1.0, nullptr);
        Sweep(s, cam, rng, p);
        s.uav = p;
      }
    }
  }
  s.explored = ExploredFraction(*s.map);
  return s;
}

void BM_DecisionCycle(benchmark::State& state) {
  static const Scene start = MakeScene(false);
  static const Scene half = MakeScene(true);
  const Scene& s = state.range(0) == 0 ? start : half;
  DecisionParams params;
  params.threads = static_cast<int>(state.range(1));
  params.tour.join_paths = state.range(4) != 0;
  const QuadrotorParams quad;
  const DecisionMaker maker(params, quad);
  QuadState uav;
  uav.p_WB = s.uav;
  uav.omega_radps.setConstant(quad.HoverOmega());
  FlatState ref;
  ref.p_W = s.uav;
  const auto policy = MakePolicy(state.range(2) == 0 ? "eaae" : "eaae-tour");
  std::vector<double> fr, cl, vp, tg, ee, to, total;
  size_t candidates = 0, planned = 0;
  int searched = 0, joined = 0;
  for (auto _ : state) {
    RandomStream rng(1, "clustering");
    // A tour policy's steady state, untimed: its leg model calibrated and the paths between
    // the viewpoints kept by a decision 1 m away (state.range(3) = 0: none kept).
    DecisionContext context;
    if (policy->tour_objective() != TourObjective::kNone) {
      state.PauseTiming();
      RandomStream warm(1, "clustering");
      QuadState before = uav;
      before.p_WB.x() -= 1.0;
      FlatState before_ref = ref;
      before_ref.p_W = before.p_WB;
      (void)maker.Decide(*s.map, s.frontiers->voxels(), *s.esdf, before, before_ref, *policy, warm,
                         nullptr, &context);
      if (state.range(3) == 0) context.tour.paths = PathLengthCache(0);
      state.ResumeTiming();
    }
    const Decision d = maker.Decide(*s.map, s.frontiers->voxels(), *s.esdf, uav, ref, *policy, rng,
                                    nullptr, &context);
    fr.push_back(d.timings.frontiers_ms);
    cl.push_back(d.timings.clustering_ms);
    vp.push_back(d.timings.viewpoints_ms);
    tg.push_back(d.timings.trajectory_generation_ms);
    ee.push_back(d.timings.energy_estimation_ms);
    to.push_back(d.timings.tour_ms);
    searched = d.tour ? d.tour->paths_searched : 0;
    joined = d.tour ? d.tour->paths_joined : 0;
    total.push_back(d.timings.total_ms);
    candidates = d.candidates.size();
    planned = 0;
    for (const Candidate& c : d.candidates) planned += c.status == PlanStatus::kOk ? 1 : 0;
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  state.counters["explored"] = benchmark::Counter(s.explored);
  state.counters["candidates"] = benchmark::Counter(static_cast<double>(candidates));
  state.counters["planned"] = benchmark::Counter(static_cast<double>(planned));
  state.counters["frontiers_ms"] = benchmark::Counter(median(fr));
  state.counters["clustering_ms"] = benchmark::Counter(median(cl));
  state.counters["viewpoints_ms"] = benchmark::Counter(median(vp));
  state.counters["trajgen_ms"] = benchmark::Counter(median(tg));
  state.counters["energy_ms"] = benchmark::Counter(median(ee));
  state.counters["tour_ms"] = benchmark::Counter(median(to));
  state.counters["paths_searched"] = benchmark::Counter(static_cast<double>(searched));
  state.counters["paths_joined"] = benchmark::Counter(static_cast<double>(joined));
  state.counters["total_ms"] = benchmark::Counter(median(total));
}
// The explorable-space test a mission makes at each decision (ExplorableLeft floods the space
// left up to its tolerance) and for each cluster: here the whole flood of the unknown space
// beside the frontier of the half-explored pillars, as a mission asks it (the once-occupied
// voxels' reach kept, the planners' clearance).
void BM_ExplorableVolume(benchmark::State& state) {
  static const Scene half = MakeScene(true);
  const QuadrotorParams quad;
  const double r = quad.collision_radius_m;
  OccupiedReach reach(half.map->geometry(), r);
  half.map->ForEachKnown([&](std::int64_t i, float) {
    if (half.map->State(i) == VoxelState::kOccupied) reach.Add(i);
  });
  const ExplorableSpace space(*half.map, *half.esdf,
                              ExplorableParams{r, r + DecisionParams{}.clearance_margin_m}, &reach);
  double volume_m3 = 0.0;
  for (auto _ : state) {
    volume_m3 = space.UnexploredVolumeM3(half.frontiers->voxels());
    benchmark::DoNotOptimize(volume_m3);
  }
  state.counters["unexplored_m3"] = benchmark::Counter(volume_m3);
  state.counters["frontier_voxels"] =
      benchmark::Counter(static_cast<double>(half.frontiers->voxels().size()));
}
BENCHMARK(BM_ExplorableVolume)->Unit(benchmark::kMillisecond);

// Args: {0 = start, 1 = half explored}, {threads}, {0 = eaae, 1 = eaae-tour},
// {a tour policy's paths kept from the decision before: 0 no, 1 yes},
// {a tour policy's long pairs joined through other tour points: 0 no (all searched), 1 yes}
BENCHMARK(BM_DecisionCycle)
    ->Args({0, 1, 0, 0, 1})
    ->Args({1, 1, 0, 0, 1})
    ->Args({0, 2, 0, 0, 1})
    ->Args({1, 2, 0, 0, 1})
    ->Args({0, 2, 1, 0, 1})
    ->Args({1, 2, 1, 0, 1})
    ->Args({1, 2, 1, 0, 0})
    ->Args({1, 2, 1, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);

}  // namespace
}  // namespace eaae
