#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "eaae/core/error.hpp"
#include "eaae/experiments/batch.hpp"
#include "eaae/experiments/report.hpp"
#include "eaae/experiments/results.hpp"

namespace eaae {
namespace {

ResultRow Row(const std::string& world, const std::string& policy, std::uint64_t seed,
              double energy_j) {
  ResultRow r;
  r.world = world;
  r.policy = policy;
  r.seed = seed;
  r.termination = Termination::kComplete;
  r.explore_time_s = 150.25;
  r.energy_j = energy_j;
  r.mean_power_w = 130.5;
  r.distance_m = 300.125;
  r.explored_fraction = 0.975;
  r.entropy_bits_per_cell = 0.5;
  r.collisions = 0;
  r.decisions = 42;
  r.wall_time_s = 12.5;
  return r;
}

TEST(ResultsCsv, RowsRoundTrip) {
  std::string text = ResultsHeader() + "\n";
  text += FormatResultRow(Row("simple", "eaae", 1, 20000.5));
  text += FormatResultRow(Row("pillars", "nearest", 7, 41000.25));
  const std::vector<ResultRow> rows = ParseResultsCsv(text, "results.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].world, "pillars");
  EXPECT_EQ(rows[1].policy, "nearest");
  EXPECT_EQ(rows[1].seed, 7u);
  EXPECT_DOUBLE_EQ(rows[1].energy_j, 41000.25);
  EXPECT_EQ(rows[0].decisions, 42);
  EXPECT_DOUBLE_EQ(rows[0].explored_fraction, 0.975);
}

TEST(ResultsCsv, MalformedRowsNameFileAndLine) {
  const std::string head = ResultsHeader() + "\n" + FormatResultRow(Row("simple", "eaae", 1, 1.0));
  for (const std::string& bad :
       {std::string("simple,eaae,2,complete\n"),
        std::string("simple,eaae,2,complete,1,nan,3,4,5,6,0,1,2\n"),
        std::string("simple,eaae,x,complete,1,2,3,4,5,6,0,1,2\n"),
        // found by fuzz_results_csv: a count past int's range was converted
        std::string("simple,eaae,2,complete,1,2,3,4,5,6,66e82,1,2\n"),
        std::string("simple,eaae,2,complete,1,2,3,4,5,6,0,-1,2\n")}) {
    try {
      ParseResultsCsv(head + bad, "r.csv");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 3) << e.what();
      EXPECT_EQ(e.file(), "r.csv");
    }
  }
  EXPECT_THROW(ParseResultsCsv("", "r.csv"), InputError);
  EXPECT_THROW(ParseResultsCsv("world,policy\n", "r.csv"), InputError);
}

TEST(ResultsCsv, FieldsWithCommasAreRefused) {
  EXPECT_THROW(FormatResultRow(Row("a,b", "eaae", 1, 1.0)), std::invalid_argument);
}

TEST(SummaryJson, GivesTheRowBack) {
  MissionConfig c;
  c.policy = "classic";
  c.seed = 5;
  MissionResult r;
  r.termination = Termination::kStuck;
  r.energy_j = 1234.5;
  r.decisions = 9;
  r.wall_time_s = 3.0;
  const ResultRow row = RowFromSummaryJson(SummaryJson("office", c, r), "summary.json");
  EXPECT_EQ(row.world, "office");
  EXPECT_EQ(row.policy, "classic");
  EXPECT_EQ(row.seed, 5u);
  EXPECT_EQ(row.termination, Termination::kStuck);
  EXPECT_DOUBLE_EQ(row.energy_j, 1234.5);
  EXPECT_EQ(row.decisions, 9);
  EXPECT_THROW(RowFromSummaryJson("{\"world\": \"x\"}", "s.json"), InputError);
  EXPECT_THROW(RowFromSummaryJson("{not json", "s.json"), InputError);
  EXPECT_THROW(RowFromSummaryJson("[1, 2]", "s.json"), InputError);
}

TEST(Stats, MeanSampleStdAndMedian) {
  const Stats s = ComputeStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, 1.2909944487358056, 1e-12);  // sqrt(5/3)
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(ComputeStats({5.0, 1.0, 9.0}).median, 5.0);
  EXPECT_EQ(ComputeStats({}).n, 0);
  EXPECT_DOUBLE_EQ(ComputeStats({7.0}).std, 0.0);
}

TEST(Batch, PlansEveryWorldPolicySeedAndQuotesCommands) {
  BatchParams p;
  p.worlds = {"simple", "/tmp/my worlds/office.yaml"};
  p.world_names = {"simple", "office"};
  p.policies = {"eaae", "nearest"};
  p.runs = 3;
  p.out_dir = "/tmp/eaae_batch_plan";
  p.executable = "/usr/bin/eaae";
  p.max_time_s = 30;
  const Batch b(p);
  ASSERT_EQ(b.runs().size(), 12u);
  EXPECT_EQ(b.RunDir(b.runs()[11]), std::filesystem::path("/tmp/eaae_batch_plan/office/nearest/3"));
  std::string line;
  for (const std::string& a : b.RunCommand(b.runs()[6]))
    line += (line.empty() ? "" : " ") + ShellQuote(a);
  EXPECT_EQ(line,
            "/usr/bin/eaae run --world '/tmp/my worlds/office.yaml' --policy eaae --seed 1 --out "
            "/tmp/eaae_batch_plan/office/eaae/1 --max-time 30");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");

  BatchParams twice = p;
  twice.world_names = {"office", "office"};
  EXPECT_THROW(Batch{twice}, ParameterError);
  BatchParams slash = p;
  slash.policies = {"a/b"};
  EXPECT_THROW(Batch{slash}, ParameterError);
  BatchParams none = p;
  none.runs = 0;
  EXPECT_THROW(Batch{none}, ParameterError);
}

// Writes a file, making its folders.
void Write(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(Report, CollectsRunsOnceAcrossFolders) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("eaae_collect_" + std::to_string(::getpid()));
  fs::remove_all(root);
  Write(root / "a" / "results.csv", ResultsHeader() + "\n" +
                                        FormatResultRow(Row("simple", "eaae", 1, 1.0)) +
                                        FormatResultRow(Row("simple", "eaae", 2, 2.0)));
  Write(root / "b" / "results.csv", ResultsHeader() + "\n" +
                                        FormatResultRow(Row("simple", "eaae", 2, 9.0)) +
                                        FormatResultRow(Row("simple", "nearest", 1, 3.0)));
  // A run folder with a finished summary but no row yet, and one interrupted.
  MissionConfig c;
  c.policy = "classic";
  c.seed = 4;
  MissionResult r;
  r.termination = Termination::kComplete;
  Write(root / "b" / "simple" / "classic" / "4" / "summary.json", SummaryJson("simple", c, r));
  c.seed = 5;
  r.termination = Termination::kInterrupted;
  Write(root / "b" / "simple" / "classic" / "5" / "summary.json", SummaryJson("simple", c, r));
  int dups = -1;
  const std::vector<RunRecord> runs = CollectRuns({root / "a", root / "b"}, &dups);
  EXPECT_EQ(runs.size(), 4u);
  EXPECT_EQ(dups, 1);
  for (const RunRecord& rec : runs) {
    if (rec.row.policy == "eaae" && rec.row.seed == 2) {
      EXPECT_DOUBLE_EQ(rec.row.energy_j, 2.0);  // the first folder wins
    }
  }
  EXPECT_THROW(CollectRuns({root / "missing"}, nullptr), InputError);
  fs::remove_all(root);
}

// A tour policy's runs carry their leg model's error into the report's section; runs without
// one (the greedy policies) leave it out.
TEST(Report, ShowsTheLegModelErrorPerWorld) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("eaae_legs_" + std::to_string(::getpid()));
  fs::remove_all(root);
  MissionConfig c;
  MissionResult r;
  r.termination = Termination::kComplete;
  c.policy = "eaae";
  c.seed = 1;
  Write(root / "pillars" / "eaae" / "1" / "summary.json", SummaryJson("pillars", c, r));
  c.policy = "eaae-tour";
  for (int seed : {1, 2}) {
    c.seed = static_cast<std::uint64_t>(seed);
    r.tour_surrogate_error = seed == 1 ? 0.20 : 0.30;
    r.tour_surrogate_scored = 100 * seed;
    Write(root / "pillars" / "eaae-tour" / std::to_string(seed) / "summary.json",
          SummaryJson("pillars", c, r));
  }
  const std::vector<RunRecord> runs = CollectRuns({root}, nullptr);
  ASSERT_EQ(runs.size(), 3u);
  const std::string md = LegModelSection(runs);
  EXPECT_NE(md.find("| pillars | eaae-tour | 2 | 300 | 25.0 ± 7.1 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| pillars | eaae |"), std::string::npos) << md;
  std::vector<RunRecord> greedy;
  for (const RunRecord& rec : runs) {
    if (rec.row.policy == "eaae") greedy.push_back(rec);
  }
  EXPECT_EQ(LegModelSection(greedy), "");
  fs::remove_all(root);
}

}  // namespace
}  // namespace eaae
