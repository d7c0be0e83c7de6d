#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <cstdio>
#include <sstream>
#include <thread>

#include "cli_runner.hpp"

namespace eaae::test {
namespace {

nlohmann::json Summary(const std::string& dir) { return nlohmann::json::parse(ReadFile(dir + "/summary.json")); }

// A fixed decision latency, so that a mission's course does not depend on how loaded the test
// machine is (measured latency is exercised by the signal tests and `make demo`).
std::string FixedLatency(const std::string& dir) {
  WriteFile(dir + "/fixed_latency.yaml", "mission: {decision_latency_s: 0.03}\n");
  return " --config " + dir + "/fixed_latency.yaml";
}

void ExpectOutputs(const std::string& dir) {
  for (const char* f : {"summary.json", "timeline.csv", "config.yaml", "map.bt"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  const std::string timeline = ReadFile(dir + "/timeline.csv");
  EXPECT_EQ(timeline.rfind("t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction\n", 0), 0u);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  }
}

class MissionCompletes : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(MissionCompletes, WithoutCollisionAndMostOfTheVolumeExplored) {
  const auto& [world, policy] = GetParam();
  const std::string dir = TempDir("run_" + world + "_" + policy);
  const CliResult r = RunCli("run --world " + world + " --policy " + policy + " --seed 1 --out " + dir + FixedLatency(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectOutputs(dir);
  const auto s = Summary(dir);
  EXPECT_EQ(s["termination"], "complete") << s.dump();
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.9);
  EXPECT_EQ(s["world"], world);
  EXPECT_EQ(s["policy"], policy);
  EXPECT_GT(s["energy_j"].get<double>(), 100.0 * s["explore_time_s"].get<double>());  // above hover power
  EXPECT_LT(s["energy_prediction"]["mean_abs_rel_error"].get<double>(), 0.1);
  EXPECT_GT(s["energy_prediction"]["goals_compared"].get<int>(), 5);
  // Never out of the volume to explore (both paper worlds: |x|, |y| <= 10 or 11, z in [0, 2.5]),
  // keeping the collision radius from its faces.
  const double half = world == "simple" ? 10.0 : 11.0;
  std::istringstream timeline(ReadFile(dir + "/timeline.csv"));
  std::string line;
  std::getline(timeline, line);
  int rows = 0;
  while (std::getline(timeline, line)) {
    double t, x, y, z;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &x, &y, &z), 4) << line;
    ASSERT_TRUE(std::abs(x) <= half - 0.25 && std::abs(y) <= half - 0.25 && z >= 0.25 && z <= 2.25) << line;
    ++rows;
  }
  EXPECT_GT(rows, 100);
}

INSTANTIATE_TEST_SUITE_P(PaperWorlds, MissionCompletes,
                         ::testing::Combine(::testing::Values("simple", "pillars"),
                                            ::testing::Values("eaae", "nearest", "classic")));

// Worlds unlike the paper's: doorways, a mezzanine over 5 m of height, an open forest without
// walls or ceiling.
class OtherWorldsComplete : public ::testing::TestWithParam<std::string> {};

TEST_P(OtherWorldsComplete, WithoutCollisionAndMostOfTheVolumeExplored) {
  const std::string world = GetParam();
  const std::string dir = TempDir("run_other_" + world);
  const CliResult r = RunCli("run --world " + world + " --seed 1 --out " + dir + FixedLatency(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir);
  EXPECT_EQ(s["termination"], "complete") << s.dump();
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
}

INSTANTIATE_TEST_SUITE_P(Builtin, OtherWorldsComplete, ::testing::Values("office", "warehouse", "forest"));

TEST(CliRun, PcdSceneCompletes) {
  // FUEL's pillar scene (shared/scenes) inside its box: a point-cloud world, no walls.
  const std::string dir = TempDir("run_pcd");
  WriteFile(dir + "/fuel.yaml", "name: fuel_pillar\nbounds: {min: [-10, -15, 0], max: [10, 15, 2]}\n"
                                "start: {position: [0, 0, 1], yaw: 0}\npointcloud: {file: " EAAE_SHARED_DIR
                                "/scenes/fuel_pillar.pcd}\n");
  const CliResult r = RunCli("run --world " + dir + "/fuel.yaml --seed 1 --out " + dir + "/out" + FixedLatency(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir + "/out");
  EXPECT_EQ(s["termination"], "complete") << s.dump();
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
}

TEST(CliRun, FixedLatencyIsRepeatableAndConfigRoundTrips) {
  const std::string dir = TempDir("run_repeat");
  WriteFile(dir + "/fixed.yaml", "mission: {decision_latency_s: 0.05, max_time_s: 40}\n");
  const CliResult a = RunCli("run --world pillars --seed 3 --config " + dir + "/fixed.yaml --out " + dir + "/a");
  const CliResult b = RunCli("run --world pillars --seed 3 --config " + dir + "/fixed.yaml --out " + dir + "/b");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  auto sa = Summary(dir + "/a"), sb = Summary(dir + "/b");
  // Everything simulated is identical; only the wall-clock measurements differ.
  for (auto* s : {&sa, &sb}) {
    s->erase("wall_time_s");
    s->erase("real_time_factor");
    s->erase("timing_ms");
  }
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(ReadFile(dir + "/a/timeline.csv"), ReadFile(dir + "/b/timeline.csv"));
  // The written config is accepted back and gives the same flight.
  const CliResult c = RunCli("run --world pillars --config " + dir + "/a/config.yaml --out " + dir + "/c");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(ReadFile(dir + "/a/timeline.csv"), ReadFile(dir + "/c/timeline.csv"));
  EXPECT_EQ(ReadFile(dir + "/a/config.yaml"), ReadFile(dir + "/c/config.yaml"));
}

TEST(CliRun, BadConfigExits2NamingKeyAndLine) {
  const std::string dir = TempDir("run_bad");
  WriteFile(dir + "/unknown.yaml", "mission:\n  max_time_s: 10\n  colour: red\n");
  CliResult r = RunCli("run --world simple --config " + dir + "/unknown.yaml --out " + dir + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown.yaml:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;
  WriteFile(dir + "/range.yaml", "sensor: {range_max_m: -1}\n");
  r = RunCli("run --world simple --config " + dir + "/range.yaml --out " + dir + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("sensor.range_max_m"), std::string::npos) << r.err;
  WriteFile(dir + "/local.yaml", "local_planner:\n  horizon_m: 7\n  knot_interval_s: 0\n");
  r = RunCli("run --world simple --config " + dir + "/local.yaml --out " + dir + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("local_planner.knot_interval_s"), std::string::npos) << r.err;
  WriteFile(dir + "/flag.yaml", "mission: {use_local_planner: sometimes}\n");
  r = RunCli("run --world simple --config " + dir + "/flag.yaml --out " + dir + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("use_local_planner"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/summary.json"));
}

// Starts `eaae run` in its own process, signals it after a while, waits.
int RunAndSignal(const std::string& dir, int sig) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_IGN);  // as a background job inherits it: the run must still stop
    ::execl(EAAE_CLI, EAAE_CLI, "run", "--world", "pillars", "--out", dir.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(CliRun, SigintAndSigtermWriteEveryFileAsInterrupted) {
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string dir = TempDir("run_signal_" + std::to_string(sig));
    EXPECT_EQ(RunAndSignal(dir, sig), 0);
    ExpectOutputs(dir);
    const auto s = Summary(dir);
    EXPECT_EQ(s["termination"], "interrupted");
    EXPECT_LT(s["explore_time_s"].get<double>(), 200.0);
  }
}

}  // namespace
}  // namespace eaae::test
