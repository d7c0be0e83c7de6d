// The reduced soak of `make test`: missions with every fault on at the levels (depth
// noise, lost frames, false returns, slow decisions; config/soak.yaml), through `eaae batch`.
// The full soak (`make soak`, 90 missions) is documented in docs/soak.md.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "eaae/experiments/results.hpp"

namespace eaae::test {
namespace {

TEST(Soak, FaultyMissionsCompleteWithoutCollision) {
  const std::string out = TempDir("soak") + "/b";
  const CliResult r =
      RunCli("batch --worlds simple,pillars --policies eaae --runs 1 --jobs 2 --config " +
             std::string(EAAE_SOURCE_DIR) + "/config/soak.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::vector<ResultRow> rows =
      ParseResultsCsv(ReadFile(out + "/results.csv"), "results.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const ResultRow& row : rows) {
    SCOPED_TRACE(row.world + "/" + std::to_string(row.seed));
    EXPECT_TRUE(row.termination == Termination::kComplete ||
                row.termination == Termination::kUnreachable)
        << row.termination;
    EXPECT_EQ(row.collisions, 0);
    EXPECT_GE(row.explored_fraction, 0.9);
  }
}

TEST(Soak, NoFlightIntoAThinTreeNeverSeen) {
  // The full soak's one collision (forest, nearest, seed 5): the goal lay 0.23 m from a tree of
  // radius 0.23 m the camera had never seen, and the known-free test's probes passed between its
  // voxels. Every voxel the body's sphere touches must now be known free.
  const std::string out = TempDir("soak_tree") + "/r";
  const CliResult r = RunCli("run --world forest --policy nearest --seed 5 --no-picture --config " +
                             std::string(EAAE_SOURCE_DIR) + "/config/soak.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const ResultRow row = RowFromSummaryJson(ReadFile(out + "/summary.json"), "summary.json");
  EXPECT_EQ(row.collisions, 0);
  EXPECT_TRUE(row.termination == Termination::kComplete ||
              row.termination == Termination::kUnreachable)
      << row.termination;
  EXPECT_GE(row.explored_fraction, 0.95);
}

// The reduced soak's faults with a small battery and two sorties: the returns and landings
// hold under noise, lost frames, false returns and slow decisions. No run may run the battery
// out or collide, and every run ends landed at home with the reserve left.
TEST(Soak, FaultyMissionsOnASmallBatteryLandHome) {
  const std::string dir = TempDir("soak_battery");
  WriteFile(dir + "/soak_battery.yaml",
            ReadFile(std::string(EAAE_SOURCE_DIR) + "/config/soak.yaml") +
                "battery: {enabled: true, capacity_j: 15000}\n");
  // soak.yaml's mission section, with two sorties.
  std::string config = ReadFile(dir + "/soak_battery.yaml");
  const size_t m = config.find("mission:\n");
  ASSERT_NE(m, std::string::npos);
  config.insert(m + 9, "  sorties: 2\n");
  WriteFile(dir + "/soak_battery.yaml", config);
  const std::string out = dir + "/b";
  const CliResult r =
      RunCli("batch --worlds simple,pillars --policies eaae --runs 1 --jobs 2 --config " + dir +
             "/soak_battery.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  for (const std::string world : {"simple", "pillars"}) {
    SCOPED_TRACE(world);
    const auto s = nlohmann::json::parse(ReadFile(out + "/" + world + "/eaae/1/summary.json"));
    EXPECT_NE(s["termination"], "battery_depleted");
    EXPECT_NE(s["termination"], "collision");
    EXPECT_EQ(s["collisions"], 0);
    EXPECT_TRUE(s["battery"]["landed_home"].get<bool>()) << s["battery"].dump();
    for (const auto& sortie : s["sorties"]) {
      EXPECT_TRUE(sortie["landed_home"].get<bool>()) << sortie.dump();
      EXPECT_GE(sortie["soc_at_landing"].get<double>(),
                s["battery"]["reserve_fraction"].get<double>())
          << sortie.dump();
    }
  }
}

}  // namespace
}  // namespace eaae::test
