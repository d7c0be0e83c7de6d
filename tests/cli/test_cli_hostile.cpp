// Hostile input, for every command that reads a file: whatever the bytes, exit status 2 with one
// line on stderr naming the file, and no output folder written.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "cli_runner.hpp"

namespace eaae::test {
namespace {

struct Hostile {
  std::string name, text;
};

std::string RandomBytes(std::uint32_t seed, size_t n) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

std::string Nested(int depth) {
  return "name: " + std::string(depth, '[') + std::string(depth, ']') + "\n";
}

// YAML aliases nested nine deep: 10^9 strings if anything expanded them.
std::string Laughs() {
  std::ostringstream s;
  s << "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i < 9; ++i) {
    s << 'a' << i << ": &a" << i << " [";
    for (int k = 0; k < 10; ++k) s << (k == 0 ? "*a" : ", *a") << i - 1;
    s << "]\n";
  }
  return s.str();
}

// Every class of the issue, in a form each reader meets.
std::vector<Hostile> YamlCases(const std::string& valid_head) {
  return {
      {"empty", ""},
      {"random", RandomBytes(1, 4096)},
      {"random_text", "\x01\x02 :: -- [{ \x7f\n\t\t:"},
      {"deep_nesting", Nested(20000)},
      {"aliases", Laughs()},
      {"alias_loop", valid_head + "extra: &x [*x]\n"},
      {"nan", valid_head + "nan_here: .nan\n"},
      {"scalar_document", "42\n"},
      {"list_document", "- 1\n- 2\n"},
      {"binary_tag", "name: !!binary AAAA\n"},
      {"huge_number", valid_head + "big: 1e400\n"},
  };
}

void ExpectRefused(const CliResult& r, const std::string& file) {
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.rfind("eaae: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
}

TEST(Hostile, WorldFilesForScanDecideRunAndBatch) {
  const std::string dir = TempDir("hostile_world");
  const std::string head =
      "name: w\nbounds: {min: [-5, -5, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1], yaw: 0}\n";
  std::vector<Hostile> cases = YamlCases(head);
  cases.push_back(
      {"nan_bounds",
       "name: w\nbounds: {min: [.nan, -5, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1]}\n"});
  cases.push_back(
      {"inf_bounds",
       "name: w\nbounds: {min: [-.inf, -5, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1]}\n"});
  cases.push_back(
      {"nan_start", head.substr(0, head.find("start")) + "start: {position: [0, .nan, 1]}\n"});
  cases.push_back(
      {"past_max_voxels",
       "bounds: {min: [-1e6, -1e6, -1e6], max: [1e6, 1e6, 1e6]}\nstart: {position: [0, 0, 1]}\n"});
  cases.push_back({"wrong_type_obstacles", head + "obstacles: {type: box}\n"});
  cases.push_back(
      {"wrong_type_center", head + "obstacles:\n  - {type: box, center: here, size: [1, 1, 1]}\n"});
  cases.push_back(
      {"unknown_obstacle", head + "obstacles:\n  - {type: torus, center: [2, 2, 1]}\n"});
  cases.push_back(
      {"nan_obstacle",
       head + "obstacles:\n  - {type: cylinder, center: [2, 2, 1], radius: .nan, height: 2}\n"});
  for (const Hostile& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = dir + "/" + c.name + ".yaml";
    WriteFile(file, c.text);
    ExpectRefused(RunCli("scan --world " + file + " --pose 0,0,1,0"), c.name + ".yaml");
    if (c.name == "random" || c.name == "deep_nesting" || c.name == "past_max_voxels") {
      ExpectRefused(RunCli("decide --world " + file), c.name + ".yaml");
      ExpectRefused(RunCli("run --world " + file + " --out " + dir + "/out_" + c.name),
                    c.name + ".yaml");
      EXPECT_FALSE(std::filesystem::exists(dir + "/out_" + c.name));
      ExpectRefused(RunCli("batch --worlds " + file + " --policies eaae --runs 1 --out " + dir +
                           "/b_" + c.name),
                    c.name + ".yaml");
      EXPECT_FALSE(std::filesystem::exists(dir + "/b_" + c.name));
    }
  }
}

TEST(Hostile, PointClouds) {
  const std::string dir = TempDir("hostile_pcd");
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::vector<Hostile> cases = {
      {"empty", ""},
      {"random", RandomBytes(2, 3000)},
      {"absurd_points",
       head + "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\nDATA binary\n\x01\x02"},
      {"negative_points", head + "WIDTH -5\nHEIGHT 1\nPOINTS -5\nDATA ascii\n1 2 3\n"},
      {"inf_point", head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\ninf 1 1\n"},
      {"text_point", head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\none two three\n"},
      {"compressed",
       head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n\x01\x02\x03\x04"},
      {"size_mismatch",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS "
       "1\nDATA ascii\n1 1 1\n"},
  };
  for (const Hostile& c : cases) {
    SCOPED_TRACE(c.name);
    WriteFile(dir + "/" + c.name + ".pcd", c.text);
    const std::string world = dir + "/w_" + c.name + ".yaml";
    WriteFile(world,
              "name: w\nbounds: {min: [-5, -5, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1]}\n"
              "pointcloud: {file: " +
                  c.name + ".pcd}\n");
    const CliResult r = RunCli("scan --world " + world + " --pose 0,0,1,0");
    if (c.name == "inf_point") {
      // A point at infinity marks no voxel: dropped like NaN, the scene still loads.
      EXPECT_EQ(r.status, 0) << r.err;
      continue;
    }
    ExpectRefused(r, c.name + ".pcd");
  }
}

TEST(Hostile, TrajectoryAndQuadrotorFilesForEnergy) {
  const std::string dir = TempDir("hostile_energy");
  const std::string head = "t,x,y,z,vx,vy,vz,ax,ay,az,yaw\n";
  const std::string good = head + "0,0,0,1,0,0,0,0,0,0,0\n1,0,0,1,0,0,0,0,0,0,0\n";
  WriteFile(dir + "/good.csv", good);
  const std::vector<Hostile> csv = {
      {"empty", ""},
      {"random", RandomBytes(3, 5000)},
      {"nan", head + "0,0,0,1,0,0,0,0,0,0,0\n1,nan,0,1,0,0,0,0,0,0,0\n"},
      {"inf", head + "0,0,0,1,0,0,0,0,0,0,0\n1,0,0,inf,0,0,0,0,0,0,0\n"},
      {"huge", head + "0,0,0,1,0,0,0,0,0,0,0\n1,1e308,0,1,0,0,0,0,0,0,0\n"},
      {"absurd_duration", head + "0,0,0,1,0,0,0,0,0,0,0\n1e12,0,0,1,0,0,0,0,0,0,0\n"},
      {"wrong_type", head + "0,0,0,1,0,0,0,0,0,0,0\n1,a,b,c,0,0,0,0,0,0,0\n"},
      {"header_only", head},
      {"time_backwards", head + "1,0,0,1,0,0,0,0,0,0,0\n0,0,0,1,0,0,0,0,0,0,0\n"},
  };
  for (const Hostile& c : csv) {
    SCOPED_TRACE(c.name);
    WriteFile(dir + "/" + c.name + ".csv", c.text);
    ExpectRefused(RunCli("energy --trajectory " + dir + "/" + c.name + ".csv --json"),
                  c.name + ".csv");
  }
  std::vector<Hostile> quad = YamlCases("mass: 0.752\n");
  quad.push_back(
      {"nan_mass", ReadFile(std::string(EAAE_SOURCE_DIR) + "/config/quadrotor.yaml") + "\n"});
  quad.back().text.replace(quad.back().text.find("mass:"), 5, "mass: .nan\nignored:");
  for (const Hostile& c : quad) {
    SCOPED_TRACE(c.name);
    WriteFile(dir + "/q_" + c.name + ".yaml", c.text);
    ExpectRefused(
        RunCli("energy --trajectory " + dir + "/good.csv --quad " + dir + "/q_" + c.name + ".yaml"),
        "q_" + c.name + ".yaml");
  }
}

TEST(Hostile, ConfigFilesForRunAndBatch) {
  const std::string dir = TempDir("hostile_config");
  std::vector<Hostile> cases = YamlCases("mission: {max_time_s: 10}\n");
  cases.push_back({"nan_value", "sensor: {depth_noise_k: .nan}\n"});
  cases.push_back({"inf_value", "mission: {max_time_s: .inf}\n"});
  cases.push_back({"wrong_type", "sensor: {width: wide}\n"});
  cases.push_back({"section_not_map", "sensor: [1, 2]\n"});
  cases.push_back({"unknown_section", "camera: {width: 10}\n"});
  cases.push_back({"absurd_camera", "sensor: {width: 1000000000, height: 1000000000}\n"});
  cases.push_back({"past_max_voxels", "map: {max_voxels: 10}\n"});
  cases.push_back({"backend", "map: {backend: quadtree}\n"});
  // Each field alone in range, together past what the distance field holds.
  cases.push_back({"esdf_cap_voxels", "esdf: {max_distance_m: 20}\nmap: {resolution_m: 0.05}\n"});
  for (const Hostile& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = dir + "/" + c.name + ".yaml";
    WriteFile(file, c.text);
    // A budget smaller than the world is the world's error, naming the parameter.
    const std::string names = c.name == "past_max_voxels" ? "map.max_voxels" : c.name + ".yaml";
    ExpectRefused(RunCli("run --world simple --config " + file + " --out " + dir + "/o_" + c.name),
                  names);
    EXPECT_FALSE(std::filesystem::exists(dir + "/o_" + c.name));
  }
  WriteFile(dir + "/braces.yaml", "{}\n");  // overrides nothing, and says so
  const CliResult ok = RunCli("run --world simple --max-time 2 --no-picture --config " + dir +
                              "/braces.yaml --out " + dir + "/ok");
  EXPECT_EQ(ok.status, 0) << ok.err;
  for (const char* name : {"random", "nan_value", "past_max_voxels"}) {
    ExpectRefused(RunCli("batch --worlds simple --policies eaae --runs 1 --config " + dir + "/" +
                         name + ".yaml --out " + dir + "/b"),
                  std::string(name) == "past_max_voxels" ? std::string("map.max_voxels")
                                                         : std::string(name) + ".yaml");
    EXPECT_FALSE(std::filesystem::exists(dir + "/b"));
  }
}

TEST(Hostile, ResultsAndSummariesForReport) {
  const std::string dir = TempDir("hostile_report");
  const std::string header =
      "world,policy,seed,termination,explore_time_s,energy_j,mean_power_w,distance_m,explored_"
      "fraction,"
      "entropy_bits_per_cell,collisions,decisions,wall_time_s\n";
  const std::vector<Hostile> cases = {
      {"empty", ""},
      {"random", RandomBytes(4, 2000)},
      {"nan", header + "simple,eaae,1,complete,nan,1,1,1,1,1,0,1,1\n"},
      {"inf", header + "simple,eaae,1,complete,1,inf,1,1,1,1,0,1,1\n"},
      {"wrong_type", header + "simple,eaae,one,complete,1,1,1,1,1,1,0,1,1\n"},
      {"short_row", header + "simple,eaae\n"},
      {"absurd_count", header + "simple,eaae,1,complete,1,1,1,1,1,1,1e300,1,1\n"},
      // Not UTF-8: the name would reach the figures' JSON, which refuses it (exit 1 before).
      {"name_not_utf8", header + "sim\xffple,eaae,1,complete,1,1,1,1,1,1,0,1,1\n"},
      {"space_before_number", header + "simple,eaae,1,complete, 1,1,1,1,1,1,0,1,1\n"},
  };
  for (const Hostile& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string d = dir + "/" + c.name;
    std::filesystem::create_directories(d);
    WriteFile(d + "/results.csv", c.text);
    ExpectRefused(RunCli("report " + d), "results.csv");
    EXPECT_FALSE(std::filesystem::exists(d + "/report.md"));
  }
}

// ---------------------------------------------------------------------------------------------
// A run's own files read back (view, report, batch): damaged ones are exit 2 naming the file and
// the field or line, and nothing is written.

namespace fs = std::filesystem;

// One short mission's folder, flown once for the tests below.
const std::string& BaseRun() {
  static const std::string run = [] {
    const std::string d = TempDir("hostile_base_run") + "/run";
    const CliResult r = RunCli("run --world simple --max-time 3 --no-picture --out " + d);
    EXPECT_EQ(r.status, 0) << r.err;
    return d;
  }();
  return run;
}

std::string CopyOfRun(const std::string& to) {
  fs::remove_all(to);
  fs::create_directories(fs::path(to).parent_path());
  fs::copy(BaseRun(), to, fs::copy_options::recursive);
  return to;
}

// The text with line `n` (1-based) replaced.
std::string WithLine(const std::string& text, int n, const std::string& line) {
  std::istringstream in(text);
  std::string l, out;
  for (int k = 1; std::getline(in, l); ++k) out += (k == n ? line : l) + "\n";
  return out;
}

void EditJson(const std::string& file, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(ReadFile(file));
  edit(j);
  WriteFile(file, j.dump());
}

TEST(Hostile, DamagedRunFoldersForView) {
  const std::string dir = TempDir("hostile_view");
  struct Case {
    std::string name;
    std::function<void(const std::string&)> damage;
    std::string names;  // what the one line must name
  };
  const std::vector<Case> cases = {
      {"summary_truncated",
       [](const std::string& d) {
         const std::string s = ReadFile(d + "/summary.json");
         WriteFile(d + "/summary.json", s.substr(0, s.size() / 2));
       },
       "summary.json"},
      {"summary_wrong_type",
       [](const std::string& d) {
         EditJson(d + "/summary.json", [](nlohmann::json& j) { j["energy_j"] = "lots"; });
       },
       "summary.json: field 'energy_j'"},
      {"summary_seed_negative",
       [](const std::string& d) {
         EditJson(d + "/summary.json", [](nlohmann::json& j) { j["seed"] = -3; });
       },
       "field 'seed'"},
      {"summary_not_object", [](const std::string& d) { WriteFile(d + "/summary.json", "[1]"); },
       "summary.json"},
      {"decisions_truncated",
       [](const std::string& d) {
         const std::string s = ReadFile(d + "/decisions.json");
         WriteFile(d + "/decisions.json", s.substr(0, s.size() - 7));
       },
       "decisions.json"},
      {"decisions_chosen_wrong_type",
       [](const std::string& d) {
         EditJson(d + "/decisions.json", [](nlohmann::json& j) { j[0]["chosen"] = "first"; });
       },
       "decisions.json: field '[0].chosen'"},
      {"decisions_chosen_out_of_range",
       [](const std::string& d) {
         EditJson(d + "/decisions.json", [](nlohmann::json& j) { j[0]["chosen"] = 1e300; });
       },
       "field '[0].chosen'"},
      {"decisions_position_short",
       [](const std::string& d) {
         EditJson(d + "/decisions.json", [](nlohmann::json& j) {
           j[0]["position"] = nlohmann::json::array({1, 2});
         });
       },
       "field '[0].position'"},
      {"timeline_garbage_cell",
       [](const std::string& d) {
         WriteFile(d + "/timeline.csv",
                   WithLine(ReadFile(d + "/timeline.csv"), 4, "0.3,0,0,1,0,0,0,0,12x,1,0.01"));
       },
       "timeline.csv:4"},
      {"timeline_empty_cell",
       [](const std::string& d) {
         WriteFile(d + "/timeline.csv",
                   WithLine(ReadFile(d + "/timeline.csv"), 3, "0.2,0,0,1,0,0,0,0,,1,0.01"));
       },
       "timeline.csv:3"},
      {"timeline_nan",
       [](const std::string& d) {
         WriteFile(d + "/timeline.csv",
                   WithLine(ReadFile(d + "/timeline.csv"), 2, "0.1,nan,0,1,0,0,0,0,100,1,0.01"));
       },
       "timeline.csv:2"},
      {"timeline_far_away",
       [](const std::string& d) {
         WriteFile(d + "/timeline.csv",
                   WithLine(ReadFile(d + "/timeline.csv"), 2, "0.1,1e300,0,1,0,0,0,0,100,1,0.01"));
       },
       "timeline.csv:2"},
      // An int would not hold the key of a voxel this far out (it was converted unchecked).
      {"voxel_far_away",
       [](const std::string& d) {
         WriteFile(d + "/voxels.csv",
                   WithLine(ReadFile(d + "/voxels.csv"), 2, "1e300,0.05,0.05,1.0"));
       },
       "voxels.csv:2"},
      {"voxel_time_huge",
       [](const std::string& d) {
         WriteFile(d + "/voxels.csv", WithLine(ReadFile(d + "/voxels.csv"), 3, "1,1,1,1e12"));
       },
       "voxels.csv:3"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string run = CopyOfRun(dir + "/" + c.name);
    c.damage(run);
    ExpectRefused(RunCli("view " + run), c.names);
    EXPECT_FALSE(fs::exists(run + "/replay.html"));
  }
  // Null where nothing applies is no damage: a decision that chose nothing still draws.
  const std::string ok = CopyOfRun(dir + "/chosen_null");
  EditJson(ok + "/decisions.json", [](nlohmann::json& j) {
    for (nlohmann::json& d : j) d["chosen"] = nullptr;
  });
  const CliResult r = RunCli("view " + ok);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(ok + "/replay.html"));
}

// A batch folder of three runs: report skips the damaged ones, one stderr line each naming the
// run and why, and reports the rest; with none left it is exit 2 in one line.
TEST(Hostile, ReportSkipsDamagedRunsNamingEach) {
  const std::string dir = TempDir("hostile_report_runs");
  for (int seed = 1; seed <= 3; ++seed) {
    const std::string run = CopyOfRun(dir + "/b/simple/eaae/" + std::to_string(seed));
    EditJson(run + "/summary.json", [&](nlohmann::json& j) { j["seed"] = seed; });
  }
  EditJson(dir + "/b/simple/eaae/2/summary.json",
           [](nlohmann::json& j) { j["collisions"] = "none"; });
  const std::string tl = dir + "/b/simple/eaae/3/timeline.csv";
  WriteFile(tl, WithLine(ReadFile(tl), 6, "0.5,0,0,1,0,0,0,0,x,1,0.01"));
  const CliResult r = RunCli("report " + dir + "/b");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("report: 1 runs"), std::string::npos) << r.out;
  std::istringstream lines(r.err);
  std::vector<std::string> err;
  for (std::string l; std::getline(lines, l);) {
    if (l.find("skipped run") != std::string::npos) err.push_back(l);
  }
  ASSERT_EQ(err.size(), 2u) << r.err;
  EXPECT_NE(err[0].find("simple/eaae/2"), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("field 'collisions'"), std::string::npos) << err[0];
  EXPECT_NE(err[1].find("simple/eaae/3"), std::string::npos) << err[1];
  EXPECT_NE(err[1].find("timeline.csv:6"), std::string::npos) << err[1];
  const std::string md = ReadFile(dir + "/b/report.md");
  EXPECT_NE(md.find("| simple | eaae | 1 |"), std::string::npos) << md;

  // Nothing left to report: exit 2, one line, naming the first skipped run.
  EditJson(dir + "/b/simple/eaae/1/summary.json", [](nlohmann::json& j) { j["world"] = 7; });
  fs::remove(dir + "/b/report.md");
  const CliResult none = RunCli("report " + dir + "/b");
  ExpectRefused(none, "field 'world'");
  EXPECT_FALSE(fs::exists(dir + "/b/report.md"));
}

TEST(Hostile, DamagedBatchJsonStopsTheBatchNamingTheField) {
  const std::string dir = TempDir("hostile_batch_json");
  const std::string args = "batch --worlds simple --policies eaae --runs 1 --max-time 1 --out ";
  const std::vector<Hostile> cases = {
      {"truncated", "{\"config\": \"\", \"max_ti"},
      {"list", "[1, 2]"},
      {"config_wrong_type", "{\"config\": 5, \"max_time_s\": 1}"},
      {"max_time_wrong_type", "{\"config\": \"\", \"max_time_s\": \"one\"}"},
      {"no_max_time", "{\"config\": \"\"}"},
  };
  for (const Hostile& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string b = dir + "/" + c.name;
    fs::create_directories(b);
    WriteFile(b + "/batch.json", c.text);
    const CliResult r = RunCli(args + b);
    ExpectRefused(r, "batch.json");
    if (c.name == "config_wrong_type") {
      EXPECT_NE(r.err.find("'config'"), std::string::npos);
    }
    if (c.name == "max_time_wrong_type") {
      EXPECT_NE(r.err.find("'max_time_s'"), std::string::npos);
    }
    EXPECT_EQ(ReadFile(b + "/batch.json"), c.text);  // left as it was
    EXPECT_FALSE(fs::exists(b + "/results.csv"));
    EXPECT_FALSE(fs::exists(b + "/simple"));
  }
}

TEST(Hostile, ScanPoseIsRangeCheckedAsDecides) {
  for (const char* pose : {"100,0,1,0", "0,0,1e300,0", "-1e308,0,1,0", "0,0,-5,0"}) {
    SCOPED_TRACE(pose);
    ExpectRefused(RunCli(std::string("scan --world pillars --pose ") + pose), "--pose");
    ExpectRefused(RunCli(std::string("decide --world pillars --pose ") + pose), "--pose");
  }
  // On the bounds but against a wall (simple is walled just outside its bounds).
  const CliResult in_wall = RunCli("scan --world simple --pose 10,0,1,0");
  ExpectRefused(in_wall, "--pose");
  EXPECT_EQ(RunCli("scan --world pillars --pose 0,0,1,0 --json").status, 0);
}

TEST(Hostile, NonFiniteOptionValuesAreUsageErrors) {
  const std::string traj = std::string(EAAE_SOURCE_DIR) + "/examples/figure8.csv";
  for (const std::string& args :
       {"energy --trajectory " + traj + " --physics-hz nan",
        "energy --trajectory " + traj + " --physics-hz inf",
        std::string("decide --world simple --soc nan"),
        std::string("run --world simple --max-time nan --out /nonexistent/x"),
        std::string("run --world simple --tour-at nan --out /nonexistent/x"),
        std::string("batch --worlds simple --policies eaae --runs 1 --max-time nan --out "
                    "/nonexistent/x")}) {
    SCOPED_TRACE(args);
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("not a finite number"), std::string::npos) << r.err;
  }
}

TEST(Hostile, FlagsSettingConfigFieldsCheckThemAsTheFieldListDoes) {
  // mission.max_time_s is in (0, 1e6], exploration.top_k a whole number in [1, 100].
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"run --world simple --max-time 0 --out /nonexistent/x", "'0' must be in (0, 1000000]"},
           {"batch --worlds simple --policies eaae --runs 1 --max-time 2e6 --out /nonexistent/x",
            "'2e6' must be in (0, 1000000]"},
           {"decide --world simple --top-k 101", "'101' must be in [1, 100]"},
           {"decide --world simple --top-k 2.5", "'2.5' is not a whole number"}}) {
    SCOPED_TRACE(args);
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
  // And the field's own description in the help.
  const CliResult help = RunCli("run --help");
  EXPECT_NE(help.out.find("mission time limit, s (mission.max_time_s)"), std::string::npos)
      << help.out;
}

}  // namespace
}  // namespace eaae::test
