// Energy estimate of one 10 s candidate trajectory (paper: 34-45 ms per decision cycle).
#include <benchmark/benchmark.h>

#include "eaae/dynamics/energy_estimator.hpp"

namespace eaae {
namespace {

Trajectory TenSecondCandidate() {
  const std::vector<Vec3> wp = {Vec3(0, 0, 1), Vec3(3, 1, 1.2), Vec3(6, -1, 1.5), Vec3(9, 2, 1.0),
                                Vec3(12, 0, 1.0)};
  const std::vector<double> yaw = {0.0, 0.3, -0.3, 0.5, 0.0};
  const std::vector<double> T = {2.5, 2.5, 2.5, 2.5};
  return MinimumSnapThrough(wp, yaw, T);
}

void BM_EnergyEstimate10s(benchmark::State& state) {
  SimulationParams sim;
  sim.physics_dt_s = 1.0 / static_cast<double>(state.range(0));
  const EnergyEstimator est(QuadrotorParams{}, sim);
  const Trajectory t = TenSecondCandidate();
  const QuadState start = est.TrimmedStart(t);
  EnergyEstimate e;
  for (auto _ : state) {
    e = est.Estimate(start, t);
    benchmark::DoNotOptimize(&e);
    benchmark::ClobberMemory();
  }
  state.counters["energy_j"] = benchmark::Counter(e.energy_j);
  state.counters["trajectory_s"] = benchmark::Counter(t.Duration());
  state.counters["physics_hz"] = benchmark::Counter(static_cast<double>(state.range(0)));
}
BENCHMARK(BM_EnergyEstimate10s)->Arg(1000)->Arg(300)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace eaae
