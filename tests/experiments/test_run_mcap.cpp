// A run folder as run.mcap and back: the timeline, decisions and voxels equal to the files
// (to the decimals the files print), a team's UAVs under their namespaces, and a damaged
// message named by its topic.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eaae/core/error.hpp"
#include "eaae/experiments/run_mcap.hpp"

namespace eaae {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

fs::path Fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("eaae-test-run-mcap-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A small run folder in the files' own formats: 25 rows at 10 Hz with a battery and wind, yaw
// at both ends at +-3.1416 (+-pi rounded, just past it), two decisions (one with no usable
// candidate), voxels first seen at three times.
void MakeRun(const fs::path& d, double x0) {
  std::string tl =
      "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction,soc,wind_x,wind_y,wind_z,"
      "airspeed\n";
  for (int i = 0; i < 25; ++i) {
    const double t = 0.1 * i;
    char line[400];
    std::snprintf(line, sizeof line,
                  "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,0.0000,-0.0100,%.3f,%.3f,%.6f,%.6f,1.2500,"
                  "-0.5000,0.0000,%.4f\n",
                  t, x0 + 0.3 * t, -1.0 + 0.01 * i, 1.5,
                  i == 0 ? -3.1416 : (i == 24 ? 3.1416 : -3.1 + 0.25 * i), 0.3, 180.0 + 3.0 * i,
                  180.0 * t + 0.123, 0.001234 * i, 1.0 - 0.0003 * i, 1.3 + 0.01 * i);
    tl += line;
  }
  Write(d / "timeline.csv", tl);
  const nlohmann::json decisions = nlohmann::json::parse(R"([
    {"t": 0.0, "position": [0.0, -1.0, 1.5], "status": "ok", "chosen": 1,
     "timing_ms": {"total": 3.5}, "known_voxels": 10, "voxel_bytes": 100,
     "candidates": [
       {"viewpoint": [2.0, 1.0, 1.5], "centroid": [2.5, 1.0, 1.0], "cluster_size": 12,
        "status": "ok", "usable": true, "predicted_energy_j": 410.25, "duration_s": 2.5,
        "planner": {}},
       {"viewpoint": [1.0, -2.0, 1.2], "centroid": [1.0, -2.5, 1.0], "cluster_size": 7,
        "status": "ok", "usable": true, "predicted_energy_j": 230.5, "duration_s": 1.75,
        "planner": {}}]},
    {"t": 1.7, "position": [0.51, -0.83, 1.5], "status": "no_usable_candidate", "chosen": null,
     "timing_ms": {"total": 1.0}, "known_voxels": 20, "voxel_bytes": 200,
     "candidates": [
       {"viewpoint": [3.0, 3.0, 1.0], "centroid": [3.0, 3.5, 1.0], "cluster_size": 3,
        "status": "unreachable", "usable": false, "predicted_energy_j": null,
        "duration_s": null, "dropped_for": "battery", "planner": {}}]}])");
  Write(d / "decisions.json", decisions.dump() + "\n");
  Write(d / "voxels.csv",
        "x,y,z,t\n1.250,2.050,0.150,0.00\n-3.350,12.450,2.950,0.00\n1.350,2.050,0.150,0.70\n"
        "100.125,-42.875,0.025,2.30\n");
  Write(d / "summary.json",
        R"({"world":"pillars","policy":"eaae","seed":1,"termination":"time_limit",)"
        R"("explore_time_s":2.4,"energy_j":432.1,"explored_fraction":0.03,)"
        R"("sorties":[{"start_s":0,"end_s":2.4,"landed_home":true,"soc_at_landing":0.99}]})");
}

void ExpectSameCsv(const NumericCsv& a, const NumericCsv& b) {
  ASSERT_EQ(a.names, b.names);
  ASSERT_EQ(a.rows, b.rows);
  for (std::size_t k = 0; k < a.names.size(); ++k) {
    for (std::size_t i = 0; i < a.rows; ++i) {
      EXPECT_EQ(a.columns[k][i], b.columns[k][i]) << a.names[k] << " row " << i;
    }
  }
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(RunMcap, ReadsBackTheFilesColumnsDecisionsAndVoxels) {
  const fs::path d = Fresh("lone");
  MakeRun(d, 0.0);
  const McapExport e = ExportRunMcap(d, {}, io::mcap::DefaultCompression());
  EXPECT_EQ(e.file, d / "run.mcap");
  EXPECT_EQ(e.messages.at("/uav/pose"), 25u);
  EXPECT_EQ(e.messages.at("/tf"), 25u);
  EXPECT_EQ(e.messages.at("/power"), 25u);
  EXPECT_EQ(e.messages.at("/battery"), 25u);
  EXPECT_EQ(e.messages.at("/wind"), 25u);
  EXPECT_EQ(e.messages.at("/uav/state"), 25u);
  EXPECT_EQ(e.messages.at("/uav/path"), 3u);  // seconds 0, 1, 2
  EXPECT_EQ(e.messages.at("/decisions/candidates"), 2u);
  EXPECT_EQ(e.messages.at("/events"), 2u + 1u + 1u);  // decisions, landing, termination
  EXPECT_EQ(e.messages.at("/map/occupied"), 3u);

  const McapRun r = ParseRunMcap(ReadAll(e.file), e.file.string(), "");
  ExpectSameCsv(r.timeline, ReadNumericCsv(d / "timeline.csv"));
  EXPECT_EQ(r.decisions, nlohmann::json::parse(ReadAll(d / "decisions.json")));
  // Voxels in time order (the file's order here), their coordinates through float32.
  ExpectSameCsv(r.voxels, ReadNumericCsv(d / "voxels.csv"));

  // The folder without the files: run.mcap stands in for them.
  for (const char* f : {"timeline.csv", "decisions.json", "voxels.csv"}) fs::remove(d / f);
  EXPECT_EQ(RunTimelineFile(d), d / "run.mcap");
  ExpectSameCsv(ReadRunTimeline(d, {"t", "power_w"}), r.timeline);
  EXPECT_EQ(ReadRunDecisions(d), r.decisions);
  EXPECT_EQ(ReadRunVoxels(d).rows, 4u);
  try {
    (void)ReadRunTimeline(d, {"no_such_column"});
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("run.mcap (timeline): no column 'no_such_column'"),
              std::string::npos)
        << err.what();
  }
}

TEST(RunMcap, UncompressedReadsTheSame) {
  const fs::path d = Fresh("plain");
  MakeRun(d, 1.0);
  const std::string plain = RunMcapBytes(d, io::mcap::Compression::kNone);
  const McapRun r = ParseRunMcap(plain, "plain.mcap", "");
  ExpectSameCsv(r.timeline, ReadNumericCsv(d / "timeline.csv"));
  if (io::mcap::ZstdAvailable()) {
    EXPECT_LT(RunMcapBytes(d, io::mcap::Compression::kZstd).size(), plain.size());
  }
}

TEST(RunMcap, ATeamIsOneFileWithANamespacePerUav) {
  const fs::path d = Fresh("team");
  MakeRun(d / "uav1", 0.0);
  MakeRun(d / "uav2", 5.0);
  const McapExport e = ExportRunMcap(d, {}, io::mcap::DefaultCompression());
  EXPECT_EQ(e.messages.at("/uav1/uav/pose"), 25u);
  EXPECT_EQ(e.messages.at("/uav2/uav/pose"), 25u);
  EXPECT_EQ(e.messages.count("/uav/pose"), 0u);
  const std::string bytes = ReadAll(e.file);
  ExpectSameCsv(ParseRunMcap(bytes, "t.mcap", "/uav2").timeline,
                ReadNumericCsv(d / "uav2" / "timeline.csv"));
  // A UAV's folder without its files reads its part of the team's file.
  fs::remove(d / "uav2" / "timeline.csv");
  const auto found = FindRunMcap(d / "uav2");
  ASSERT_TRUE(found);
  EXPECT_EQ(found->second, "/uav2");
  ExpectSameCsv(ReadRunTimeline(d / "uav2"), ParseRunMcap(bytes, "t.mcap", "/uav2").timeline);
  EXPECT_THROW((void)ParseRunMcap(bytes, "t.mcap", "/uav3"), InputError);
}

TEST(RunMcap, AMessageNotOfItsSchemaIsNamedByTopic) {
  io::mcap::Writer w(io::mcap::WriterOptions{});
  const std::uint16_t s = w.AddSchema("foxglove.PoseInFrame", "jsonschema", "{}");
  const std::uint16_t pose = w.AddChannel(s, "/uav/pose", "json");
  w.Write(pose, 0,
          R"({"pose":{"position":{"x":1,"y":2,"z":3},"orientation":{"x":0,"y":0,"z":0,"w":1}}})");
  w.Write(pose, 100000000, R"({"pose":{"position":{"x":1,"y":"two","z":3}}})");
  const std::string bytes = w.Finish();
  try {
    (void)ParseRunMcap(bytes, "f.mcap", "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "f.mcap: /uav/pose message 1: pose.position.y is not a finite number");
  }
  // A log from elsewhere (no eaae metadata): its first message is t = 0.
  io::mcap::Writer w2(io::mcap::WriterOptions{});
  const std::uint16_t s2 = w2.AddSchema("foxglove.PoseInFrame", "jsonschema", "{}");
  const std::uint16_t p2 = w2.AddChannel(s2, "/uav/pose", "json");
  for (int i = 0; i < 3; ++i) {
    w2.Write(
        p2, 1700000000000000000ull + 250000000ull * static_cast<std::uint64_t>(i),
        R"({"pose":{"position":{"x":1,"y":2,"z":3},"orientation":{"x":0,"y":0,"z":0.7071068,"w":0.7071068}}})");
  }
  const McapRun r = ParseRunMcap(w2.Finish(), "f.mcap", "");
  ASSERT_EQ(r.timeline.rows, 3u);
  EXPECT_EQ(*r.timeline.Find("t"), (std::vector<double>{0.0, 0.25, 0.5}));
  EXPECT_NEAR((*r.timeline.Find("yaw"))[0], 1.5708, 1e-12);
  EXPECT_TRUE(r.decisions.empty());
}

// The fuzzer's seeds are whole runs (a lone UAV's, uncompressed and zstd; a team's), so that
// its mutations start from files that read through every channel.
TEST(RunMcap, TheFuzzCorpusReadsWhole) {
  const fs::path dir = fs::path(EAAE_SOURCE_DIR) / "fuzz" / "corpus" / "mcap";
  int files = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    const std::string bytes = ReadAll(f.path());
    const bool team = f.path().filename().string().rfind("team", 0) == 0;
    const McapRun r = ParseRunMcap(bytes, f.path().string(), team ? "/uav2" : "");
    EXPECT_GT(r.timeline.rows, 5u) << f.path();
    EXPECT_EQ(r.decisions.size(), 1u) << f.path();
    EXPECT_EQ(r.voxels.rows, 3u) << f.path();
    ++files;
  }
  EXPECT_EQ(files, 3);
  // The regression: cut inside its first chunk.
  EXPECT_THROW((void)ParseRunMcap(ReadAll(fs::path(EAAE_SOURCE_DIR) / "fuzz" / "regressions" /
                                          "mcap" / "truncated_in_chunk.mcap"),
                                  "cut.mcap", ""),
               InputError);
}

}  // namespace
}  // namespace eaae
