// The tour solver on random viewpoint sets: the whole tour over n nodes from the UAV, as a tour
// policy solves it at each decision (and once more from each planned first leg).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "eaae/exploration/tour.hpp"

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

}  // namespace
}  // namespace eaae
