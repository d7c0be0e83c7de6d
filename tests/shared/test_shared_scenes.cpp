// Tests on the optional reference scenes outside the repository (EAAE_SCENES_DIR; CI points it
// at ../shared/scenes). Each reports itself skipped, with the reason, when they are absent: a
// clone with nothing beside it covers the same paths with scenes the tests make themselves.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "support/scene_files.hpp"

namespace eaae::test {
namespace {

// FUEL's pillar scene inside FUEL's own box and start, as a world file in `dir`.
std::string FuelWorld(const std::string& scenes, const std::string& dir) {
  const std::string yaml = dir + "/fuel.yaml";
  WriteFile(yaml,
            "name: fuel_pillar\nbounds: {min: [-10, -15, 0], max: [10, 15, 2]}\n"
            "start: {position: [0, 0, 1], yaw: 0}\npointcloud: {file: " +
                scenes + "/fuel_pillar.pcd}\n");
  return yaml;
}

TEST(SharedScenes, FuelPillarSceneLoadsAndItsPillarsAreSeen) {
  const auto scenes = OptionalScenesDir();
  if (!scenes) GTEST_SKIP() << kScenesSkipReason;
  const WorldSpec spec = io::LoadWorldSpec(FuelWorld(*scenes, TempDir("fuel_load")));
  EXPECT_EQ(spec.points_W.size(), 144640u);
  const World world(spec);
  const DepthCamera cam{CameraParams{}};
  RandomStream rng(1, "sensor");
  // Look around from the start: the pillars (and only they) return.
  size_t hits = 0;
  for (int k = 0; k < 8; ++k) {
    hits += cam.Capture(world, spec.start_p_W, YawAttitude(k * M_PI / 4), rng).hits_W.size();
  }
  EXPECT_GT(hits, 1000u);
  // Points reach below z = 0 and above the box: they still block rays.
  EXPECT_TRUE(world.Raycast(Vec3(-5.39, -1.39, -0.5), Vec3::UnitZ(), 0.1).has_value() ||
              world.Distance(Vec3(-5.39, -1.39, -0.5), 0.2) < 0.2);
}

TEST(SharedScenes, FuelPillarMissionCompletes) {
  const auto scenes = OptionalScenesDir();
  if (!scenes) GTEST_SKIP() << kScenesSkipReason;
  const std::string dir = TempDir("fuel_run");
  WriteFile(dir + "/fixed_latency.yaml", "mission: {decision_latency_s: 0.03}\n");
  const CliResult r = RunCli("run --world " + FuelWorld(*scenes, dir) + " --seed 1 --out " + dir +
                             "/out --config " + dir + "/fixed_latency.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = nlohmann::json::parse(ReadFile(dir + "/out/summary.json"));
  EXPECT_EQ(s["termination"], "complete") << s.dump();
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
}

}  // namespace
}  // namespace eaae::test
