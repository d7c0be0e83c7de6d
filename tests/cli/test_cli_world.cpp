#include <fmt/format.h>
#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace eaae::test {
namespace {

void ExpectBadInput(const CliResult& r, const std::string& must_contain) {
  EXPECT_EQ(r.status, 2) << r.err << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  EXPECT_NE(r.err.find(must_contain), std::string::npos) << r.err;
}

TEST(CliWorlds, ListsBuiltinsWithBoundsAndObstacles) {
  const CliResult r = RunCli("worlds");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("simple "), std::string::npos);
  EXPECT_NE(r.out.find("pillars "), std::string::npos);
  EXPECT_NE(r.out.find("obstacles 20"), std::string::npos) << r.out;
}

TEST(CliScan, JsonCountsAddUpAndBtReadsBack) {
  const std::string dir = TempDir("scan");
  const CliResult r = RunCli("scan --world pillars --pose 0,0,1,0 --json --out " + dir + "/m.bt");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::int64_t free = j["free_voxels"], occ = j["occupied_voxels"], unk = j["unknown_voxels"];
  EXPECT_EQ(free + occ + unk, 220 * 220 * 25);
  EXPECT_NEAR(j["known_fraction"].get<double>(),
              static_cast<double>(free + occ) / (free + occ + unk), 1e-12);
  EXPECT_GT(j["frontier_voxels"].get<int>(), 100);
  EXPECT_GT(occ, 100);  // the cylinder at (5, 0) is in view
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(dir + "/m.bt"));
  std::int64_t occupied = 0, free_leaves = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const double s = it.getSize() / 0.1;
    const auto n = static_cast<std::int64_t>(s * s * s + 0.5);
    (tree.isNodeOccupied(*it) ? occupied : free_leaves) += n;
  }
  EXPECT_EQ(occupied, occ);
  EXPECT_EQ(free_leaves, free);
  // The liboctomap backend gives nearly the same counts.
  const auto o = nlohmann::json::parse(
      RunCli("scan --world pillars --pose 0,0,1,0 --json --backend octomap").out);
  EXPECT_NEAR(o["free_voxels"].get<double>(), static_cast<double>(free), 0.002 * free);
}

TEST(CliWorlds, InfoDescribesMeshAndSdfWorlds) {
  const std::string sdf = std::string(EAAE_SOURCE_DIR) + "/examples/sdf_room/room.world";
  CliResult r = RunCli("worlds --info " + sdf);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("bounds           [-4.1, -3.1, 0] to [4.1, 3.1, 3] m"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("meshes           5 (2582 triangles)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shelf.obj"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("clearance 1.000 m"), std::string::npos) << r.out;
  // scan and decide on the SDF world, from a start given on the command line.
  r = RunCli("scan --world " + sdf + " --pose 0,0,1,0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(r.out)["occupied_voxels"].get<int>(), 100) << r.out;
  r = RunCli("decide --world " + sdf + " --start -2,-1,1.2,0.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_FALSE(d["candidates"].empty()) << r.out;
  ExpectBadInput(RunCli("decide --world " + sdf + " --start 0.5,-0.8,1,0"), "the start given");
}

TEST(CliWorlds, BadSdfWorldsExit2NamingTheUri) {
  const std::string dir = TempDir("bad_sdf");
  WriteFile(dir + "/w.world",
            "<?xml version=\"1.0\"?><sdf version=\"1.7\"><world name=\"w\"><include><uri>"
            "model://nowhere_model</uri></include></world></sdf>\n");
  ExpectBadInput(RunCli("worlds --info " + dir + "/w.world"), "model://nowhere_model");
  ExpectBadInput(RunCli("run --world " + dir + "/w.world --out " + dir + "/o"), "w.world");
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/summary.json"));
}

TEST(CliScan, BadPoseAndWorld) {
  ExpectBadInput(RunCli("scan --world pillars --pose 0,0,1"), "--pose");
  ExpectBadInput(RunCli("scan --world pillars --pose 0,0,x,0"), "--pose");
  ExpectBadInput(RunCli("scan --world nowhere --pose 0,0,1,0"), "nowhere");
}

TEST(CliScan, BadWorldFilesExit2NamingFileAndLine) {
  const std::string dir = TempDir("bad_worlds");
  const std::string head =
      "name: w\nbounds: {min: [-5, -5, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1], yaw: 0}\n";
  struct Case {
    std::string file, text, expect;
  };
  const std::vector<Case> cases = {
      {"malformed.yaml", "name: w\nbounds: {min: [-5, -5, 0], max: [5, 5\n", "malformed.yaml:"},
      {"wrong_type.yaml",
       "name: w\nbounds: {min: [-5, -5, 0], max: hello}\nstart: {position: [0, 0, 1]}\n",
       "wrong_type.yaml:2:"},
      {"unknown_key.yaml", head + "colour: red\n", "unknown_key.yaml:4: unknown key 'colour'"},
      {"negative.yaml", head + "obstacles:\n  - {type: box, center: [2, 2, 1], size: [1, -1, 1]}\n",
       "negative.yaml:5:"},
      {"start_inside.yaml",
       head + "obstacles:\n  - {type: cylinder, center: [0, 0, 1], radius: 0.5, height: 2}\n",
       "start_inside.yaml:3:"},
      {"start_outside.yaml",
       "bounds: {min: [-5, -5, 0], max: [5, 5, 3]}\nstart: {position: [9, 0, 1]}\n",
       "start_outside.yaml:2:"},
      {"bad_type.yaml", head + "obstacles:\n  - {type: sphere, center: [2, 2, 1]}\n",
       "unknown obstacle type"},
      {"missing_pcd.yaml", head + "pointcloud: {file: nothere.pcd}\n", "missing_pcd.yaml:4:"},
      {"too_big.yaml",
       "bounds: {min: [-1e4, -1e4, 0], max: [1e4, 1e4, 100]}\nstart: {position: [0, 0, 1]}\n",
       "too_big.yaml:1:"},
      {"empty.yaml", "", "empty.yaml"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    WriteFile(dir + "/" + c.file, c.text);
    ExpectBadInput(RunCli("scan --world " + dir + "/" + c.file + " --pose 0,0,1,0"), c.expect);
  }
  // A truncated PCD: the world file's line, and the PCD's own complaint.
  WriteFile(dir + "/cut.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT "
            "1\nPOINTS 5\nDATA ascii\n1 1 1\n");
  WriteFile(dir + "/cut.yaml", head + "pointcloud: {file: cut.pcd}\n");
  ExpectBadInput(RunCli("scan --world " + dir + "/cut.yaml --pose 0,0,1,0"), "truncated");
}

}  // namespace
}  // namespace eaae::test

namespace eaae::test {
namespace {

TEST(CliDecide, SimpleAndPillarsGiveAtLeastThreeCandidatesAndRuleChoices) {
  for (const std::string world : {"simple", "pillars"}) {
    for (const std::string policy : {"eaae", "nearest", "classic"}) {
      SCOPED_TRACE(world + " " + policy);
      const CliResult r = RunCli("decide --world " + world + " --policy " + policy + " --json");
      ASSERT_EQ(r.status, 0) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["policy"], policy);
      const auto& c = j["candidates"];
      ASSERT_GE(c.size(), 3u);
      ASSERT_TRUE(j["chosen"].is_number());
      const size_t chosen = j["chosen"];
      EXPECT_EQ(j["choices"][policy], chosen);
      for (const auto& k :
           {"frontiers", "clustering", "trajectory_generation", "energy_estimation", "total"}) {
        EXPECT_TRUE(j["timing_ms"].contains(k)) << k;
      }
      for (size_t i = 0; i < c.size(); ++i) {
        for (const auto& k :
             {"cluster_size", "centroid", "radius_m", "viewpoint", "yaw", "status", "duration_s",
              "path_length_m", "max_speed_mps", "max_acc_mps2", "predicted_energy_j"}) {
          ASSERT_TRUE(c[i].contains(k)) << k;
        }
        if (c[i]["status"] != "ok") {
          EXPECT_TRUE(c[i]["predicted_energy_j"].is_null());
          continue;
        }
        EXPECT_LE(c[i]["max_speed_mps"].get<double>(), 5.0 + 1e-6);
        EXPECT_LE(c[i]["max_acc_mps2"].get<double>(), 4.0 + 1e-6);
        EXPECT_LE(c[i]["radius_m"].get<double>(), 2.7315);
        if (policy == "eaae") {
          EXPECT_LE(c[chosen]["predicted_energy_j"].get<double>(),
                    c[i]["predicted_energy_j"].get<double>());
        }
        if (policy == "classic") {
          EXPECT_GE(c[chosen]["cluster_size"].get<int>(), c[i]["cluster_size"].get<int>());
        }
      }
    }
  }
  EXPECT_EQ(RunCli("decide --world simple --policy random").status, 2);
  EXPECT_EQ(RunCli("decide --world simple --pose 50,0,1,0").status, 2);
}

// With the battery: each candidate's way home and need are shown, and a candidate fits exactly
// when its need is within what is left above the reserve. The need is at least the safety factor
// times the rotor energies of the trip, the way home and the landing (the cells give more than
// the rotors take).
TEST(CliDecide, BatteryChecksEveryCandidate) {
  for (const double soc : {0.9, 0.205}) {
    SCOPED_TRACE(soc);
    const CliResult r = RunCli(fmt::format("decide --world pillars --soc {} --json", soc));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& b = j["battery"];
    ASSERT_TRUE(b.is_object());
    EXPECT_DOUBLE_EQ(b["soc"].get<double>(), soc);
    EXPECT_NEAR(b["available_j"].get<double>(),
                (soc - b["reserve_fraction"].get<double>()) * b["capacity_j"].get<double>(), 1e-6);
    const double factor = b["safety_factor"].get<double>(), landing = b["landing_j"];
    EXPECT_GE(factor, 1.0);
    int fits = 0;
    for (const auto& c : j["candidates"]) {
      if (c["status"] != "ok") continue;
      ASSERT_TRUE(c["home_energy_j"].is_number());
      const double need = c["battery_need_j"];
      EXPECT_GE(need, factor * (c["predicted_energy_j"].get<double>() +
                                c["home_energy_j"].get<double>() + landing) -
                          1e-6);
      const bool fit = need <= b["available_j"].get<double>();
      EXPECT_EQ(c["fits_battery"].get<bool>(), fit);
      EXPECT_EQ(c["dropped_for"].is_null(), fit);
      fits += fit ? 1 : 0;
    }
    if (soc > 0.5) {
      EXPECT_GE(fits, 3);
      EXPECT_EQ(j["status"], "ok");
      EXPECT_TRUE(j["candidates"][j["chosen"].get<size_t>()]["fits_battery"].get<bool>());
    } else {
      // 0.5 % of 95.9 kJ above the reserve: less than any trip there and back.
      EXPECT_EQ(fits, 0);
      EXPECT_EQ(j["status"], "battery_low");
      EXPECT_TRUE(j["chosen"].is_null());
    }
  }
  const CliResult plain = RunCli("decide --world pillars --json");
  ASSERT_EQ(plain.status, 0);
  EXPECT_TRUE(nlohmann::json::parse(plain.out)["battery"].is_null());
  EXPECT_EQ(RunCli("decide --world pillars --soc 1.5").status, 2);
}

// A tour policy's decision: the tour starts at the pose, goes to the chosen candidate's
// viewpoint first, visits every tour point once, and its cost is its legs'; the chosen
// candidate has the least first leg plus rest of tour.
TEST(CliDecide, TourPoliciesShowTheirTour) {
  for (const std::string policy : {"eaae-tour", "tour"}) {
    SCOPED_TRACE(policy);
    const CliResult r = RunCli("decide --world pillars --pose 0,0,1,0 --json --policy " + policy);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["status"], "ok");
    const auto& t = j["tour"];
    ASSERT_TRUE(t.is_object());
    EXPECT_EQ(t["objective"], policy == "tour" ? "time_s" : "energy_j");
    const auto& points = t["points"];
    ASSERT_GE(points.size(), 3u);
    EXPECT_EQ(points[0], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
    const size_t chosen = j["chosen"];
    const auto& c = j["candidates"];
    EXPECT_EQ(points[1], c[chosen]["viewpoint"]);
    ASSERT_EQ(t["leg_costs"].size(), points.size() - 1);
    double sum = 0.0;
    for (double leg : t["leg_costs"]) sum += leg;
    EXPECT_NEAR(t["cost"].get<double>(), sum, 1e-6 * sum);
    EXPECT_EQ(t["affordable_points"], points.size());  // no battery
    EXPECT_GE(t["surrogate_samples"].get<int>(), 5);
    // A fresh decision keeps no path: each pair of tour points is searched or joined once.
    const int n = static_cast<int>(points.size());
    EXPECT_EQ(t["paths_reused"], 0);
    EXPECT_EQ(t["paths_searched"].get<int>() + t["paths_joined"].get<int>(), n * (n - 1) / 2);
    EXPECT_GE(t["surrogate_energy_error"].get<double>(), 0.0);
    auto first_leg = [&](const nlohmann::json& k) {
      return policy == "tour" ? k["duration_s"].get<double>()
                              : k["predicted_energy_j"].get<double>();
    };
    for (const auto& k : c) {
      if (k["status"] != "ok") continue;
      EXPECT_LE(first_leg(c[chosen]) + c[chosen]["tour_rest_cost"].get<double>(),
                first_leg(k) + k["tour_rest_cost"].get<double>() + 1e-9);
    }
    for (size_t a = 0; a < points.size(); ++a)
      for (size_t b = a + 1; b < points.size(); ++b) EXPECT_NE(points[a], points[b]);
  }
  // With the battery the tour ends at home, and at 21 % not all of it is affordable.
  for (const double soc : {1.0, 0.21}) {
    SCOPED_TRACE(soc);
    const CliResult b =
        RunCli(fmt::format("decide --world pillars --policy eaae-tour --soc {} --json", soc));
    ASSERT_EQ(b.status, 0) << b.err;
    const auto j = nlohmann::json::parse(b.out);
    ASSERT_TRUE(j["tour"].is_object());
    const auto& t = j["tour"];
    EXPECT_EQ(t["points"].back(), j["battery"]["home"]);
    const size_t affordable = t["affordable_points"];
    if (soc == 1.0) {
      EXPECT_EQ(affordable, t["points"].size());
    } else {
      EXPECT_LT(affordable, t["points"].size());
    }
  }
  // Without a tour policy there is no tour.
  EXPECT_TRUE(nlohmann::json::parse(RunCli("decide --world pillars --json").out)["tour"].is_null());
}

}  // namespace
}  // namespace eaae::test
