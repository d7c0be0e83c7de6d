// `eaae batch` and `eaae report` as users drive them: killed mid-way and rerun, listed for a
// cluster, merged from several folders, fed bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

#include "cli_runner.hpp"
#include "eaae/experiments/results.hpp"

namespace eaae::test {
namespace {
namespace fs = std::filesystem;

// Short missions: the batch machinery is under test, not exploration.
const std::vector<std::string> kBatchArgs = {
    "batch",  "--worlds", "simple",     "--policies", "eaae,nearest", "--runs", "3",
    "--jobs", "2",        "--max-time", "12"};

std::vector<ResultRow> Rows(const std::string& dir) {
  return ParseResultsCsv(ReadFile(dir + "/results.csv"), dir + "/results.csv");
}

std::set<std::string> Keys(const std::vector<ResultRow>& rows) {
  std::set<std::string> k;
  for (const ResultRow& r : rows) k.insert(r.world + "/" + r.policy + "/" + std::to_string(r.seed));
  return k;
}

size_t RowsNow(const std::string& dir) {
  if (!fs::exists(dir + "/results.csv")) return 0;
  return Rows(dir).size();
}

pid_t StartBatch(const std::string& out) {
  std::vector<std::string> args{EAAE_CLI};
  args.insert(args.end(), kBatchArgs.begin(), kBatchArgs.end());
  args.push_back("--out");
  args.push_back(out);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::freopen("/dev/null", "w", stdout);
    ::execv(EAAE_CLI, argv.data());
    ::_exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string BatchCommand(const std::string& out) {
  std::string s;
  for (const std::string& a : kBatchArgs) s += a + " ";
  return s + "--out " + out;
}

void ExpectWholeBatch(const std::string& out) {
  const std::vector<ResultRow> rows = Rows(out);
  EXPECT_EQ(rows.size(), 6u);
  EXPECT_EQ(Keys(rows).size(), 6u) << "a run has two rows";
  for (const ResultRow& r : rows) {
    EXPECT_NE(r.termination, Termination::kInterrupted);
    EXPECT_EQ(r.collisions, 0);
    EXPECT_TRUE(fs::exists(out + "/" + r.world + "/" + r.policy + "/" + std::to_string(r.seed) +
                           "/summary.json"));
  }
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  }
}

class BatchKilled : public ::testing::TestWithParam<int> {};

TEST_P(BatchKilled, MidWayThenRerunGivesOneWholeRowPerRun) {
  const int sig = GetParam();
  const std::string out = TempDir("batch_killed_" + std::to_string(sig)) + "/b";
  const pid_t pid = StartBatch(out);
  // Until at least one run has finished and others are flying.
  for (int i = 0; i < 1200 && RowsNow(out) < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GE(RowsNow(out), 2u) << "no run finished";
  ::kill(pid, sig);
  const int status = Wait(pid);
  if (sig == SIGKILL) {
    EXPECT_EQ(status, 128 + SIGKILL);
  } else {
    EXPECT_EQ(status, 130);  // interrupted: rerun to finish
  }
  const std::vector<ResultRow> partial = Rows(out);  // parses: whole rows only
  EXPECT_LT(partial.size(), 6u);
  EXPECT_EQ(Keys(partial).size(), partial.size());

  const CliResult again = RunCli(BatchCommand(out));
  ASSERT_EQ(again.status, 0) << again.err;
  ExpectWholeBatch(out);
  // What was finished before was not run again.
  EXPECT_NE(again.out.find(std::to_string(partial.size()) + " finished already"), std::string::npos)
      << again.out;
  const CliResult third = RunCli(BatchCommand(out));
  EXPECT_EQ(third.status, 0);
  EXPECT_NE(third.out.find("6 finished already"), std::string::npos) << third.out;
  ExpectWholeBatch(out);
}

INSTANTIATE_TEST_SUITE_P(Signals, BatchKilled, ::testing::Values(SIGINT, SIGKILL));

bool IsPng(const std::string& path) {
  const std::string s = ReadFile(path);
  return s.size() > 33 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
         s.compare(12, 4, "IHDR") == 0 && s.compare(s.size() - 8, 4, "IEND") == 0;
}

TEST(BatchReport, ListRunsElsewhereAndMergesFoldersIntoOneReport) {
  const std::string root = TempDir("batch_merge");
  const std::string a = root + "/a", b = root + "/b";
  // Folder a: eaae runs by the batch itself; folder b: nearest runs by the listed commands, as a
  // cluster job array would run them, plus one eaae run that a already has.
  CliResult r = RunCli("batch --worlds simple --policies eaae --runs 2 --max-time 10 --out " + a);
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunCli("batch --worlds simple --policies nearest,eaae --runs 1 --max-time 10 --out " + b +
             " --list");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> lines;
  for (size_t s = 0, e; (e = r.out.find('\n', s)) != std::string::npos; s = e + 1)
    lines.push_back(r.out.substr(s, e - s));
  ASSERT_EQ(lines.size(), 2u) << r.out;
  for (const std::string& l : lines) {
    EXPECT_EQ(l.rfind(std::string(EAAE_CLI) + " run --world simple --policy ", 0), 0u) << l;
    ASSERT_EQ(std::system((l + " > /dev/null").c_str()), 0) << l;
  }
  // Nothing left to list; a rerun of the batch adopts the finished runs into its results.csv.
  r = RunCli("batch --worlds simple --policies nearest,eaae --runs 1 --max-time 10 --out " + b +
             " --list");
  EXPECT_EQ(r.out, "");
  r = RunCli("batch --worlds simple --policies nearest,eaae --runs 1 --max-time 10 --out " + b);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Rows(b).size(), 2u);

  r = RunCli("report " + a + " " + b);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("3 runs (1 duplicates counted once)"), std::string::npos) << r.out;
  const std::string md = ReadFile(a + "/report.md");
  for (const char* heading :
       {"## Performance", "## Mean power", "## Computation per exploration cycle",
        "## Predicted against flown energy", "## Energy of EAAE against the baselines"}) {
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  }
  EXPECT_NE(md.find("| simple | eaae | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| simple | nearest | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("21.2"), std::string::npos) << "the paper's EAAE energy in simple";
  for (const char* fig : {"energy_boxplot.png", "explored_simple.png", "power_simple.png",
                          "maps/map_simple_nearest_1.png", "maps/map_simple_eaae_2.png"}) {
    EXPECT_TRUE(IsPng(a + "/figures/" + fig)) << fig;
    EXPECT_NE(md.find(std::string("figures/") + fig), std::string::npos) << fig;
  }
  EXPECT_TRUE(IsPng(b + "/simple/nearest/1/map.png"));
  // Each run's replay page, written by the report where the run had none, and linked.
  EXPECT_TRUE(fs::exists(b + "/simple/nearest/1/replay.html"));
  EXPECT_NE(md.find("[3D replay](../b/simple/nearest/1/replay.html)"), std::string::npos) << md;
}

TEST(BatchReport, BadInputExits2AndWritesNothing) {
  const std::string root = TempDir("batch_bad");
  WriteFile(root + "/bad_world.yaml", "name: x\nbounds: {min: [0, 0, 0], max: [1, 1]}\n");
  CliResult r = RunCli("batch --worlds simple," + root +
                       "/bad_world.yaml --policies eaae --runs 1 --out " + root + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad_world.yaml:2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root + "/o"));
  r = RunCli("batch --worlds simple --policies eaae,fastest --runs 1 --out " + root + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("fastest"), std::string::npos) << r.err;
  r = RunCli("batch --worlds simple,simple --policies eaae --runs 1 --out " + root + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(root + "/o"));

  fs::create_directories(root + "/empty");
  r = RunCli("report " + root + "/empty");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no finished runs"), std::string::npos) << r.err;
  WriteFile(root + "/empty/results.csv", ResultsHeader() + "\nsimple,eaae,1,complete,1,2\n");
  r = RunCli("report " + root + "/empty");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("results.csv:2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root + "/empty/report.md"));
  r = RunCli("report " + root + "/nowhere");
  EXPECT_EQ(r.status, 2);

  // A batch folder keeps its settings: another --max-time is refused, not mixed in.
  r = RunCli("batch --worlds simple --policies eaae --runs 1 --max-time 3 --out " + root + "/s");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunCli("batch --worlds simple --policies eaae --runs 2 --max-time 4 --out " + root + "/s");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("batch.json"), std::string::npos) << r.err;
  EXPECT_EQ(Rows(root + "/s").size(), 1u);
}

}  // namespace
}  // namespace eaae::test
