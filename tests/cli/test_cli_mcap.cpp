// eaae export --mcap and run --mcap on a short pillars run (one, shared), and run.mcap standing in
// for timeline.csv and decisions.json in eaae view and eaae report; a truncated run.mcap is exit
// 2, one line naming the file and the byte offset.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "eaae/experiments/run_mcap.hpp"

namespace eaae::test {
namespace {

namespace fs = std::filesystem;

class CliMcap : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    dir_ = new std::string(TempDir("cli_mcap"));
    run_ = *dir_ + "/run";
    const CliResult r =
        RunCli("run --world pillars --seed 1 --max-time 20 --no-picture --mcap --out " + run_);
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_NE(r.out.find("run.mcap"), std::string::npos) << r.out;
  }
  static void TearDownTestSuite() { delete dir_; }
  // A copy of the run folder without the files run.mcap stands in for.
  static std::string McapOnly(const std::string& name, bool keep_voxels = false) {
    const std::string d = *dir_ + "/" + name;
    fs::remove_all(d);
    fs::copy(run_, d, fs::copy_options::recursive);
    fs::remove(d + "/timeline.csv");
    fs::remove(d + "/decisions.json");
    fs::remove(d + "/replay.html");  // another test's page of the run
    if (!keep_voxels) fs::remove(d + "/voxels.csv");
    return d;
  }
  static std::string* dir_;
  static std::string run_;
};
std::string* CliMcap::dir_ = nullptr;
std::string CliMcap::run_;

void ExportListsEveryChannelWithTheRunsCounts() {
  const CliResult r =
      RunCli("export " + CliMcap::run_ + " --mcap " + *CliMcap::dir_ + "/export.mcap");
  ASSERT_EQ(r.status, 0) << r.err;
  const NumericCsv tl = ReadNumericCsv(CliMcap::run_ + "/timeline.csv");
  const std::string rows = std::to_string(tl.rows);
  for (const char* topic : {"/uav/pose", "/tf", "/power", "/uav/state"}) {
    EXPECT_NE(r.out.find(std::string("  ") + topic + " " + rows + "\n"), std::string::npos)
        << topic << " in\n"
        << r.out;
  }
  for (const char* topic : {"/uav/path", "/decisions/candidates", "/map/occupied", "/events"}) {
    EXPECT_NE(r.out.find(std::string("  ") + topic + " "), std::string::npos) << topic;
  }
  // The same bytes as run --mcap wrote: the export is a function of the run's files.
  EXPECT_EQ(ReadFile(*CliMcap::dir_ + "/export.mcap"), ReadFile(CliMcap::run_ + "/run.mcap"));
}

void ReadBackGivesTheTimelineAndDecisions() {
  const std::string d = CliMcap::McapOnly("readback");
  ASSERT_FALSE(fs::exists(d + "/timeline.csv"));
  const NumericCsv csv = ReadNumericCsv(CliMcap::run_ + "/timeline.csv");
  const NumericCsv back = ReadRunTimeline(d);
  ASSERT_EQ(back.names, csv.names);
  ASSERT_EQ(back.rows, csv.rows);
  for (size_t k = 0; k < csv.names.size(); ++k)
    EXPECT_EQ(back.columns[k], csv.columns[k]) << csv.names[k];
  EXPECT_EQ(ReadRunDecisions(d), ReadRunDecisions(CliMcap::run_));
}

void ViewAndReportReadTheMcap() {
  const std::string d = CliMcap::McapOnly("view");
  const CliResult v = RunCli("view " + d);
  ASSERT_EQ(v.status, 0) << v.err;
  const CliResult ref = RunCli("view " + CliMcap::run_);
  ASSERT_EQ(ref.status, 0) << ref.err;
  // The same voxels, decisions and samples as from the CSV and JSON files.
  EXPECT_EQ(v.out.substr(v.out.find(": ")), ref.out.substr(ref.out.find(": "))) << v.out << ref.out;
  // The report reads a batch's layout (world/policy/seed) of run folders.
  const std::string batch = *CliMcap::dir_ + "/batch";
  fs::create_directories(batch + "/pillars/eaae");
  fs::remove_all(batch + "/pillars/eaae/1");
  fs::copy(d, batch + "/pillars/eaae/1", fs::copy_options::recursive);
  const CliResult rep = RunCli("report " + batch);
  EXPECT_EQ(rep.status, 0) << rep.err;
  EXPECT_EQ(rep.err.find("run.mcap"), std::string::npos) << rep.err;
  // Its timeline is read from run.mcap: cut short, the run is skipped naming it (and with no
  // other run, the report is refused).
  const std::string mcap = batch + "/pillars/eaae/1/run.mcap";
  const std::string bytes = ReadFile(mcap);
  std::ofstream(mcap, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 100);
  const CliResult cut = RunCli("report " + batch);
  EXPECT_EQ(cut.status, 2) << cut.err;
  EXPECT_NE(cut.err.find(mcap + ": byte "), std::string::npos) << cut.err;
}

void ATruncatedMcapIsExit2NamingFileAndOffset() {
  const std::string d = CliMcap::McapOnly("truncated", true);
  const std::string bytes = ReadFile(d + "/run.mcap");
  std::ofstream(d + "/run.mcap", std::ios::binary | std::ios::trunc)
      << bytes.substr(0, bytes.size() / 2);
  const CliResult r = RunCli("view " + d);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("eaae: " + d + "/run.mcap: byte ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("truncated?"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  EXPECT_FALSE(fs::exists(d + "/replay.html"));
}

void BadExportsExit2() {
  const CliResult none = RunCli("export " + *CliMcap::dir_ + "/no_such_run --mcap");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("timeline.csv: missing"), std::string::npos) << none.err;
  const CliResult flag = RunCli("export " + CliMcap::run_);
  EXPECT_EQ(flag.status, 2) << "--mcap is required";
}

// One test, so that the one pillars run behind them all is flown once (ctest runs each test
// in a process of its own).
TEST_F(CliMcap, ExportViewReportReadBackAndATruncatedFile) {
  {
    SCOPED_TRACE("ExportListsEveryChannelWithTheRunsCounts");
    ExportListsEveryChannelWithTheRunsCounts();
  }
  {
    SCOPED_TRACE("ReadBackGivesTheTimelineAndDecisions");
    ReadBackGivesTheTimelineAndDecisions();
  }
  {
    SCOPED_TRACE("ViewAndReportReadTheMcap");
    ViewAndReportReadTheMcap();
  }
  {
    SCOPED_TRACE("ATruncatedMcapIsExit2NamingFileAndOffset");
    ATruncatedMcapIsExit2NamingFileAndOffset();
  }
  {
    SCOPED_TRACE("BadExportsExit2");
    BadExportsExit2();
  }
}

}  // namespace
}  // namespace eaae::test
