// The tour's parts: the solver on random viewpoint sets (the whole tour over n nodes from the
// UAV, as a tour policy solves it at each decision and once more from each planned first leg),
// and the frontier clustering of a recorded flight, kept between decisions or from scratch.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "eaae/exploration/clustering.hpp"
#include "eaae/exploration/team_assignment.hpp"
#include "eaae/exploration/tour.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/frontiers.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae {
namespace {

// Costs between n points spread over a 20 x 20 x 3 m room: length plus a turn term, never
// back to node 0 (the UAV), as the tour policies price legs.
std::vector<std::vector<double>> RoomCosts(int n, std::uint64_t seed) {
  RandomStream rng(seed, "bench_tour");
  std::vector<Vec3> p;
  std::vector<double> yaw;
  for (int i = 0; i < n; ++i) {
    p.emplace_back(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(0.5, 3.0));
    yaw.push_back(rng.Uniform(-M_PI, M_PI));
  }
  std::vector<std::vector<double>> c(n, std::vector<double>(n, 1e18));
  for (int i = 0; i < n; ++i) {
    for (int j = 1; j < n; ++j) {
      if (i == j) continue;
      c[i][j] = 100.0 + 30.0 * (p[i] - p[j]).norm() +
                40.0 * std::abs(std::remainder(yaw[j] - yaw[i], 2 * M_PI));
    }
  }
  return c;
}

void BM_SolveOpenTour(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto c = RoomCosts(n, 7);
  TourParams T;
  double cost = 0.0;
  for (auto _ : state) {
    RandomStream rng(1, "tour");
    const OpenTour t = SolveOpenTour(c, 0, std::nullopt, T.exact_up_to, T.restarts, rng);
    cost = t.cost;
    benchmark::DoNotOptimize(t.order.data());
  }
  state.counters["cost"] = benchmark::Counter(cost);
}
BENCHMARK(BM_SolveOpenTour)
    ->Arg(8)
    ->Arg(10)
    ->Arg(13)
    ->Arg(25)
    ->Arg(49)
    ->Unit(benchmark::kMillisecond);

// The frontier at each decision of a flight: a loop of radius r about the start with the camera
// turning, a decision every 15 frames (half a second at 30 Hz).
struct Flight {
  std::string world;
  GridGeometry grid;
  std::vector<std::vector<std::int64_t>> frontier;
};

Flight Fly(const std::string& name, double radius_m) {
  const World world(io::LoadWorldSpec(name));
  auto map = MakeOccupancyMap(MapParams{}, world.bounds());
  FrontierSet frontiers(map->geometry());
  const DepthCamera camera{CameraParams{}};
  RandomStream sensor(1, "sensor");
  const Vec3 start = world.start_p_W();
  ScanUpdate u0;
  map->MarkFree(start, 1.0, &u0);
  frontiers.Update(*map, u0.changed);
  Flight f{name, map->geometry(), {}};
  constexpr int kFrames = 600, kDecideEvery = 15;
  for (int k = 0; k < kFrames; ++k) {
    const double s = static_cast<double>(k) / kFrames;
    const Vec3 p = start + Vec3(radius_m * std::sin(2 * M_PI * s),
                                radius_m * (1.0 - std::cos(2 * M_PI * s)), 0.0);
    const DepthFrame frame = camera.Capture(world, p, YawAttitude(6 * M_PI * s), sensor);
    ScanUpdate u;
    map->Integrate(frame.origin_W, frame.hits_W, frame.free_ends_W, &u);
    frontiers.Update(*map, u.changed);
    if (k % kDecideEvery == kDecideEvery - 1) f.frontier.push_back(frontiers.voxels());
  }
  return f;
}

// Every decision's clustering of the flight, kept (state.range(1) = 1) or from scratch.
void BM_FlightClustering(benchmark::State& state) {
  static const Flight pillars = Fly("pillars", 5.0);
  static const Flight hall = Fly("hall", 12.0);
  const Flight& f = state.range(0) == 0 ? pillars : hall;
  const bool kept = state.range(1) == 1;
  ClusteringParams params;
  size_t voxels = 0;
  for (const auto& v : f.frontier) voxels += v.size();
  for (auto _ : state) {
    RandomStream rng(1, "clustering");
    IncrementalClusters inc([&](std::int64_t i) { return f.grid.Center(i); });
    size_t clusters = 0;
    for (const auto& v : f.frontier) {
      if (kept) {
        inc.Update(v, params, rng);
        clusters += inc.clusters().size();
      } else {
        std::vector<Vec3> points;
        points.reserve(v.size());
        for (std::int64_t i : v) points.push_back(f.grid.Center(i));
        clusters += DivisiveKMeans(points, v, params, rng).size();
      }
    }
    benchmark::DoNotOptimize(clusters);
  }
  const auto decisions = static_cast<double>(f.frontier.size());
  state.counters["decisions"] = benchmark::Counter(decisions);
  state.counters["frontier_voxels"] = benchmark::Counter(static_cast<double>(voxels) / decisions);
  state.counters["per_decision"] =
      benchmark::Counter(decisions * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
// Args: {0 = pillars, 1 = hall}, {0 = from scratch, 1 = kept}
BENCHMARK(BM_FlightClustering)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
// The paper's clustering afresh over a big frontier: 170 000 voxels in 400 patches over
// 200 x 200 m (the site's decisions cluster 100 000-170 000).
void BM_DivisiveKMeans_BigFrontier(benchmark::State& state) {
  RandomStream rng(7, "points");
  std::vector<Vec3> points;
  std::vector<std::int64_t> voxels;
  for (int b = 0; b < 400; ++b) {
    const Vec3 c(rng.Uniform(-100, 100), rng.Uniform(-100, 100), rng.Uniform(0, 15));
    for (int k = 0; k < 425; ++k) {
      points.push_back(c + Vec3(rng.Uniform(-4, 4), rng.Uniform(-4, 4), rng.Uniform(-1, 1)));
      voxels.push_back(static_cast<std::int64_t>(voxels.size()));
    }
  }
  const ClusteringParams params;
  size_t clusters = 0;
  for (auto _ : state) {
    RandomStream crng(1, "clustering");
    clusters = DivisiveKMeans(points, voxels, params, crng).size();
    benchmark::DoNotOptimize(clusters);
  }
  state.counters["points"] = benchmark::Counter(static_cast<double>(points.size()));
  state.counters["clusters"] = benchmark::Counter(static_cast<double>(clusters));
}
BENCHMARK(BM_DivisiveKMeans_BigFrontier)->Unit(benchmark::kMillisecond);

// A team's frontier cells shared out at a decision: UAVs (first argument) and cells (second)
// spread over a 40 x 40 m hall, no battery limit; third argument 0: the greedy pass alone, 1:
// with the search (exact up to 10 cells, local search beyond).
void BM_AssignCells(benchmark::State& state) {
  RandomStream rng(5, "bench_assign");
  std::vector<AssignedUav> team;
  for (int u = 0; u < state.range(0); ++u) {
    const Vec3 p(rng.Uniform(-20, 20), rng.Uniform(-20, 20), 1.0);
    team.push_back(
        AssignedUav{p, rng.Uniform(0, 8), p, std::numeric_limits<double>::infinity(), 120.0, 1.0});
  }
  std::vector<FrontierCell> cells(static_cast<size_t>(state.range(1)));
  for (FrontierCell& c : cells) c.c_W = Vec3(rng.Uniform(-20, 20), rng.Uniform(-20, 20), 1.0);
  AssignmentParams params;
  params.local_search = state.range(2) != 0;
  double completion_s = 0.0;
  for (auto _ : state) completion_s = AssignCells(team, cells, params);
  state.counters["completion_s"] = completion_s;
}
BENCHMARK(BM_AssignCells)
    ->Args({4, 10, 0})
    ->Args({4, 10, 1})
    ->Args({2, 10, 1})
    ->Args({4, 40, 0})
    ->Args({4, 40, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace eaae
