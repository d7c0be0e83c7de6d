// The config file read, written and described from MissionConfig's one field list.
#include <gtest/gtest.h>

#include <string>

#include "eaae/core/error.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/quadrotor_yaml.hpp"

namespace eaae::io {
namespace {

// Every quadrotor value changed from its default, to digits that 10 significant ones lose.
QuadrotorParams Unusual() {
  QuadrotorParams q;
  q.mass_kg = 0.81234567890123;
  q.inertia_kgm2 = Vec3(0.00271234567891, 0.0022, 0.0047);
  q.rotor_positions_B = {Vec3(0.08, -0.11, 0.01), Vec3(-0.08, 0.11, 0.01), Vec3(-0.08, -0.11, 0.01),
                         Vec3(0.08, 0.11, 0.01)};
  q.rotor_spin = Vec4(1, 1, -1, -1);
  q.thrust_map = Vec3(1.6e-6, 1e-5, -0.01);
  q.kappa_m = 0.019;
  q.motor_omega_min_radps = 120;
  q.motor_omega_max_radps = 3000;
  q.motor_tau_s = 0.04;
  q.thrust_min_n = 0.1;
  q.thrust_max_n = 9.0;
  q.body_rate_max_radps = Vec3(8, 8, 3);
  q.drag_linear = Vec3(0.2, 0.21, 0.35);
  q.drag_quadratic = Vec3(0.01, 0.011, 0.02);
  q.power = RotorPowerModel{6.1e-3, 1.9e-8, 7.9e-20};
  q.battery_energy_j = 80000;
  q.collision_radius_m = 0.3;
  q.controller.kp_acc = 9;
  q.controller.kd_acc = 5;
  q.controller.kp_att_xy = 11;
  q.controller.kp_att_z = 2.5;
  q.controller.kp_rate = Vec3(18, 19, 7);
  q.controller.compensate_drag = false;
  q.controller.ki_acc = 1.5;
  q.controller.integral_limit_mps2 = 2.0;
  return q;
}

void ExpectSame(const QuadrotorParams& a, const QuadrotorParams& b) {
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.inertia_kgm2, b.inertia_kgm2);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.rotor_positions_B[i], b.rotor_positions_B[i]) << i;
  EXPECT_EQ(a.rotor_spin, b.rotor_spin);
  EXPECT_EQ(a.thrust_map, b.thrust_map);
  EXPECT_EQ(a.kappa_m, b.kappa_m);
  EXPECT_EQ(a.motor_omega_min_radps, b.motor_omega_min_radps);
  EXPECT_EQ(a.motor_omega_max_radps, b.motor_omega_max_radps);
  EXPECT_EQ(a.motor_tau_s, b.motor_tau_s);
  EXPECT_EQ(a.thrust_min_n, b.thrust_min_n);
  EXPECT_EQ(a.thrust_max_n, b.thrust_max_n);
  EXPECT_EQ(a.body_rate_max_radps, b.body_rate_max_radps);
  EXPECT_EQ(a.drag_linear, b.drag_linear);
  EXPECT_EQ(a.drag_quadratic, b.drag_quadratic);
  EXPECT_EQ(a.power.c1, b.power.c1);
  EXPECT_EQ(a.power.c3, b.power.c3);
  EXPECT_EQ(a.power.c6, b.power.c6);
  EXPECT_EQ(a.battery_energy_j, b.battery_energy_j);
  EXPECT_EQ(a.collision_radius_m, b.collision_radius_m);
  EXPECT_EQ(a.controller.kp_acc, b.controller.kp_acc);
  EXPECT_EQ(a.controller.kd_acc, b.controller.kd_acc);
  EXPECT_EQ(a.controller.kp_att_xy, b.controller.kp_att_xy);
  EXPECT_EQ(a.controller.kp_att_z, b.controller.kp_att_z);
  EXPECT_EQ(a.controller.kp_rate, b.controller.kp_rate);
  EXPECT_EQ(a.controller.compensate_drag, b.controller.compensate_drag);
  EXPECT_EQ(a.controller.ki_acc, b.controller.ki_acc);
  EXPECT_EQ(a.controller.integral_limit_mps2, b.controller.integral_limit_mps2);
}

// Where an InputError points: its line, and whether its text names `key`.
InputError Refusal(const std::string& text) {
  MissionConfig c;
  try {
    ApplyConfigYaml(text, "c.yaml", &c);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return InputError("c.yaml", -1, "");
}

TEST(ConfigYaml, EveryQuadrotorValueReadsBackExactly) {
  MissionConfig written;
  written.quad = Unusual();
  written.seed = 123456789012345;
  written.policy = "classic";
  MissionConfig read;
  ApplyConfigYaml(ConfigToYaml(written), "written.yaml", &read);
  ExpectSame(read.quad, written.quad);
  EXPECT_EQ(read.seed, written.seed);
  EXPECT_EQ(read.policy, "classic");
  // The quadrotor alone, as a quadrotor file, is the same format.
  const std::string yaml = ConfigToYaml(written);
  const size_t from = yaml.find("quadrotor:");
  ASSERT_NE(from, std::string::npos);
  std::string quad_file;
  for (size_t at = yaml.find('\n', from) + 1; at < yaml.size();) {
    const size_t end = yaml.find('\n', at);
    const std::string line = yaml.substr(at, end - at);
    if (line.rfind("  ", 0) != 0) break;  // the next section
    quad_file += line.substr(2) + "\n";
    at = end + 1;
  }
  ExpectSame(ParseQuadrotorYaml(quad_file, "q.yaml"), written.quad);
}

// The text without the line of `key` (at its indentation) and the lines nested under it.
std::string Drop(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos) << key;
  if (at == std::string::npos) return text;
  const size_t indent = key.find_first_not_of(' ');
  size_t end = text.find('\n', at) + 1;
  while (end < text.size() && text.find_first_not_of(' ', end) - end > indent) {
    end = text.find('\n', end) + 1;
  }
  return text.substr(0, at) + text.substr(end);
}

TEST(ConfigYaml, AQuadrotorIsReadWholeButItsControllerAndRadiusMayBeLeftOut) {
  std::string quad = ConfigToYaml(MissionConfig{});
  quad = quad.substr(quad.find("quadrotor:"));
  quad = quad.substr(0, quad.find("\nsensor:") + 1);
  MissionConfig c;
  c.quad.controller.kp_acc = 4.0;  // a quadrotor without gains takes the defaults, not these
  c.quad.collision_radius_m = 0.4;
  ApplyConfigYaml(Drop(Drop(quad, "  controller:"), "  collision_radius_m:"), "c.yaml", &c);
  EXPECT_EQ(c.quad.controller.kp_acc, 4.0);
  EXPECT_EQ(c.quad.collision_radius_m, 0.4);
  for (const char* key : {"mass", "thrust_map", "rotor_positions", "power_coefficients"}) {
    SCOPED_TRACE(key);
    const InputError e = Refusal(Drop(quad, std::string("  ") + key + ":"));
    EXPECT_NE(e.message().find(std::string("missing key 'quadrotor.") + key + "'"),
              std::string::npos)
        << e.message();
  }
  const InputError e = Refusal(Drop(quad, "    c6:"));
  EXPECT_NE(e.message().find("missing key 'quadrotor.power_coefficients.c6'"), std::string::npos)
      << e.message();
}

TEST(ConfigYaml, ErrorsNameTheKeyAndItsLineAtEveryDepth) {
  std::string text = ConfigToYaml(MissionConfig{});
  auto line_of = [&](const std::string& s, const std::string& needle) {
    const size_t at = s.find(needle);
    return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(at), '\n'));
  };
  struct Case {
    std::string from, to, names;
  };
  const Case cases[] = {
      {"    kp_acc: 10\n", "    kp_acc: -1\n", "quadrotor.controller.kp_acc"},
      {"    c3: 1.875e-08\n", "    c3: -1e-8\n", "quadrotor.power_coefficients.c3"},
      {"  mass: 0.752\n", "  mass: 0\n", "quadrotor.mass"},
      {"  rotor_spin: [-1, -1, 1, 1]\n", "  rotor_spin: [-1, -0.5, 1, 1]\n",
       "quadrotor.rotor_spin[1]"},
      {"seed: 1\n", "seed: 1.5\n", "seed"},
      {"policy: eaae\n", "policy: bogus\n", "policy"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.names);
    std::string bad = text;
    const size_t at = bad.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    bad.replace(at, c.from.size(), c.to);
    const InputError e = Refusal(bad);
    EXPECT_EQ(e.file(), "c.yaml");
    EXPECT_EQ(e.line(), line_of(bad, c.to)) << e.message();
    EXPECT_NE(e.message().find(c.names), std::string::npos) << e.message();
  }
}

TEST(ConfigYaml, TheReferenceListsEveryKeyTheWriterWrites) {
  const std::string md = ConfigReferenceMarkdown();
  for (const char* key :
       {"`policy`", "`seed`", "`quadrotor.mass`", "`quadrotor.rotor_positions`",
        "`quadrotor.power_coefficients.c6`", "`quadrotor.controller.ki_acc`",
        "`quadrotor.collision_radius_m`", "`plant.payload_kg`", "`mission.max_time_s`"}) {
    EXPECT_NE(md.find(std::string("| ") + key + " |"), std::string::npos) << key;
  }
  // One row per key: as many rows as the written file has leaves. A list of maps (the
  // plant's payload events, empty by default) is one leaf, and its elements' keys have rows of
  // their own (`name[].field`).
  MissionConfig c;
  const std::string yaml = ConfigToYaml(c);
  int rows = 0, element_rows = 0;
  for (size_t at = md.find("\n| `"); at != std::string::npos; at = md.find("\n| `", at + 1)) {
    const std::string key = md.substr(at + 4, md.find('`', at + 4) - (at + 4));
    (key.find("[].") != std::string::npos ? element_rows : rows) += 1;
  }
  EXPECT_EQ(element_rows, 4);  // plant.payload_events[].t_s, at_W, radius_m, delta_kg
  // A leaf is `key: value`, or `key:` with a list under it (the rotor positions).
  int leaves = 0;
  for (size_t at = 0; at < yaml.size();) {
    const size_t end = yaml.find('\n', at);
    const std::string line = yaml.substr(at, end - at);
    const size_t next = yaml.find_first_not_of(' ', end + 1);
    if (line.find(": ") != std::string::npos ||
        (!line.empty() && line.back() == ':' && next < yaml.size() && yaml[next] == '-')) {
      ++leaves;
    }
    at = end + 1;
  }
  EXPECT_EQ(rows, leaves);
}

}  // namespace
}  // namespace eaae::io
