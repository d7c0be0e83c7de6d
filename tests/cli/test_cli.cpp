#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace eaae::test {
namespace {

const std::string kHeader = "t,x,y,z,vx,vy,vz,ax,ay,az,yaw\n";

// Bad input: exit 2 with exactly one line on stderr that names the file (and the line).
void ExpectBadInput(const CliResult& r, const std::string& must_contain) {
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  EXPECT_NE(r.err.find(must_contain), std::string::npos) << r.err;
}

TEST(Cli, HelpAndVersion) {
  EXPECT_EQ(RunCli("--help").status, 0);
  const CliResult v = RunCli("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.out.find("eaae"), std::string::npos);
  EXPECT_EQ(RunCli("energy --help").status, 0);
  EXPECT_EQ(RunCli("").status, 2);
  EXPECT_EQ(RunCli("no-such-command").status, 2);
}

// The README's config reference is the table the parameter field lists make.
TEST(Cli, ReadmeConfigReferenceIsTheSchemas) {
  const CliResult r = RunCli("config --reference");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string readme = ReadFile(std::string(EAAE_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- config-reference:begin (eaae config --reference) -->\n";
  const std::string end = "<!-- config-reference:end -->";
  const size_t a = readme.find(begin), b = readme.find(end);
  ASSERT_NE(a, std::string::npos) << "README.md has no " << begin;
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(readme.substr(a + begin.size(), b - a - begin.size()), r.out)
      << "README.md's config reference differs from `eaae config --reference`";
}

TEST(Cli, ConfigPrintsEveryDefault) {
  const CliResult r = RunCli("config");
  ASSERT_EQ(r.status, 0) << r.err;
  const CliResult again = RunCli("config --help");
  EXPECT_EQ(again.status, 0);
  for (const char* key : {"sensor:", "map:", "exploration:", "planner:", "mission:",
                          "local_planner:", "threads:", "global_planner: kinodynamic"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
}

TEST(CliEnergy, HoverJson) {
  const std::string dir = TempDir("energy");
  WriteFile(dir + "/hover.csv", kHeader + "0,0,0,1,0,0,0,0,0,0,0\n10,0,0,1,0,0,0,0,0,0,0\n");
  const CliResult r = RunCli("energy --trajectory " + dir + "/hover.csv --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"energy_j", "duration_s", "mean_power_w", "peak_power_w", "max_position_error_m"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_NEAR(j["energy_j"].get<double>(), 1231.0, 12.3);
  EXPECT_NEAR(j["duration_s"].get<double>(), 10.0, 1e-9);
}

TEST(CliEnergy, ShippedExampleFlies) {
  const CliResult r = RunCli("energy --trajectory " EAAE_SOURCE_DIR "/examples/figure8.csv --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["max_position_error_m"].get<double>(), 0.15);
}

TEST(CliEnergy, AConfigsPlantFliesTheTrajectoryBesideThePrediction) {
  const std::string dir = TempDir("energy_plant");
  WriteFile(dir + "/hover.csv", kHeader + "0,0,0,1,0,0,0,0,0,0,0\n10,0,0,1,0,0,0,0,0,0,0\n");
  WriteFile(dir + "/model.yaml", "{}\n");
  WriteFile(dir + "/loaded.yaml", "plant: {payload_kg: 0.15}\n");
  const std::string fly = "energy --trajectory " + dir + "/hover.csv --json --config " + dir;
  // The default plant is the model: the same flight, the same energy.
  CliResult r = RunCli(fly + "/model.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  const double predicted = j["energy_exact_j"].get<double>();
  EXPECT_NEAR(j["plant"]["energy_j"].get<double>(), predicted, 1e-9 * predicted);
  // 0.15 kg the model does not know: the hover of m + 0.15 kg, 4 P(w((m + 0.15) g / 4)) for 10 s
  // (156.2 W), against the model's 123.1 W.
  r = RunCli(fly + "/loaded.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["plant"]["mean_power_w"].get<double>(), 156.2, 0.01 * 156.2);
  EXPECT_NEAR(j["plant"]["prediction_relative_error"].get<double>(), 123.1 / 156.2 - 1.0, 0.01);
  // One model only: --quad and --config together are a usage error.
  EXPECT_EQ(RunCli(fly + "/loaded.yaml --quad " + dir + "/q.yaml").status, 2);
}

// eaae plant: the hover's power as predicted and as flown, and the pack at that draw. With no
// resistance the time to cut-off has a closed form (tests/dynamics/test_cells.cpp); here the
// reference pack's, against the model battery's energy-basis endurance.
TEST(CliPlant, AHoverGivesThePowerBothWaysAndThePacksEndurance) {
  const std::string dir = TempDir("plant_hover");
  WriteFile(dir + "/cells.yaml", "plant: {cells: {enabled: true}}\n");
  WriteFile(dir + "/loaded.yaml",
            "plant: {payload_kg: 0.15, cells: {enabled: true, capacity_factor: 0.8}}\n"
            "battery: {avionics_power_w: 15}\n");
  WriteFile(dir + "/none.yaml", "{}\n");
  CliResult r = RunCli("plant --hover 20 --json --config " + dir + "/cells.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  const double p = j["model_power_w"].get<double>();
  EXPECT_NEAR(p, 123.1, 0.01 * 123.1);  // the reference hover, 4 P(w(m g / 4))
  EXPECT_NEAR(j["plant_power_w"].get<double>(), p, 1e-9 * p);
  EXPECT_TRUE(j["cells"].get<bool>());
  // Full: 4 x 4.20 V open-circuit, sagged by I R0 (R0 = 4 x 0.01 ohm) at the current P / V.
  const double v = j["full"]["voltage_v"].get<double>(), i = j["full"]["current_a"].get<double>();
  EXPECT_NEAR(v * i, p, 1e-6 * p);
  EXPECT_NEAR(16.8 - v, i * 0.04, 1e-9);
  const double with_cells = j["endurance_s"].get<double>();
  r = RunCli("plant --hover 20 --json --config " + dir + "/none.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["cells"].get<bool>());
  EXPECT_NEAR(j["endurance_s"].get<double>(), 95904.0 / p, 1e-6 * 95904.0 / p);
  // The cut-off comes before the energy basis's empty (resistive loss, charge left at cut-off).
  EXPECT_LT(with_cells, j["endurance_s"].get<double>());
  EXPECT_GT(with_cells, 0.9 * j["endurance_s"].get<double>());
  // A payload, avionics and an aged pack: more power, a shorter flight.
  r = RunCli("plant --hover 20 --json --config " + dir + "/loaded.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["plant_power_w"].get<double>(), 156.2, 0.01 * 156.2);
  EXPECT_NEAR(j["load_w"].get<double>(), j["plant_power_w"].get<double>() + 15.0, 1e-9);
  EXPECT_LT(j["endurance_s"].get<double>(), 0.8 * with_cells * p / j["load_w"].get<double>());
  // Bad input: the file and key named, exit 2.
  WriteFile(dir + "/bad.yaml", "plant: {cells: {capacity_factor: 1.5}}\n");
  r = RunCli("plant --config " + dir + "/bad.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("plant.cells.capacity_factor"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:1"), std::string::npos) << r.err;
}

TEST(CliEnergy, BadTrajectoryFilesExit2NamingFileAndLine) {
  const std::string dir = TempDir("energy_bad");
  const std::string good_row = "0,0,0,1,0,0,0,0,0,0,0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"missing_column.csv",
       "t,x,y,z,vx,vy,vz,ax,ay,az\n0,0,0,1,0,0,0,0,0,0\n1,0,0,1,0,0,0,0,0,0\n"},
      {"time.csv", kHeader + good_row + good_row},
      {"nan.csv", kHeader + good_row + "1,0,nan,1,0,0,0,0,0,0,0\n"},
      {"empty.csv", ""},
      {"one_row.csv", kHeader + good_row},
      {"binary.csv", std::string("\x7f"
                                 "ELF\x02\x01\x01\0\0\0",
                                 10)},
  };
  for (const auto& [name, content] : cases) {
    WriteFile(dir + "/" + name, content);
    SCOPED_TRACE(name);
    ExpectBadInput(RunCli("energy --trajectory " + dir + "/" + name), name);
  }
  ExpectBadInput(RunCli("energy --trajectory " + dir + "/time.csv"), "time.csv:3:");
  ExpectBadInput(RunCli("energy --trajectory " + dir + "/does_not_exist.csv"),
                 "does_not_exist.csv");
}

TEST(CliEnergy, BadQuadrotorFilesExit2NamingFileAndLine) {
  const std::string dir = TempDir("quad_bad");
  WriteFile(dir + "/hover.csv", kHeader + "0,0,0,1,0,0,0,0,0,0,0\n1,0,0,1,0,0,0,0,0,0,0\n");
  std::string quad = ReadFile(EAAE_SOURCE_DIR "/config/quadrotor.yaml");
  ASSERT_FALSE(quad.empty());
  // The shipped copy is accepted and gives the same answer as the built-in default.
  const CliResult ok = RunCli("energy --json --trajectory " + dir +
                              "/hover.csv --quad " EAAE_SOURCE_DIR "/config/quadrotor.yaml");
  const CliResult builtin = RunCli("energy --json --trajectory " + dir + "/hover.csv");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(nlohmann::json::parse(ok.out)["energy_j"],
            nlohmann::json::parse(builtin.out)["energy_j"]);

  const size_t mass_pos = quad.find("mass: 0.752");
  ASSERT_NE(mass_pos, std::string::npos);
  const int mass_line =
      1 + static_cast<int>(std::count(quad.begin(), quad.begin() + mass_pos, '\n'));
  std::string negative = quad;
  negative.replace(mass_pos, 11, "mass: -0.752");
  WriteFile(dir + "/negative_mass.yaml", negative);
  ExpectBadInput(
      RunCli("energy --trajectory " + dir + "/hover.csv --quad " + dir + "/negative_mass.yaml"),
      "negative_mass.yaml:" + std::to_string(mass_line) + ":");
  std::string missing = quad;
  missing.replace(mass_pos, 11, "# no mass");
  WriteFile(dir + "/missing.yaml", missing);
  ExpectBadInput(
      RunCli("energy --trajectory " + dir + "/hover.csv --quad " + dir + "/missing.yaml"),
      "missing key 'mass'");
  WriteFile(dir + "/garbage.yaml", "mass: [1, 2\n  inertia: {");
  ExpectBadInput(
      RunCli("energy --trajectory " + dir + "/hover.csv --quad " + dir + "/garbage.yaml"),
      "garbage.yaml:");
  WriteFile(dir + "/unknown.yaml", quad + "\nwingspan: 3\n");
  ExpectBadInput(
      RunCli("energy --trajectory " + dir + "/hover.csv --quad " + dir + "/unknown.yaml"),
      "unknown key 'wingspan'");
}

}  // namespace
}  // namespace eaae::test
