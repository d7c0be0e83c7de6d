#include <fmt/format.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <functional>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "cli_runner.hpp"
#include "eaae/core/types.hpp"
#include "support/scene_files.hpp"

namespace eaae::test {
namespace {

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(ReadFile(dir + "/summary.json"));
}

// A fixed decision latency, so that a mission's course does not depend on how loaded the test
// machine is (measured latency is exercised by the signal tests and `make demo`).
std::string FixedLatency(const std::string& dir) {
  WriteFile(dir + "/fixed_latency.yaml", "mission: {decision_latency_s: 0.03}\n");
  return " --config " + dir + "/fixed_latency.yaml";
}

// One CSV row's numbers.
std::vector<double> Cells(const std::string& line) {
  std::vector<double> f;
  std::istringstream cells(line);
  std::string cell;
  while (std::getline(cells, cell, ',')) f.push_back(std::stod(cell));
  return f;
}

// Flown after the last gain, s: from the first timeline row whose explored fraction is within
// 0.05 % of the final one to the last row.
double TailAfterLastGain(const std::string& timeline_csv) {
  std::istringstream in(timeline_csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, double>> rows;  // t, explored fraction
  while (std::getline(in, line)) {
    const std::vector<double> f = Cells(line);
    if (f.size() >= 11) rows.emplace_back(f[0], f[10]);
  }
  if (rows.empty()) return 0.0;
  constexpr double kWithin = 0.0005;
  for (const auto& [t, explored] : rows) {
    if (explored >= rows.back().second - kWithin) return rows.back().first - t;
  }
  return 0.0;
}

// How a default mission (seed 1, fixed latency) ends, and the longest tail flown after its last
// gain. The goal is `complete` within 15 s everywhere; where a run falls short, the entry says
// what it does instead (measured at the commit that set it), so that it can only get better.
struct Ending {
  std::string termination{"complete"};
  double max_tail_s{15.0};
  double max_unexplored_m3{0.0};  ///< for `unreachable`: the map's unknown space left
};
Ending ExpectedEnding(const std::string& world, const std::string& policy) {
  // The last goal flies across the room to a small unseen region (an obstacle's unseen face,
  // the floor behind a desk), which it resolves gaining less than 0.05 % of the volume: 17.4 s
  // on office, 18.5 s on pillars under classic (which ignores distance), 19.4 s on warehouse.
  if (world == "pillars" && policy == "classic") return {"complete", 20.0, 0.0};
  if (world == "office") return {"complete", 20.0, 0.0};
  if (world == "warehouse") return {"complete", 22.0, 0.0};
  return {};
}

void ExpectEnding(const nlohmann::json& s, const std::string& dir, const Ending& e) {
  EXPECT_EQ(s["termination"], e.termination) << s.dump();
  ASSERT_TRUE(s.contains("frontier_voxels_left")) << s.dump();
  const double left = s["unexplored_volume_m3"].get<double>();
  EXPECT_GE(left, 0.0) << s.dump();
  // `complete` leaves at most mission.complete_tolerance_fraction of the bounds' volume, which
  // the mission tests hold it to; `unreachable` more, but not more than the entry says.
  if (e.termination == "unreachable") {
    EXPECT_GT(left, 0.0) << s.dump();
    EXPECT_LE(left, e.max_unexplored_m3) << s.dump();
  }
  EXPECT_LE(TailAfterLastGain(ReadFile(dir + "/timeline.csv")), e.max_tail_s) << s.dump();
}

void ExpectExplored(const nlohmann::json& s, const std::string& dir) {
  ExpectEnding(s, dir, Ending{});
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

class MissionEnds : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(MissionEnds, AsExpectedWithoutCollisionAndMostOfTheVolumeExplored) {
  const auto& [world, policy] = GetParam();
  const std::string dir = TempDir("run_" + world + "_" + policy);
  const CliResult r = RunCli("run --world " + world + " --policy " + policy + " --seed 1 --out " +
                             dir + FixedLatency(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectOutputs(dir);
  const auto s = Summary(dir);
  ExpectEnding(s, dir, ExpectedEnding(world, policy));
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.9);
  EXPECT_EQ(s["world"], world);
  EXPECT_EQ(s["policy"], policy);
  EXPECT_GT(s["energy_j"].get<double>(),
            100.0 * s["explore_time_s"].get<double>());  // above hover power
  EXPECT_LT(s["energy_prediction"]["mean_abs_rel_error"].get<double>(), 0.1);
  EXPECT_GT(s["energy_prediction"]["goals_compared"].get<int>(), 5);
  // The steps' timings: a tour only for the tour policies; every decision's own in
  // decisions.json, their median in the summary.
  const auto& timing = s["timing_ms"];
  EXPECT_GT(timing["viewpoints"].get<double>(), 0.0);
  EXPECT_GT(timing["ending_test"].get<double>(), 0.0);  // before every decision
  EXPECT_EQ(timing["tour"].get<double>() > 0.0, policy == "eaae-tour" || policy == "tour");
  const auto decisions = nlohmann::json::parse(ReadFile(dir + "/decisions.json"));
  ASSERT_EQ(decisions.size(), s["decisions"].get<size_t>());
  std::vector<double> total;
  for (const auto& d : decisions) total.push_back(d["timing_ms"]["total"].get<double>());
  std::sort(total.begin(), total.end());
  const double median = total.size() % 2 == 1
                            ? total[total.size() / 2]
                            : 0.5 * (total[total.size() / 2 - 1] + total[total.size() / 2]);
  EXPECT_NEAR(timing["decision_median"].get<double>(), median, 1e-9 * median);
  // Each decision's known voxels only grow, each holding at least its float of log-odds, and
  // the last decision's are at most the end's (explored_fraction of the grid's voxels).
  const double grid = world == "simple" ? 200.0 * 200 * 25 : 220.0 * 220 * 25;
  std::int64_t known = 0;
  for (const auto& d : decisions) {
    const auto k = d["known_voxels"].get<std::int64_t>();
    EXPECT_GE(k, known);
    known = k;
    EXPECT_GE(d["voxel_bytes"].get<std::int64_t>(), 4 * k);
    // Each candidate's planner work: at least one plan asked, and the B-spline step flew at
    // most as many of them as were asked.
    for (const auto& c : d["candidates"]) {
      const auto& w = c["planner"];
      const int tries = w["tries"].get<int>();
      EXPECT_GE(tries, 1);
      EXPECT_GE(w["expansions"].get<int>(), 0);
      EXPECT_GE(w["search_ms"].get<double>(), 0.0);
      EXPECT_GE(w["optimisation_ms"].get<double>(), 0.0);
      EXPECT_LE(w["optimised_search"].get<int>(), tries);
    }
  }
  EXPECT_GT(static_cast<double>(known), 0.5 * grid);
  EXPECT_LE(static_cast<double>(known), s["explored_fraction"].get<double>() * grid + 0.5);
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
    ASSERT_TRUE(std::abs(x) <= half - 0.25 && std::abs(y) <= half - 0.25 && z >= 0.25 && z <= 2.25)
        << line;
    ++rows;
  }
  EXPECT_GT(rows, 100);
}

INSTANTIATE_TEST_SUITE_P(PaperWorlds, MissionEnds,
                         ::testing::Combine(::testing::Values("simple", "pillars"),
                                            ::testing::Values("eaae", "nearest", "classic")));
INSTANTIATE_TEST_SUITE_P(TourPolicies, MissionEnds,
                         ::testing::Combine(::testing::Values("simple", "pillars"),
                                            ::testing::Values("eaae-tour", "tour")));

// Worlds unlike the paper's: doorways, a mezzanine over 5 m of height, an open forest without
// walls or ceiling.
class OtherWorldsEnd : public ::testing::TestWithParam<std::string> {};

TEST_P(OtherWorldsEnd, AsExpectedWithoutCollisionAndMostOfTheVolumeExplored) {
  const std::string world = GetParam();
  const std::string dir = TempDir("run_other_" + world);
  const CliResult r = RunCli("run --world " + world + " --seed 1 --out " + dir + FixedLatency(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir);
  ExpectEnding(s, dir, ExpectedEnding(world, "eaae"));
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
}

INSTANTIATE_TEST_SUITE_P(Builtin, OtherWorldsEnd,
                         ::testing::Values("office", "warehouse", "forest"));

// The example worlds users copy from: a Gazebo SDF world with an included mesh model, and the
// same shelves as meshes in a world file.
TEST(CliRun, ExampleMeshAndSdfWorldsComplete) {
  for (const std::string file : {"examples/sdf_room/room.world", "examples/mesh_room/room.yaml"}) {
    const std::string dir = TempDir("run_example_" + std::to_string(file.size()));
    const CliResult r = RunCli("run --world " + std::string(EAAE_SOURCE_DIR) + "/" + file +
                               " --seed 1 --no-picture --out " + dir + FixedLatency(dir));
    ASSERT_EQ(r.status, 0) << file << ": " << r.err;
    const auto s = Summary(dir);
    ExpectExplored(s, dir);
    EXPECT_EQ(s["collisions"], 0) << file;
    EXPECT_GE(s["explored_fraction"].get<double>(), 0.85) << file;
  }
}

TEST(CliRun, PcdSceneCompletesWithItsHollowPillarsGivenUp) {
  // A point-cloud world made here: six pillars sampled on their mantles (binary PCD), no walls.
  // The pillars are hollow: rays slip between the mantle's voxels into the widest, so the map
  // shows unknown space there the body would fit in. Goals look at it from outside, it stays
  // unknown, and once given up on it is not what is left to explore: the world is explored.
  const std::string dir = TempDir("run_pcd");
  const std::vector<SampledPillar> pillars = {{Vec3(3, 0, 0), 0.4},    {Vec3(-3, 1, 0), 0.4},
                                              {Vec3(0, -3.5, 0), 0.3}, {Vec3(1, 3, 0), 0.5},
                                              {Vec3(-3, -3, 0), 0.4},  {Vec3(4, -4, 0), 0.3}};
  WritePcd(dir + "/pillars.pcd", SamplePillars(pillars, 0.03), PcdEncoding::kBinary);
  WriteFile(dir + "/pcd.yaml",
            "name: pcd_pillars\nbounds: {min: [-6, -6, 0], max: [6, 6, 2]}\n"
            "start: {position: [0, 0, 1], yaw: 0}\npointcloud: {file: pillars.pcd}\n");
  const CliResult r =
      RunCli("run --world " + dir + "/pcd.yaml --seed 1 --out " + dir + "/out" + FixedLatency(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir + "/out");
  ExpectEnding(s, dir + "/out", Ending{});
  EXPECT_GT(s["frontier_voxels_left"].get<int>(), 0) << s.dump();  // the pillars' insides
  // The insides are pockets (no way in for the body through known free space), not space
  // given up on.
  EXPECT_EQ(s["given_up_volume_m3"].get<double>(), 0.0) << s.dump();
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.85);
}

TEST(CliRun, ACompleteMissionSaysWhatItGaveUpOn) {
  // make reproduce's office flight of eaae, seed 1: two goals looked at a room's frontier through
  // its doorway without seeing in, and the mission ended complete at 90.5 % explored. The
  // summary and the run line give the explorable volume beside that frontier; it is unknown
  // space, so at most the unknown part of the bounds (16 x 12 x 2.5 m).
  const std::string dir = TempDir("run_given_up");
  const CliResult r =
      RunCli("run --world office --policy eaae --seed 1 --no-picture --config " +
             std::string(EAAE_SOURCE_DIR) + "/config/experiments.yaml --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir);
  EXPECT_EQ(s["termination"], "complete");
  EXPECT_EQ(s["unexplored_volume_m3"].get<double>(), 0.0);
  const double given_up = s["given_up_volume_m3"].get<double>();
  EXPECT_GT(given_up, 10.0) << s.dump();  // 39.2 m^3 at the commit that added it
  EXPECT_LE(given_up, (1.0 - s["explored_fraction"].get<double>()) * 16.0 * 12.0 * 2.5);
  EXPECT_NE(r.out.find(" m^3 given up"), std::string::npos) << r.out;
}

TEST(CliDecide, ARunReplayedToItsDecisionNIsDecisionsJsonsEntryN) {
  const std::string dir = TempDir("decide_run");
  WriteFile(dir + "/c.yaml", "mission: {decision_latency_s: 0.03, max_time_s: 60}\n");
  ASSERT_EQ(RunCli("run --world pillars --seed 1 --no-picture --config " + dir + "/c.yaml --out " +
                   dir + "/r")
                .status,
            0);
  const auto decisions = nlohmann::json::parse(ReadFile(dir + "/r/decisions.json"));
  const int n = static_cast<int>(decisions.size());
  ASSERT_GT(n, 10);
  for (const int k : {0, n / 2, n - 1}) {
    SCOPED_TRACE(k);
    const CliResult r = RunCli(fmt::format("decide --run {}/r --at {} --json", dir, k));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto got = nlohmann::json::parse(r.out);
    const auto& want = decisions[static_cast<size_t>(k)];
    EXPECT_EQ(got["t"], want["t"]);
    EXPECT_EQ(got["status"], want["status"]);
    EXPECT_EQ(got["chosen"], want["chosen"]);
    ASSERT_EQ(got["candidates"].size(), want["candidates"].size());
    for (size_t i = 0; i < want["candidates"].size(); ++i) {
      const auto &a = got["candidates"][i], &b = want["candidates"][i];
      EXPECT_EQ(a["status"], b["status"]) << i;
      EXPECT_EQ(a["cluster_size"], b["cluster_size"]) << i;
      if (b["usable"].get<bool>()) {
        const double e = b["predicted_energy_j"].get<double>();
        EXPECT_NEAR(a["predicted_energy_j"].get<double>(), e, 1e-9 * e) << i;
      }
    }
  }
  // Past the last decision, and a folder that is not a run: exit 2, one line naming them.
  const CliResult past = RunCli(fmt::format("decide --run {}/r --at {}", dir, n));
  EXPECT_EQ(past.status, 2);
  EXPECT_NE(past.err.find("--at"), std::string::npos) << past.err;
  const CliResult none = RunCli("decide --run " + dir + " --at 0");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("config.yaml"), std::string::npos) << none.err;
}

TEST(CliRun, FixedLatencyIsRepeatableAndConfigRoundTrips) {
  const std::string dir = TempDir("run_repeat");
  WriteFile(dir + "/fixed.yaml", "mission: {decision_latency_s: 0.05, max_time_s: 40}\n");
  const CliResult a =
      RunCli("run --world pillars --seed 3 --config " + dir + "/fixed.yaml --out " + dir + "/a");
  const CliResult b =
      RunCli("run --world pillars --seed 3 --config " + dir + "/fixed.yaml --out " + dir + "/b");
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
  const CliResult c =
      RunCli("run --world pillars --config " + dir + "/a/config.yaml --out " + dir + "/c");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(ReadFile(dir + "/a/timeline.csv"), ReadFile(dir + "/c/timeline.csv"));
  EXPECT_EQ(ReadFile(dir + "/a/config.yaml"), ReadFile(dir + "/c/config.yaml"));
}

// --threads sets every parallel stage's threads, and the flight is the same for any count.
TEST(CliRun, AnyThreadCountFliesTheSameMission) {
  const std::string dir = TempDir("run_threads");
  WriteFile(dir + "/fixed.yaml", "mission: {decision_latency_s: 0.05, max_time_s: 30}\n");
  const std::string base =
      "run --world pillars --seed 2 --no-picture --config " + dir + "/fixed.yaml";
  const CliResult one = RunCli(base + " --threads 1 --out " + dir + "/one");
  const CliResult three = RunCli(base + " --threads 3 --out " + dir + "/three");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(three.status, 0) << three.err;
  EXPECT_EQ(ReadFile(dir + "/one/timeline.csv"), ReadFile(dir + "/three/timeline.csv"));
  const std::string config = ReadFile(dir + "/one/config.yaml");
  for (const char* section : {"sensor:", "map:", "exploration:"}) {
    const size_t at = config.find(std::string("\n") + section);
    ASSERT_NE(at, std::string::npos) << section;
    const size_t threads = config.find("threads: ", at);
    ASSERT_NE(threads, std::string::npos) << section;
    EXPECT_EQ(config.substr(threads, 10), "threads: 1") << section;
  }
  const CliResult bad = RunCli(base + " --threads 0 --out " + dir + "/bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--threads"), std::string::npos) << bad.err;
}

// Every field of every section at a value other than its default: the run uses each, and its
// DIR/config.yaml gives each back, with no field missing and none added.
TEST(CliRun, EveryParameterRoundTripsThroughConfigYaml) {
  const std::string dir = TempDir("run_every_param");
  const std::string every = R"(policy: nearest
seed: 7
sensor: {width: 120, height: 90, hfov_rad: 1.1, range_min_m: 0.4, range_max_m: 4.5, rate_hz: 20,
         depth_noise_k: 0.001, dropout_probability: 0.05, spurious_points_per_frame: 3,
         offset_m: [0.05, 0.01, 0.02], pitch_rad: 0.05, threads: 1}
map: {resolution_m: 0.15, backend: octomap, max_voxels: 1e8, threads: 1}
esdf: {max_distance_m: 1.5}
simulation: {physics_dt_s: 0.002, control_rate_hz: 250, energy_dt_s: 0.04}
exploration: {top_k: 4, min_cluster_size: 12, viewpoints_per_candidate: 2, threads: 1,
              feasibility_radius_m: 0.35, samples_per_ring: 6, max_scored_points: 30,
              lloyd_iterations: 10, clearance_margin_m: 0.18, incremental_clusters: true,
              look_at_refused_clusters: false,
              tour_max_nodes: 20, tour_exact_up_to: 8, tour_restarts: 6, tour_grid_m: 0.25,
              tour_max_expansions: 2000, tour_search_weight: 1.2, tour_path_max_age: 4,
              tour_join_paths: false, speed_variants_mps: [1.5, 2.5, 0]}
planner: {max_speed_mps: 3.0, max_acc_mps2: 3.0, max_yaw_rate_radps: 1.2, primitive_duration_s: 0.5,
          time_weight: 8, risk_weight: 3, heuristic_weight: 4, safe_distance_m: 0.7,
          closed_set_resolution_m: 0.25, goal_tolerance_m: 0.35, max_expansions: 20000,
          timeout_ms: 900, check_dt_s: 0.04, max_refinements: 12, lattice_step_m: 0.15,
          stop_and_go_fallback: true, optimise_search: false}
mission: {max_time_s: 8, stuck_time_s: 50, stuck_min_gain: 2e-4, goal_tolerance_m: 0.35,
          goal_overrun_s: 1.5, cluster_seen_fraction: 0.75, seen_check_period_s: 0.4,
          safety_check_period_s: 0.12, path_check_dt_s: 0.04, decision_latency_s: 0.04,
          decision_budget_ms: 120, decision_deadline_ms: 230,
          latency_spike_probability: 0.1, latency_spike_s: 0.2, use_local_planner: false,
          local_replan_period_s: 0.3, max_replans_per_goal: 2, max_failed_decisions: 5,
          vehicle_free_radius_m: 0.9, timeline_dt_s: 0.2, global_planner: kinodynamic,
          local_planner: bspline, sorties: 2, battery_swap_s: 60, landing_speed_mps: 0.4,
          touchdown_height_m: 0.29, complete_tolerance_fraction: 1e-3,
          retire_unexplorable_clusters: auto, uavs: 2, uav_spacing_m: 1.5,
          uav_separation_m: 1.2, team_assignment: claims, assignment_cell_m: 4,
          fail_uav: 2, fail_at_s: 5, fail_announced: false}
link: {range_m: 40, bandwidth_Bps: 2e6, latency_s: 0.05, drop_probability: 0.01}
battery: {enabled: true, capacity_j: 50000, reserve_fraction: 0.25, avionics_power_w: 12,
          cell_count: 6, cell_resistance_ohm: 0.008, safety_margin: 0.1, home_check_period_s: 1.5,
          critical_fraction: 0.05,
          meter: {rate_hz: 100, voltage_noise_v: 0.01, current_noise_a: 0.05}}
plant: {wind_W_mps: [0.5, -0.3, 0], payload_kg: 0.05, turbulence: light, thrust_map_scale: 1.05,
        motor_efficiency_factor: 0.95,
        turbulence_sigma_mps: [0.3, 0.3, 0.1], turbulence_min_airspeed_mps: 1.5,
        turbulence_step_s: 0.02, wind_profile: power, wind_reference_height_m: 5,
        wind_profile_exponent: 0.2, wind_roughness_m: 0.05, wind_zone_blend_m: 0.3,
        gust_amplitude_mps: 1.2, gust_length_m: 6, gust_mean_interval_s: 20,
        payload_events: [{t_s: 30, delta_kg: -0.02}],
        rotor: {model: momentum, radius_m: 0.07, blade_count: 2, chord_m: 0.015,
                lift_slope_per_rad: 5.5, profile_drag_coefficient: 0.015,
                induced_power_factor: 1.2, air_density_kgpm3: 1.2},
        cells: {enabled: true, series: 6, capacity_ah: 3.0, r0_ohm: 0.008, r1_ohm: 0.004,
                c1_f: 2500, cutoff_v: 3.4, capacity_factor: 0.9, resistance_factor: 1.2},
        imu: {rate_hz: 250, accel_noise_density: 0.002, gyro_noise_density: 0.0002,
              accel_bias_random_walk: 0.001, gyro_bias_random_walk: 0.0001},
        state_estimate: {position_sigma_m: 0.01, position_tau_s: 20, velocity_sigma_mps: 0.01,
                         velocity_tau_s: 4, yaw_sigma_rad: 0.005, yaw_tau_s: 50}}
estimation: {enabled: true, mass_prior_sigma_kg: 0.2, wind_prior_sigma_mps: 2,
             mass_walk_kg_per_sqrt_s: 0.03, wind_walk_mps_per_sqrt_s: 0.4,
             vertical_wind_sigma_mps: 0.4, vertical_wind_tau_s: 3,
             specific_force_sigma_mps2: 0.8, budget_sigmas: 1.5,
             calibration: {model: scale, forgetting: 0.95, scale_prior_sigma: 0.2, goal_noise: 0.08,
                           min_goals: 4, settle_s: 5},
             pack: {enabled: false, cutoff_v: 3.4, r1_ohm: 0.006, c1_f: 2500,
                    soc_prior_sigma: 0.04, capacity_prior_sigma: 0.2,
                    resistance_prior_sigma: 0.4, voltage_sigma_v: 0.04, current_sigma_a: 0.3,
                    capacity_walk_per_sqrt_s: 0.0002, resistance_walk_per_sqrt_s: 0.002,
                    load_tau_s: 20},
             wind_map: {cell_m: 5, age_tau_s: 100, fill_tau_s: 2},
             clearance: {enabled: false, window_s: 5, sigmas: 2, max_m: 0.4}}
local_planner: {horizon_m: 6, knot_interval_s: 0.2, smoothness_weight: 2, collision_weight: 40,
                feasibility_weight: 12, fidelity_weight: 3, safe_distance_m: 0.6,
                max_iterations: 50, max_reallocations: 2, check_dt_s: 0.04}
)";
  // Registry names with a single registered entry cannot differ from their default.
  const std::set<std::string> single_choice = {"mission.global_planner", "mission.local_planner"};
  WriteFile(dir + "/every.yaml", every);
  const CliResult defaults = RunCli("config");
  ASSERT_EQ(defaults.status, 0) << defaults.err;
  const CliResult r = RunCli("run --world simple --no-picture --config " + dir +
                             "/every.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  // A team of two (mission.uavs): the team's config.yaml, and its first UAV's the same.
  EXPECT_EQ(ReadFile(dir + "/out/config.yaml"), ReadFile(dir + "/out/uav1/config.yaml"));
  // The team's summary: its results.csv row first, then a line per UAV (UAV 2 failed at 5 s).
  const auto team = Summary(dir + "/out");
  EXPECT_EQ(team["uavs"], 2);
  ASSERT_EQ(team["per_uav"].size(), 2u);
  EXPECT_EQ(team["per_uav"][1]["termination"], "failed");
  EXPECT_NEAR(team["per_uav"][1]["explore_time_s"].get<double>(), 5.0, 0.06);
  EXPECT_EQ(Summary(dir + "/out/uav2")["termination"], "failed");
  for (const char* key : {"world", "policy", "seed", "termination", "explore_time_s", "energy_j",
                          "mean_power_w", "explored_fraction", "collisions", "decisions"}) {
    EXPECT_TRUE(team.contains(key)) << key;
  }
  const YAML::Node given = YAML::Load(every), written = YAML::LoadFile(dir + "/out/config.yaml"),
                   base = YAML::Load(defaults.out);
  auto same = [](const YAML::Node& a, const YAML::Node& b) {
    if (a.IsSequence()) {
      if (!b.IsSequence() || a.size() != b.size()) return false;
      for (size_t i = 0; i < a.size(); ++i) {
        if (a[i].as<double>() != b[i].as<double>()) return false;
      }
      return true;
    }
    double x = 0.0, y = 0.0;
    if (YAML::convert<double>::decode(a, x) && YAML::convert<double>::decode(b, y)) return x == y;
    return a.Scalar() == b.Scalar();
  };
  for (const auto& section : written) {
    const std::string name = section.first.Scalar();
    if (name == "quadrotor") continue;  // a whole quadrotor file, tested with its own format
    ASSERT_TRUE(given[name]) << "section " << name << " is written but not set by the test";
    if (!section.second.IsMap()) {
      EXPECT_TRUE(same(given[name], section.second)) << name;
      EXPECT_FALSE(same(base[name], section.second)) << name << " is at its default";
      continue;
    }
    // Every key of the section, and of the sections nested in it (plant.cells).
    std::function<void(const std::string&, const YAML::Node&, const YAML::Node&, const YAML::Node&)>
        check = [&](const std::string& path, const YAML::Node& set, const YAML::Node& out,
                    const YAML::Node& def) {
          size_t keys = 0;
          for (const auto& kv : out) {
            const std::string key = path + "." + kv.first.Scalar();
            ++keys;
            const YAML::Node in = set[kv.first.Scalar()];
            ASSERT_TRUE(in) << key << " is written but not set by the test";
            if (kv.second.IsMap()) {
              check(key, in, kv.second, def[kv.first.Scalar()]);
              continue;
            }
            if (kv.second.IsSequence() && kv.second.size() > 0 && kv.second[0].IsMap()) {
              // A list of maps (plant.payload_events): every key set is written back as set;
              // the default list is empty.
              ASSERT_EQ(in.size(), kv.second.size()) << key;
              for (size_t i = 0; i < in.size(); ++i) {
                for (const auto& field : in[i]) {
                  EXPECT_TRUE(same(field.second, kv.second[i][field.first.Scalar()]))
                      << key << "[" << i << "]." << field.first.Scalar();
                }
              }
              EXPECT_EQ(def[kv.first.Scalar()].size(), 0u) << key;
              continue;
            }
            EXPECT_TRUE(same(in, kv.second)) << key << ": set " << in << ", written " << kv.second;
            if (!single_choice.count(key)) {
              EXPECT_FALSE(same(def[kv.first.Scalar()], kv.second)) << key << " is at its default";
            }
          }
          EXPECT_EQ(keys, set.size()) << "section " << path << " lost a key";
        };
    check(name, given[name], section.second, base[name]);
  }
}

// A battery too small for the room: the mission takes its way home in time, lands within
// 0.5 m of the start with the reserve left and not much more (the battery was used, not
// wasted), and the state of charge in the timeline only falls.
// The plant's pack at 5 % of its capacity, the battery budget off (the UAV does not know): the
// mission ends battery_depleted when the voltage under load reaches the 4 x 3.3 V cut-off, at
// the time the charge drawn says (the charge at cut-off is what the chart leaves, a few per cent),
// and the timeline carries the pack's voltage, current and charge.
TEST(CliRunPlant, APackThatCutsOffInFlightEndsTheMissionBatteryDepleted) {
  const std::string dir = TempDir("run_pack");
  WriteFile(dir + "/p.yaml",
            "mission: {decision_latency_s: 0.05}\n"
            "plant: {cells: {enabled: true, capacity_factor: 0.05}}\n");
  const CliResult r = RunCli("run --world simple --seed 1 --no-picture --config " + dir +
                             "/p.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir + "/out");
  EXPECT_EQ(s["termination"], "battery_depleted") << s.dump();
  EXPECT_TRUE(s["pack"]["cut_off"].get<bool>());
  EXPECT_NEAR(s["pack"]["min_voltage_v"].get<double>(), 13.2, 0.05);
  // 5 % of 1.8 Ah is 324 C; at about 8 A that is about 40 s, less what the cut-off leaves.
  const double drawn_ah = s["pack"]["drawn_ah"].get<double>();
  EXPECT_GT(drawn_ah, 0.85 * 0.09);
  EXPECT_LT(drawn_ah, 0.09);
  const double t = s["explore_time_s"].get<double>();
  EXPECT_GT(t, 25.0);
  EXPECT_LT(t, 45.0);
  const std::string timeline = ReadFile(dir + "/out/timeline.csv");
  EXPECT_EQ(
      timeline.rfind(
          "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,voltage,current,soc_charge,"
          "model_power_w\n",
          0),
      0u);
}

// In wind the timeline gives the plant's wind at the UAV and its airspeed, and the summary the
// prediction's signed mean error and its 95th percentile, which goals.csv gives again.
// A world with a calm room (sheltered) beside a yard with its own wind, in a plant with wind
// and gusts: the timeline's wind is nil deep in the room and the yard's, gusts on top, deep in
// the yard.
TEST(CliRunPlant, WindZonesOfAWorldFileShelterARoomAndBlowInAYard) {
  const std::string dir = TempDir("run_wind_zones");
  WriteFile(dir + "/yard.yaml",
            "bounds: {min: [-5, -5, 0], max: [5, 5, 2.5]}\nenclosed: true\n"
            "start: {position: [-2, 0, 1], yaw: 0}\n"
            "obstacles:\n  - {type: box, center: [0, 2.5, 1.25], size: [0.2, 5, 2.5]}\n"
            "wind_zones:\n  - {min: [-6, -6, -1], max: [0, 6, 4], sheltered: true}\n"
            "  - {min: [0, -6, -1], max: [6, 6, 4], wind: [0, 2, 0]}\n");
  WriteFile(dir + "/w.yaml",
            "mission: {decision_latency_s: 0.03}\nplant: {wind_W_mps: [3, 0, 0], "
            "gust_amplitude_mps: 1.5, gust_mean_interval_s: 4, gust_length_m: 3}\n");
  const CliResult r = RunCli("run --world " + dir + "/yard.yaml --seed 1 --no-picture " +
                             "--max-time 40 --config " + dir + "/w.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream timeline(ReadFile(dir + "/out/timeline.csv"));
  std::string line;
  std::getline(timeline, line);
  ASSERT_NE(line.find(",wind_x,wind_y,wind_z,airspeed"), std::string::npos) << line;
  int calm = 0, yard = 0, gusts = 0;
  const double blend_m = 0.5;  // the plant's default wind_zone_blend_m
  while (std::getline(timeline, line)) {
    const std::vector<double> f = Cells(line);
    ASSERT_EQ(f.size(), 16u) << line;  // and the model's power
    const Vec3 wind(f[11], f[12], f[13]);
    if (f[1] < -blend_m) {
      EXPECT_EQ(wind, Vec3::Zero()) << line;
      ++calm;
    } else if (f[1] > blend_m) {
      EXPECT_GE(wind.y(), 2.0 - 1e-4) << line;  // the yard's wind and a gust along it
      EXPECT_LE((wind - Vec3(0, 2, 0)).norm(), 1.5 + 1e-4) << line;
      gusts += wind.y() > 2.1 ? 1 : 0;
      ++yard;
    }
  }
  EXPECT_GT(calm, 50);
  EXPECT_GT(yard, 50);
  EXPECT_GT(gusts, 5);
}

// Payload events: a pick-up on reaching a place (the start, so at once) and a drop at a time;
// the timeline's mass follows both, and a defective event is refused naming its line.
TEST(CliRunPlant, PayloadEventsChangeTheTrueMassAtTheirTimeAndPlace) {
  const std::string dir = TempDir("run_payload_events");
  WriteFile(dir + "/p.yaml",
            "mission: {decision_latency_s: 0.03}\nplant:\n  payload_kg: 0.15\n"
            "  payload_events:\n    - {t_s: 10, delta_kg: -0.1}\n"
            "    - {at_W: [0, 0, 1], radius_m: 0.3, delta_kg: 0.05}\n");
  const CliResult r = RunCli("run --world pillars --seed 1 --no-picture --max-time 20 --config " +
                             dir + "/p.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream timeline(ReadFile(dir + "/out/timeline.csv"));
  std::string line;
  std::getline(timeline, line);
  ASSERT_EQ(line, "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,mass_kg,model_power_w");
  const double model_kg = 0.752;  // the reference quadrotor's mass
  int before = 0, after = 0;
  while (std::getline(timeline, line)) {
    double t = 0.0, mass = 0.0;
    ASSERT_EQ(std::sscanf(line.c_str(),
                          "%lf,%*[^,],%*[^,],%*[^,],%*[^,],%*[^,],%*[^,],%*[^,],"
                          "%*[^,],%*[^,],%*[^,],%lf",
                          &t, &mass),
              2)
        << line;
    // The drop happens in the physics step that starts at 10 s; the row at 10 s precedes it.
    if (std::abs(t - 10.0) < 0.002) continue;
    const double expected = model_kg + 0.15 + 0.05 + (t > 10.0 ? -0.1 : 0.0);
    EXPECT_NEAR(mass, expected, 1e-9) << line;
    (t < 10.0 ? before : after) += 1;
  }
  EXPECT_GT(before, 90);
  EXPECT_GT(after, 90);
  // Both triggers, or none: exit 2 naming the file and the event's line.
  WriteFile(dir + "/bad.yaml",
            "plant:\n  payload_events:\n    - {t_s: 5, at_W: [1, 0, 1], radius_m: 1, "
            "delta_kg: 0.1}\n");
  const CliResult bad = RunCli("run --world pillars --max-time 5 --config " + dir +
                               "/bad.yaml --out " + dir + "/bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.yaml:3"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad/timeline.csv"));
}

// A quadrotor section (a whole quadrotor file): the default one with the integral term, which
// holds station in a steady wind and the height of a lighter vehicle.
std::string QuadrotorWithIntegralTerm() {
  const CliResult defaults = RunCli("config");
  EXPECT_EQ(defaults.status, 0) << defaults.err;
  YAML::Node quad;
  quad["quadrotor"] = YAML::Load(defaults.out)["quadrotor"];
  quad["quadrotor"]["controller"]["ki_acc"] = 2.0;
  YAML::Emitter out;
  out << quad;
  return out.c_str();
}

// What the UAV estimates in flight: a drop of 30 % of the mass in a steady 3 m/s wind (the
// integral term holds the lighter vehicle's height): the timeline's mass estimate is within 5 %
// of the new mass within 5 s of the drop and stays there, and the wind estimate is within
// 0.2 m/s of the wind after the first 5 s (the 5 s after the drop aside). A position estimate with
// an error of 5 cm sd (Gauss-Markov, 1 s) is written beside the truth, and its error has that sd.
TEST(CliRunPlant, MassAndWindEstimatesFollowTheTruthAndTheStateEstimateHasItsError) {
  const std::string dir = TempDir("run_estimation");
  const double model_kg = 0.752, after_kg = 0.7 * model_kg;
  WriteFile(dir + "/p.yaml",
            fmt::format("mission: {{decision_latency_s: 0.03}}\nestimation: {{enabled: true}}\n"
                        "{}\n"
                        "plant:\n  wind_W_mps: [3, 1, 0]\n"
                        "  payload_events: [{{t_s: 20, delta_kg: {}}}]\n"
                        "  imu: {{accel_noise_density: 0.002, gyro_noise_density: 0.00017}}\n"
                        "  state_estimate: {{position_sigma_m: 0.05, position_tau_s: 1}}\n",
                        QuadrotorWithIntegralTerm(), after_kg - model_kg));
  const CliResult r = RunCli("run --world pillars --seed 1 --no-picture --max-time 60 --config " +
                             dir + "/p.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string timeline = ReadFile(dir + "/out/timeline.csv");
  std::istringstream in(timeline);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line,
            "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,wind_x,wind_y,wind_z,"
            "airspeed,mass_kg,model_power_w,x_estimate,y_estimate,z_estimate,mass_estimate_kg,"
            "wind_estimate_x,wind_estimate_y,wind_estimate_z,clearance_margin_m");
  double first_within_s = -1.0, se = 0.0, see = 0.0;
  int n = 0, left_after = 0;
  while (std::getline(in, line)) {
    const std::vector<double> f = Cells(line);
    ASSERT_EQ(f.size(), 25u) << line;
    const double t = f[0], mass = f[15], mass_estimate = f[20];
    const double ex = f[17] - f[1];
    se += ex, see += ex * ex, ++n;
    // The wind after the first 5 s, but for the 5 s after the drop (a vertical gust explains
    // part of the jump at first).
    if (t > 5.0 && (t <= 20.0 || t > 25.0)) {
      EXPECT_NEAR(f[21], 3.0, 0.2) << line;
      EXPECT_NEAR(f[22], 1.0, 0.2) << line;
    }
    if (t <= 20.0) {
      if (t > 5.0) {
        EXPECT_NEAR(mass_estimate, model_kg, 0.05 * model_kg) << line;
      }
      continue;
    }
    EXPECT_NEAR(mass, after_kg, 1e-9) << line;
    const bool within = std::abs(mass_estimate - after_kg) <= 0.05 * after_kg;
    if (within && first_within_s < 0.0) first_within_s = t;
    if (!within && first_within_s >= 0.0) ++left_after;
  }
  ASSERT_GT(first_within_s, 20.0);
  EXPECT_LE(first_within_s - 20.0, 5.0);
  EXPECT_EQ(left_after, 0);
  // 60 s of a 1 s Gauss-Markov error at 10 Hz rows: the sample sd is within about 10 %.
  EXPECT_NEAR(std::sqrt(see / n - (se / n) * (se / n)), 0.05, 0.015);
  const auto s = Summary(dir + "/out");
  EXPECT_EQ(s["collisions"], 0);
}

// Predictions flown in the estimated wind with the estimated mass: a payload of 0.15 kg (20 % of
// the model's mass) and a steady 3 m/s wind on pillars. Trusting the model, every goal's
// prediction falls short by about the payload's share of the hover power (plant study (a):
// -21 %); estimating, within 2 % (mean absolute), and the calibration, left out for the filter's
// first 10 s, stays within 5 % of 1.
TEST(CliRunPlant, PredictionsFlyInTheEstimatedWindWithTheEstimatedMass) {
  const std::string dir = TempDir("run_estimated_predictions");
  const std::string plant = "plant: {payload_kg: 0.15, wind_W_mps: [3, 0, 0]}\n" +
                            QuadrotorWithIntegralTerm() + "\nmission: {decision_latency_s: 0.03}\n";
  WriteFile(dir + "/off.yaml", plant);
  WriteFile(dir + "/on.yaml", plant + "estimation: {enabled: true}\n");
  for (const std::string c : {"off", "on"}) {
    const CliResult r = RunCli("run --world pillars --seed 1 --no-picture --max-time 60 --config " +
                               dir + "/" + c + ".yaml --out " + dir + "/" + c);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const auto off = Summary(dir + "/off")["energy_prediction"];
  const auto on = Summary(dir + "/on")["energy_prediction"];
  ASSERT_GT(off["goals_compared"].get<int>(), 10);
  ASSERT_GT(on["goals_compared"].get<int>(), 10);
  EXPECT_LT(off["mean_rel_error"].get<double>(), -0.15) << off.dump();
  EXPECT_FALSE(off.contains("calibration"));
  EXPECT_LT(on["mean_abs_rel_error"].get<double>(), 0.02) << on.dump();
  const auto& cal = on["calibration"];
  EXPECT_GT(cal["after"]["goals_compared"].get<int>(), 10) << on.dump();
  EXPECT_NEAR(cal["scale"].get<double>(), 1.0, 0.05) << on.dump();
  EXPECT_LT(cal["after"]["mean_abs_rel_error"].get<double>(), 0.02) << on.dump();
}

// Beside the plant's power the timeline has the model's (the planner's prediction flown along
// the same reference from each goal's start); with cells, energy_prediction compares each goal's
// prediction with the energy the pack metered. Motors 20 % less efficient than the model says
// and 10 W of avionics: the rotors are the model's, so the model's power is the plant's, and
// the prediction (P + 10 W) falls short of the metered P / 0.8 + 10 W by about
// (P + 10) / (P / 0.8 + 10) - 1.
TEST(CliRunPlant, TheModelsPowerAndTheMeteredEnergyStandBesideThePlants) {
  const std::string dir = TempDir("run_model_power");
  WriteFile(dir + "/p.yaml",
            "mission: {decision_latency_s: 0.03}\nbattery: {avionics_power_w: 10}\n"
            "plant: {motor_efficiency_factor: 0.8, cells: {enabled: true}}\n");
  const CliResult r = RunCli("run --world pillars --seed 1 --no-picture --max-time 40 --config " +
                             dir + "/p.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream timeline(ReadFile(dir + "/out/timeline.csv"));
  std::string line;
  std::getline(timeline, line);
  ASSERT_EQ(line,
            "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,voltage,current,soc_charge,"
            "model_power_w");
  double plant_sum = 0.0, model_sum = 0.0;
  while (std::getline(timeline, line)) {
    const std::vector<double> f = Cells(line);
    ASSERT_EQ(f.size(), 15u) << line;
    plant_sum += f[8];
    model_sum += f[14];
  }
  EXPECT_NEAR(model_sum, plant_sum, 0.01 * plant_sum);
  const auto s = Summary(dir + "/out");
  const auto& metered = s["energy_prediction"]["metered"];
  ASSERT_GT(metered["goals_compared"].get<int>(), 5) << s.dump();
  const double p_w = s["mean_power_w"].get<double>();
  const double expected = (p_w + 10.0) / (p_w / 0.8 + 10.0) - 1.0;  // about -0.19
  EXPECT_NEAR(metered["mean_rel_error"].get<double>(), expected, 0.01) << metered.dump();
  EXPECT_NEAR(metered["mean_abs_rel_error"].get<double>(), -expected, 0.01) << metered.dump();
  // The rotors' own comparison stays the model's.
  EXPECT_LT(s["energy_prediction"]["mean_abs_rel_error"].get<double>(), 0.01) << s.dump();
  // With the model as the plant, neither is there.
  const CliResult d =
      RunCli("run --world pillars --seed 1 --no-picture --max-time 5 --out " + dir + "/default");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(ReadFile(dir + "/default/timeline.csv").find("model_power_w"), std::string::npos);
  EXPECT_FALSE(Summary(dir + "/default")["energy_prediction"].contains("metered"));
}

TEST(CliRunPlant, AWindyMissionWritesTheWindAndThePredictionsErrors) {
  const std::string dir = TempDir("run_wind");
  WriteFile(dir + "/w.yaml",
            "mission: {decision_latency_s: 0.03}\nplant: {wind_W_mps: [3, -1, 0]}\n");
  const CliResult r = RunCli("run --world pillars --seed 1 --no-picture --max-time 30 --config " +
                             dir + "/w.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream timeline(ReadFile(dir + "/out/timeline.csv"));
  std::string line;
  std::getline(timeline, line);
  ASSERT_EQ(line,
            "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,wind_x,wind_y,wind_z,airspeed,"
            "model_power_w");
  int rows = 0;
  while (std::getline(timeline, line)) {
    const std::vector<double> f = Cells(line);
    ASSERT_EQ(f.size(), 16u) << line;  // and the model's power
    EXPECT_EQ(f[11], 3.0);             // a steady wind
    EXPECT_EQ(f[12], -1.0);
    const Vec3 air = Vec3(f[5], f[6], f[7]) - Vec3(f[11], f[12], f[13]);
    EXPECT_NEAR(f[14], air.norm(), 2e-4) << line;  // as written, to 4 decimals
    ++rows;
  }
  EXPECT_GT(rows, 100);
  // The comparison over the goals flown for a second or more, from goals.csv.
  std::istringstream goals(ReadFile(dir + "/out/goals.csv"));
  std::getline(goals, line);
  std::vector<double> errors;
  while (std::getline(goals, line)) {
    const std::vector<double> f = Cells(line);
    // Compared goals (a second or more flown) carry the prediction of the part flown.
    if (f[10] <= 0.0 || f[9] <= 0.0) continue;
    errors.push_back((f[10] - f[9]) / f[9]);  // predicted_flown_j against executed_j
  }
  ASSERT_GE(errors.size(), 5u);
  double mean = 0.0;
  std::vector<double> abs_errors;
  for (double e : errors) mean += e / static_cast<double>(errors.size());
  for (double e : errors) abs_errors.push_back(std::abs(e));
  std::sort(abs_errors.begin(), abs_errors.end());
  const double p95 =
      abs_errors[static_cast<size_t>(std::ceil(0.95 * static_cast<double>(errors.size()))) - 1];
  const auto e = Summary(dir + "/out")["energy_prediction"];
  EXPECT_EQ(e["goals_compared"].get<size_t>(), errors.size());
  EXPECT_NEAR(e["mean_rel_error"].get<double>(), mean, 1e-4);
  EXPECT_NEAR(e["p95_abs_rel_error"].get<double>(), p95, 1e-4);
  EXPECT_LE(std::abs(mean), e["mean_abs_rel_error"].get<double>() + 1e-12);
}

// The budget counts the energy from the power module's readings: at 50 Hz with noise it still
// brings the UAV home with the reserve, and its count ends within half a per cent of charge of
// the plant's pack (the truth, in summary.json only); with the ideal meter the two are one.
TEST(CliRunBattery, ABudgetReadingANoisyFiftyHertzMeterStillLandsWithTheReserve) {
  const std::string dir = TempDir("run_battery_meter");
  WriteFile(dir + "/b.yaml",
            "mission: {decision_latency_s: 0.05}\nbattery: {enabled: true, capacity_j: 20000, "
            "meter: {rate_hz: 50, voltage_noise_v: 0.05, current_noise_a: 0.2}}\n");
  const CliResult r = RunCli("run --world pillars --seed 1 --no-picture --config " + dir +
                             "/b.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir + "/out");
  EXPECT_EQ(s["termination"], "returned_home") << s.dump();
  const auto& b = s["battery"];
  EXPECT_TRUE(b["landed_home"].get<bool>()) << b.dump();
  EXPECT_GE(b["soc_end"].get<double>(), b["reserve_fraction"].get<double>()) << b.dump();
  ASSERT_TRUE(b["plant_soc_end"].is_number()) << b.dump();
  EXPECT_NEAR(b["soc_end"].get<double>(), b["plant_soc_end"].get<double>(), 0.005) << b.dump();
  EXPECT_NE(b["soc_end"].get<double>(), b["plant_soc_end"].get<double>()) << b.dump();
  EXPECT_GE(b["plant_soc_end"].get<double>(), b["reserve_fraction"].get<double>() - 0.005);
  WriteFile(dir + "/i.yaml",
            "mission: {decision_latency_s: 0.05, max_time_s: 30}\n"
            "battery: {enabled: true, capacity_j: 20000}\n");
  ASSERT_EQ(RunCli("run --world pillars --seed 1 --no-picture --config " + dir + "/i.yaml --out " +
                   dir + "/ideal")
                .status,
            0);
  const auto ideal = Summary(dir + "/ideal")["battery"];
  EXPECT_EQ(ideal["soc_end"].get<double>(), ideal["plant_soc_end"].get<double>()) << ideal.dump();
}

// The last value of a named timeline column.
double LastOf(const std::string& timeline_csv, const std::string& column) {
  std::istringstream in(timeline_csv);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line)) last = line;
  std::vector<std::string> names;
  std::istringstream h(header);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  const auto at = std::find(names.begin(), names.end(), column);
  EXPECT_NE(at, names.end()) << column << " not in " << header;
  if (at == names.end()) return NAN;
  return Cells(last).at(static_cast<size_t>(at - names.begin()));
}

// Cells aged to 72 % of their rated charge: the budget that counts metered energy against its
// rated 20 kJ runs them flat; read from the pack's voltage and current (estimation on), it
// learns the capacity in flight and lands with the reserve, which is charge above cut-off.
TEST(CliRunBattery, AgedCellsAreReadFromThePackAndTheUavLandsWithTheReserve) {
  const std::string dir = TempDir("run_battery_aged");
  const double rated_ah = 20000.0 / (3600.0 * 4 * 3.7);
  const std::string base = fmt::format(
      "mission: {{decision_latency_s: 0.05}}\n"
      "battery: {{enabled: true, capacity_j: 20000, meter: {{rate_hz: 50, voltage_noise_v: 0.02, "
      "current_noise_a: 0.1}}}}\n"
      "plant: {{cells: {{enabled: true, capacity_ah: {:.6f}, capacity_factor: 0.72}}}}\n",
      rated_ah);
  WriteFile(dir + "/on.yaml", base + "estimation: {enabled: true}\n");
  WriteFile(dir + "/off.yaml", base);
  ASSERT_EQ(RunCli("run --world pillars --seed 1 --no-picture --config " + dir + "/on.yaml --out " +
                   dir + "/on")
                .status,
            0);
  const auto s = Summary(dir + "/on");
  EXPECT_EQ(s["termination"], "returned_home") << s.dump();
  const auto& b = s["battery"];
  EXPECT_TRUE(b["landed_home"].get<bool>()) << b.dump();
  EXPECT_NEAR(b["capacity_estimate_ah"].get<double>(), 0.72 * rated_ah, 0.03 * rated_ah)
      << b.dump();
  // The truth at the landing: the aged pack's own charge, against the reserve of 20 % of what
  // it holds above cut-off (a few per cent of charge at this load).
  const double truth = LastOf(ReadFile(dir + "/on/timeline.csv"), "soc_charge");
  EXPECT_GE(truth, 0.2 - 0.02);
  EXPECT_LE(truth, 0.2 + 0.10);
  EXPECT_NEAR(b["soc_end"].get<double>(), truth, 0.02) << b.dump();
  ASSERT_EQ(RunCli("run --world pillars --seed 1 --no-picture --config " + dir +
                   "/off.yaml --out " + dir + "/off")
                .status,
            0);
  const auto off = Summary(dir + "/off");
  EXPECT_EQ(off["termination"], "battery_depleted") << off.dump();
  EXPECT_TRUE(off["battery"]["capacity_estimate_ah"].is_null()) << off.dump();
}

TEST(CliRunBattery, PillarsOnASmallBatteryReturnsHomeAndLandsWithTheReserve) {
  const std::string dir = TempDir("run_battery");
  WriteFile(dir + "/b.yaml",
            "mission: {decision_latency_s: 0.05}\nbattery: {enabled: true, capacity_j: 20000}\n");
  const CliResult r = RunCli("run --world pillars --seed 1 --no-picture --config " + dir +
                             "/b.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir + "/out");
  EXPECT_EQ(s["termination"], "returned_home") << s.dump();
  EXPECT_EQ(s["collisions"], 0);
  const auto& b = s["battery"];
  const double reserve = b["reserve_fraction"].get<double>();
  EXPECT_TRUE(b["landed_home"].get<bool>()) << b.dump();
  EXPECT_LE(b["home_distance_m"].get<double>(), 0.5);
  EXPECT_GE(b["soc_end"].get<double>(), reserve);
  EXPECT_LE(b["soc_end"].get<double>(), reserve + 0.10);
  ASSERT_EQ(s["sorties"].size(), 1u);
  const auto& sortie = s["sorties"][0];
  EXPECT_NEAR(sortie["soc_at_landing"].get<double>(), b["soc_end"].get<double>(), 1e-12);
  EXPECT_TRUE(sortie["return_triggered"].get<bool>());
  // The cells give more than the rotors use: avionics (none here) and the resistive loss.
  EXPECT_GT(b["drawn_j"].get<double>(), s["energy_j"].get<double>());
  const std::string timeline = ReadFile(dir + "/out/timeline.csv");
  ASSERT_EQ(timeline.rfind("t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,soc\n", 0), 0u);
  std::istringstream in(timeline);
  std::string line;
  std::getline(in, line);
  double last_soc = 1.0;
  while (std::getline(in, line)) {
    const double soc = std::stod(line.substr(line.rfind(',') + 1));
    ASSERT_LE(soc, last_soc + 1e-12) << line;
    ASSERT_GE(soc, 0.0);
    last_soc = soc;
  }
  // Landed: the last rows are at rest, at most 0.3 m above the floor below the start.
  const size_t row = timeline.rfind('\n', timeline.size() - 2);
  const std::vector<double> f = Cells(timeline.substr(row + 1, timeline.size() - row - 2));
  EXPECT_LE(f[3], 0.3);
  EXPECT_LT(std::hypot(f[5], f[6], f[7]), 0.1);
}

// A 40 x 40 x 4 m hall (not built in) of pillars and crates, more than one 50 kJ battery's
// worth, 6 sorties allowed: explored to its end within 5, each sortie but the last using its
// battery (landed at home with the reserve left, and no more than 10 % of the capacity above
// it), none run out.
TEST(CliRunBattery, AHallTooBigForOneBatteryIsExploredInSorties) {
  const std::string dir = TempDir("run_hall");
  std::string world =
      "name: hall30\nbounds: {min: [-15, -15, 0], max: [15, 15, 4]}\n"
      "enclosed: true\nstart: {position: [0, 0, 1], yaw: 0}\nobstacles:\n";
  for (int i = -12; i <= 12; i += 6) {
    for (int j = -12; j <= 12; j += 6) {
      if (std::abs(i) < 3 && std::abs(j) < 3) continue;
      const bool pillar = ((i + j) / 6) % 2 == 0;
      world += pillar ? fmt::format(
                            "  - {{type: cylinder, center: [{}, {}, 2], radius: 0.4, "
                            "height: 4}}\n",
                            i, j)
                      : fmt::format(
                            "  - {{type: box, center: [{}, {}, 0.75], size: [2, 1.2, "
                            "1.5], yaw: 0.3}}\n",
                            i + 1.5, j);
    }
  }
  WriteFile(dir + "/hall30.yaml", world);
  WriteFile(dir + "/b.yaml",
            "mission: {decision_latency_s: 0.05, sorties: 6, max_time_s: 3000}\n"
            "battery: {enabled: true, capacity_j: 30000}\n");
  const CliResult r = RunCli("run --world " + dir + "/hall30.yaml --seed 1 --no-picture --config " +
                             dir + "/b.yaml --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Summary(dir + "/out");
  const std::string end = s["termination"];
  EXPECT_TRUE(end == "complete" || end == "unreachable") << s.dump();
  if (end == "unreachable") {
    EXPECT_GT(s["unexplored_volume_m3"].get<double>(), 0.0);
  }
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["explored_fraction"].get<double>(), 0.98) << s.dump();
  EXPECT_GT(s["sorties"].size(), 1u);
  EXPECT_LE(s["sorties"].size(), 5u);
  EXPECT_TRUE(s["battery"]["landed_home"].get<bool>());
  const double reserve = s["battery"]["reserve_fraction"].get<double>();
  for (size_t k = 0; k < s["sorties"].size(); ++k) {
    const auto& sortie = s["sorties"][k];
    EXPECT_TRUE(sortie["landed_home"].get<bool>()) << sortie.dump();
    EXPECT_GE(sortie["soc_at_landing"].get<double>(), reserve) << sortie.dump();
    if (k + 1 < s["sorties"].size()) {
      EXPECT_LE(sortie["soc_at_landing"].get<double>(), reserve + 0.1) << sortie.dump();
    }
  }
  // The timeline numbers its sorties.
  EXPECT_EQ(ReadFile(dir + "/out/timeline.csv")
                .rfind("t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,soc,sortie\n", 0),
            0u);
}

TEST(CliRun, ABadFailUavExits2NamingTheOption) {
  const std::string dir = TempDir("run_bad_fail");
  for (const char* bad : {"2x40", "0@10", "1.5@3", "2@-1"}) {
    const CliResult r =
        RunCli(std::string("run --world simple --fail-uav ") + bad + " --out " + dir + "/o");
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("--fail-uav"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // A UAV beyond the team.
  WriteFile(dir + "/two.yaml", "mission: {uavs: 2}\n");
  const CliResult r = RunCli("run --world simple --fail-uav 3@10 --config " + dir +
                             "/two.yaml --out " + dir + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("mission.fail_uav = 3"), std::string::npos) << r.err;
}

TEST(CliRun, UavsOnTheCommandLineFlyATeamIntoAFolderPerUav) {
  // `--uavs 2` is mission.uavs: UAV 2 starts uav_spacing_m (2 m) across the start's heading,
  // each UAV writes a lone run's files in its own folder, the team's summary.json names both.
  const std::string dir = TempDir("run_uavs");
  WriteFile(dir + "/fl.yaml", "mission: {decision_latency_s: 0.03}\n");
  const CliResult r = RunCli("run --world simple --seed 1 --uavs 2 --max-time 6 --config " + dir +
                             "/fl.yaml --out " + dir + "/team");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json team = Summary(dir + "/team");
  EXPECT_EQ(team["uavs"], 2);
  ASSERT_EQ(team["per_uav"].size(), 2u);
  const nlohmann::json &s1 = team["per_uav"][0]["start"], &s2 = team["per_uav"][1]["start"];
  EXPECT_NEAR(std::hypot(s2[0].get<double>() - s1[0].get<double>(),
                         s2[1].get<double>() - s1[1].get<double>()),
              2.0, 1e-9);
  EXPECT_GE(team["min_separation_m"].get<double>(), 1.0);
  EXPECT_EQ(team["collisions"], 0);
  for (const char* uav : {"uav1", "uav2"}) {
    const std::string folder = dir + "/team/" + uav;
    EXPECT_EQ(ReadFile(folder + "/timeline.csv").rfind("t,x,y,z,", 0), 0u) << uav;
    EXPECT_NEAR(Summary(folder)["explore_time_s"].get<double>(), 6.0, 0.2) << uav;
  }
  const CliResult bad = RunCli("run --world simple --uavs 0 --out " + dir + "/bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("uavs"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad/summary.json"));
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
    ::execl(EAAE_CLI, EAAE_CLI, "run", "--world", "pillars", "--out", dir.c_str(),
            static_cast<char*>(nullptr));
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
