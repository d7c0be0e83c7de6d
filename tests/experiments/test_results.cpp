#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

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

// The SPEC's columns, in its order, from ResultRow's field list; a file of the older header
// (no unexplored_volume_m3) reads with that column absent, and an empty cell is absent too.
TEST(ResultsCsv, TheHeaderIsTheSpecsAndTheOlderOnesStillRead) {
  EXPECT_EQ(ResultsHeader(),
            "world,policy,seed,termination,explore_time_s,energy_j,mean_power_w,distance_m,"
            "explored_fraction,entropy_bits_per_cell,collisions,decisions,wall_time_s,"
            "unexplored_volume_m3,uavs");
  ResultRow r = Row("simple", "eaae", 3, 1234.5678);
  r.unexplored_volume_m3 = 0.4567;
  r.uavs = 4;
  EXPECT_EQ(FormatResultRow(r),
            "simple,eaae,3,complete,150.250,1234.568,130.5000,300.125,0.975000,0.500000,0,42,"
            "12.500,0.457,4\n");
  // Made before uavs: one UAV.
  const std::string before_uavs = ResultsHeader().substr(0, ResultsHeader().rfind(','));
  const std::vector<ResultRow> lone = ParseResultsCsv(
      before_uavs + "\nsimple,eaae,3,stuck,1,2,3,4,0.5,0.25,1,2,9.5,0.25\n", "r.csv");
  ASSERT_EQ(lone.size(), 1u);
  EXPECT_EQ(lone[0].uavs, 1);
  EXPECT_EQ(lone[0].unexplored_volume_m3, 0.25);
  // Made before unexplored_volume_m3 too.
  const std::string older = before_uavs.substr(0, before_uavs.rfind(','));
  const std::vector<ResultRow> rows =
      ParseResultsCsv(older + "\nsimple,eaae,3,stuck,1,2,3,4,0.5,0.25,1,2,9.5\n", "r.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].termination, Termination::kStuck);
  EXPECT_EQ(rows[0].collisions, 1);
  EXPECT_EQ(rows[0].wall_time_s, 9.5);
  EXPECT_FALSE(rows[0].unexplored_volume_m3.has_value());
  EXPECT_EQ(rows[0].uavs, 1);
  // Older still, or a row short of its header's columns: refused, naming the line.
  const std::string oldest = older.substr(0, older.rfind(','));
  EXPECT_THROW(ParseResultsCsv(oldest + "\n", "r.csv"), InputError);
  EXPECT_THROW(ParseResultsCsv(ResultsHeader() + "\nsimple,eaae,3,stuck,1,2,3,4,0.5,0.25,1,2,9.5\n",
                               "r.csv"),
               InputError);
  r.unexplored_volume_m3.reset();
  const std::vector<ResultRow> none =
      ParseResultsCsv(ResultsHeader() + "\n" + FormatResultRow(r), "r.csv");
  ASSERT_EQ(none.size(), 1u);
  EXPECT_FALSE(none[0].unexplored_volume_m3.has_value());
  EXPECT_EQ(none[0].uavs, 4);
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
  for (const std::string& a : b.RunCommand(b.runs()[6])) {
    line += line.empty() ? "" : " ";  // two +=: GCC 12 warns (-Wrestrict) on the + of a literal
    line += ShellQuote(a);
  }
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

  // Team sizes: each (world, policy) once per size, a team in a folder of its own.
  BatchParams teams = p;
  teams.worlds = {"simple"};
  teams.world_names = {"simple"};
  teams.policies = {"eaae"};
  teams.uavs = {1, 2};
  const Batch t(teams);
  ASSERT_EQ(t.runs().size(), 6u);
  EXPECT_EQ(t.runs()[2].uavs, 1);
  EXPECT_EQ(t.runs()[3].uavs, 2);
  EXPECT_EQ(t.RunDir(t.runs()[3]),
            std::filesystem::path("/tmp/eaae_batch_plan/simple/eaae-2uavs/1"));
  const std::vector<std::string> team_run = t.RunCommand(t.runs()[3]);
  ASSERT_GE(team_run.size(), 2u);
  EXPECT_EQ(team_run[team_run.size() - 2], "--uavs");
  EXPECT_EQ(team_run.back(), "2");
  for (const std::vector<int>& bad : {std::vector<int>{}, {0}, {2, 2}, {65}}) {
    BatchParams b = teams;
    b.uavs = bad;
    EXPECT_THROW(Batch{b}, ParameterError);
  }

  // Threads per run: passed last when set, absent at 0 (the config's own).
  BatchParams threads = p;
  threads.threads_per_run = 1;
  const std::vector<std::string> one = Batch(threads).RunCommand(Batch(threads).runs()[0]);
  ASSERT_GE(one.size(), 2u);
  EXPECT_EQ(one[one.size() - 2], "--threads");
  EXPECT_EQ(one.back(), "1");
  const std::vector<std::string> plain = b.RunCommand(b.runs()[0]);
  EXPECT_EQ(std::count(plain.begin(), plain.end(), "--threads"), 0);
  for (int bad : {-1, 65}) {
    threads.threads_per_run = bad;
    EXPECT_THROW(Batch{threads}, ParameterError);
  }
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
  // A team of two on seed 1 is a run of its own, labelled apart.
  ResultRow team = Row("simple", "eaae", 1, 5.0);
  team.uavs = 2;
  Write(root / "a" / "results.csv",
        ResultsHeader() + "\n" + FormatResultRow(Row("simple", "eaae", 1, 1.0)) +
            FormatResultRow(Row("simple", "eaae", 2, 2.0)) + FormatResultRow(team));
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
  EXPECT_EQ(runs.size(), 5u);
  EXPECT_EQ(dups, 1);
  int teams = 0;
  for (const RunRecord& rec : runs) {
    if (rec.row.policy == "eaae" && rec.row.seed == 2) {
      EXPECT_DOUBLE_EQ(rec.row.energy_j, 2.0);  // the first folder wins
    }
    if (rec.row.policy == "eaae-2uavs") {
      ++teams;
      EXPECT_DOUBLE_EQ(rec.row.energy_j, 5.0);
    }
  }
  EXPECT_EQ(teams, 1);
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

// SPEC: every soc is in [0, 1] or null where it does not apply. A sortie that did not land has
// no soc at landing; one that never began its return has no prediction of it (not the -1 the
// record holds).
TEST(SummaryJson, SocAtLandingIsNullWithoutALanding) {
  MissionConfig c;
  MissionResult r;
  r.termination = Termination::kInterrupted;
  r.battery.enabled = true;
  SortieRecord landed;
  landed.landed_home = true;
  landed.return_triggered = true;
  landed.soc_at_landing = 0.25;
  landed.predicted_soc_at_landing = 0.24;
  SortieRecord flying;  // interrupted in flight, before any return: as the mission leaves it
  r.sorties = {landed, flying};
  const nlohmann::json j = nlohmann::json::parse(SummaryJson("simple", c, r));
  ASSERT_EQ(j["sorties"].size(), 2u);
  EXPECT_EQ(j["sorties"][0]["soc_at_landing"], 0.25);
  EXPECT_EQ(j["sorties"][0]["predicted_soc_at_landing"], 0.24);
  EXPECT_TRUE(j["sorties"][1]["soc_at_landing"].is_null()) << j["sorties"][1].dump();
  EXPECT_TRUE(j["sorties"][1]["predicted_soc_at_landing"].is_null()) << j["sorties"][1].dump();
  // A return begun but no landing (a collision on the way home): the prediction stays.
  SortieRecord returning;
  returning.return_triggered = true;
  returning.predicted_soc_at_landing = 0.3;
  r.sorties = {returning};
  const nlohmann::json k = nlohmann::json::parse(SummaryJson("simple", c, r));
  EXPECT_TRUE(k["sorties"][0]["soc_at_landing"].is_null());
  EXPECT_EQ(k["sorties"][0]["predicted_soc_at_landing"], 0.3);
}

// summary.json is its field list: every name the list gives is in the file, at the nesting the
// list gives, and nothing else is; the sections of a feature that is off are left out.
namespace {
struct Names {
  std::set<std::string> top, nested;
  std::string prefix;
  template <typename T>
  void Visit(const Field<T>& f) {
    top.insert(prefix + f.name);
  }
  template <typename T>
  void Visit(const Group<T>& g) {
    if (!g.present) return;
    top.insert(prefix + g.name);  // a group in a group: one level is flattened, as below
    Names inner{{}, {}, std::string(g.name) + "."};
    g.value->Serialize(&inner);
    nested.insert(inner.top.begin(), inner.top.end());
  }
  template <typename T>
  void Visit(const GroupList<T>& g) {
    if (!g.present) return;
    top.insert(g.name);
    Names inner{{}, {}, std::string(g.name) + "[]."};
    T item;
    item.Serialize(&inner);
    nested.insert(inner.top.begin(), inner.top.end());
  }
};
void Flatten(const nlohmann::json& j, Names* out) {
  for (const auto& [key, v] : j.items()) {
    out->top.insert(key);
    if (v.is_object()) {
      for (const auto& [k2, v2] : v.items()) out->nested.insert(key + "." + k2);
    } else if (v.is_array() && !v.empty() && v[0].is_object()) {
      for (const auto& [k2, v2] : v[0].items()) out->nested.insert(key + "[]." + k2);
    }
  }
}
}  // namespace

TEST(SummaryJson, IsItsFieldListWholeAndNothingElse) {
  MissionConfig c;
  for (const bool features : {false, true}) {
    MissionResult r;
    r.termination = Termination::kComplete;
    r.unexplored_volume_m3 = 0.5;
    r.battery.enabled = features;
    r.pack.enabled = features;
    r.tour_surrogate_error = features ? 0.02 : -1.0;
    if (features) r.sorties.resize(2);
    RunSummary s = SummaryOf("simple", c, r);
    Names listed;
    s.Serialize(&listed);
    Names written;
    Flatten(nlohmann::json::parse(SummaryJson("simple", c, r)), &written);
    EXPECT_EQ(written.top, listed.top) << features;
    EXPECT_EQ(written.nested, listed.nested) << features;
    EXPECT_EQ(listed.top.count("battery"), features ? 1u : 0u);
    EXPECT_EQ(listed.top.count("tour"), features ? 1u : 0u);
    EXPECT_EQ(listed.nested.count("sorties[].return_p"), features ? 1u : 0u);
    // The results.csv row's fields are the summary's, by the same names.
    EXPECT_TRUE(listed.top.count("unexplored_volume_m3") && listed.top.count("termination"));
  }
}

// The summary's fields read back typed: a wrong type, a count that an int does not hold or a
// fraction of a count is an InputError naming the field, never a conversion.
TEST(SummaryJson, ReadBackNamesTheFieldOfAWrongValue) {
  MissionConfig c;
  c.seed = 7;
  MissionResult r;
  r.termination = Termination::kComplete;
  r.collisions = 2;
  r.decisions = 42;
  const std::string good = SummaryJson("simple", c, r);
  const ResultRow row = RowFromSummaryJson(good, "s.json");
  EXPECT_EQ(row.seed, 7u);
  EXPECT_EQ(row.collisions, 2);
  EXPECT_EQ(row.decisions, 42);
  const std::vector<std::pair<std::string, nlohmann::json>> bad = {{"energy_j", "much"},
                                                                   {"energy_j", nullptr},
                                                                   {"collisions", 1e300},
                                                                   {"collisions", 2.5},
                                                                   {"collisions", -1},
                                                                   {"decisions", "many"},
                                                                   {"seed", -1},
                                                                   {"seed", 1.5},
                                                                   {"world", 3},
                                                                   {"termination", "exploded"},
                                                                   {"termination", "two\nlines"}};
  for (const auto& [key, value] : bad) {
    std::string quoted(1, '\''), trace = key;  // built by += (GCC 12's -Wrestrict on a + chain)
    quoted += key;
    quoted += '\'';
    trace += " = ";
    trace += value.dump();
    SCOPED_TRACE(trace);
    nlohmann::json j = nlohmann::json::parse(good);
    j[key] = value;
    try {
      RowFromSummaryJson(j.dump(), "s.json");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "s.json");
      EXPECT_NE(e.message().find(quoted), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line";
    }
  }
  for (const std::string& text :
       {good.substr(0, good.size() / 2), std::string("[]"), std::string("{\"world\": 1e999}")}) {
    EXPECT_THROW(RowFromSummaryJson(text, "s.json"), InputError) << text;
  }
}

// CollectRuns skips a run folder it cannot read and says which and why; results.csv's row of
// the same run still counts.
TEST(Report, SkipsDamagedRunFoldersNamingEach) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("eaae_skips_" + std::to_string(::getpid()));
  fs::remove_all(root);
  MissionConfig c;
  MissionResult r;
  r.termination = Termination::kComplete;
  c.policy = "eaae";
  for (int seed = 1; seed <= 3; ++seed) {
    c.seed = static_cast<std::uint64_t>(seed);
    Write(root / "simple" / "eaae" / std::to_string(seed) / "summary.json",
          SummaryJson("simple", c, r));
  }
  Write(root / "simple" / "eaae" / "2" / "summary.json", "{\"world\": \"simple\", \"pol");
  Write(root / "simple" / "eaae" / "3" / "timeline.csv",
        "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction\n0,0,0,1,0,0,0,0,100,0,0\n"
        "0.1,0,0,1,0,0,0,0,1e999,0,0\n");
  Write(root / "results.csv",
        ResultsHeader() + "\n" + FormatResultRow(Row("simple", "eaae", 3, 5)));
  std::vector<std::string> skipped;
  const std::vector<RunRecord> runs = CollectRuns({root}, nullptr, &skipped);
  ASSERT_EQ(runs.size(), 2u);  // seed 1 from its folder, seed 3 from results.csv
  EXPECT_EQ(runs[1].row.seed, 3u);
  EXPECT_DOUBLE_EQ(runs[1].row.energy_j, 5.0);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_NE(skipped[0].find("simple/eaae/2: "), std::string::npos) << skipped[0];
  EXPECT_NE(skipped[0].find("summary.json: not JSON"), std::string::npos) << skipped[0];
  EXPECT_EQ(skipped[0].find("results.csv row"), std::string::npos) << skipped[0];
  EXPECT_NE(skipped[1].find("timeline.csv:3"), std::string::npos) << skipped[1];
  EXPECT_NE(skipped[1].find("(its results.csv row counts)"), std::string::npos) << skipped[1];
  fs::remove_all(root);
}

}  // namespace
}  // namespace eaae
