// Uses eaae through its installed headers: the energy of a 10 s hover predicted offline, then a
// short exploration mission in the built-in world `simple`.
#include <cstdio>
#include <vector>

#include "eaae/core/trajectory.hpp"
#include "eaae/core/version.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mission/mission.hpp"

int main() {
  std::printf("eaae %s (%s)\n", eaae::Version(), eaae::GitCommit());

  // A hover: two samples at the same point, flown by the model and its controller.
  eaae::MissionConfig config;
  const std::vector<eaae::TrajectorySample> hover{{0.0, eaae::Vec3(0, 0, 1)},
                                                  {10.0, eaae::Vec3(0, 0, 1)}};
  const eaae::Trajectory trajectory = eaae::TrajectoryFromSamples(hover);
  const eaae::EnergyEstimator estimator(config.quad, config.sim);
  const eaae::EnergyEstimate e = estimator.Estimate(estimator.TrimmedStart(trajectory), trajectory);
  std::printf("hover %.1f s: %.1f J, %.1f W mean\n", e.duration_s, e.energy_j, e.mean_power_w);

  // A mission of at most 15 s of flight, with a fixed decision latency so it repeats exactly.
  config.mission.max_time_s = 15.0;
  config.mission.decision_latency_s = 0.05;
  config.Finalize();
  const eaae::World world(eaae::io::LoadWorldSpec("simple", config.map.resolution_m));
  eaae::Mission mission(world, config);
  const eaae::MissionResult r = mission.Run(nullptr, {});
  std::printf(
      "mission %s: %s after %.1f s, explored %.1f %%, energy %.1f J (%.1f W mean), %d decisions\n",
      world.name().c_str(), eaae::ToString(r.termination), r.explore_time_s,
      100.0 * r.explored_fraction, r.energy_j, r.mean_power_w, r.decisions);

  const bool sane = e.mean_power_w > 100.0 && e.mean_power_w < 150.0 && r.collisions == 0 &&
                    r.explored_fraction > 0.0 && r.energy_j > 0.0;
  return sane ? 0 : 1;
}
