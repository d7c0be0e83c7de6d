// The reduced soak of `make test`: missions with every fault on at the levels (depth
// noise, lost frames, false returns, slow decisions; config/soak.yaml), through `eaae batch`.
// The full soak (`make soak`, 90 missions) is documented in docs/soak.md.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "eaae/experiments/results.hpp"

namespace eaae::test {
namespace {

TEST(Soak, FaultyMissionsCompleteWithoutCollision) {
  const std::string out = TempDir("soak") + "/b";
  const CliResult r = RunCli("batch --worlds simple,pillars --policies eaae --runs 2 --jobs 2 --config " +
                             std::string(EAAE_SOURCE_DIR) + "/config/soak.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::vector<ResultRow> rows = ParseResultsCsv(ReadFile(out + "/results.csv"), "results.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (const ResultRow& row : rows) {
    SCOPED_TRACE(row.world + "/" + std::to_string(row.seed));
    EXPECT_EQ(row.termination, "complete");
    EXPECT_EQ(row.collisions, 0);
    EXPECT_GE(row.explored_fraction, 0.9);
  }
}

}  // namespace
}  // namespace eaae::test
