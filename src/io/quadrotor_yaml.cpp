#include "eaae/io/quadrotor_yaml.hpp"

#include <fmt/format.h>

namespace eaae::io {

int LineForParameter(const YamlMap& map, const std::string& prefix, const std::string& message) {
  // "quadrotor.mass = -1 must be > 0" -> key "mass" -> its line in the map.
  if (message.rfind(prefix + ".", 0) != 0) return map.Line();
  const size_t start = prefix.size() + 1;
  const size_t end = message.find_first_of(".[ ", start);
  const std::string key = message.substr(start, end - start);
  return map.LineOf(key.c_str());
}

QuadrotorParams ReadQuadrotor(const YamlMap& m) {
  m.AllowOnly({"mass", "inertia", "rotor_positions", "rotor_spin", "thrust_map", "kappa",
               "motor_omega_min", "motor_omega_max", "motor_tau", "thrust_min", "thrust_max",
               "body_rate_max", "drag_linear", "drag_quadratic", "power_coefficients",
               "battery_energy_j", "controller", "collision_radius_m"});
  QuadrotorParams q;
  q.mass_kg = m.Double("mass");
  q.inertia_kgm2 = m.Vector3("inertia");
  const auto rotors = m.Sequence("rotor_positions");
  if (rotors.size() != 4) m.Fail("rotor_positions", "must list exactly 4 rotors");
  for (int i = 0; i < 4; ++i) {
    YAML::Node holder;
    holder["p"] = rotors[i];
    const YamlMap wrap(holder, m.file(), fmt::format("rotor_positions[{}]", i));
    try {
      q.rotor_positions_B[i] = wrap.Vector3("p");
    } catch (const InputError&) {
      m.FailAt(rotors[i], fmt::format("'rotor_positions[{}]' must be a list of 3 numbers", i));
    }
  }
  const auto spin = m.Doubles("rotor_spin", 4);
  q.rotor_spin = Vec4(spin[0], spin[1], spin[2], spin[3]);
  q.thrust_map = m.Vector3("thrust_map");
  q.kappa_m = m.Double("kappa");
  q.motor_omega_min_radps = m.Double("motor_omega_min");
  q.motor_omega_max_radps = m.Double("motor_omega_max");
  q.motor_tau_s = m.Double("motor_tau");
  q.thrust_min_n = m.Double("thrust_min");
  q.thrust_max_n = m.Double("thrust_max");
  q.body_rate_max_radps = m.Vector3("body_rate_max");
  q.drag_linear = m.Vector3("drag_linear");
  q.drag_quadratic = m.Vector3("drag_quadratic");
  const YamlMap p = m.Map("power_coefficients");
  p.AllowOnly({"c1", "c3", "c6"});
  q.power.c1 = p.Double("c1");
  q.power.c3 = p.Double("c3");
  q.power.c6 = p.Double("c6");
  q.battery_energy_j = m.Double("battery_energy_j");
  q.collision_radius_m = m.Double("collision_radius_m", q.collision_radius_m);
  if (m.Has("controller")) {
    const YamlMap c = m.Map("controller");
    c.AllowOnly({"kp_acc", "kd_acc", "kp_att_xy", "kp_att_z", "kp_rate", "compensate_drag",
                 "ki_acc", "integral_limit_mps2"});
    ControllerParams& k = q.controller;
    k.kp_acc = c.Double("kp_acc", k.kp_acc);
    k.kd_acc = c.Double("kd_acc", k.kd_acc);
    k.kp_att_xy = c.Double("kp_att_xy", k.kp_att_xy);
    k.kp_att_z = c.Double("kp_att_z", k.kp_att_z);
    if (c.Has("kp_rate")) k.kp_rate = c.Vector3("kp_rate");
    k.compensate_drag = c.Bool("compensate_drag", k.compensate_drag);
    k.ki_acc = c.Double("ki_acc", k.ki_acc);
    k.integral_limit_mps2 = c.Double("integral_limit_mps2", k.integral_limit_mps2);
  }
  ValidateAt(m, "quadrotor", [&] { q.Validate(); });
  return q;
}

QuadrotorParams ParseQuadrotorYaml(const std::string& text, const std::string& file) {
  const YAML::Node root = ParseYaml(text, file);
  return ReadQuadrotor(YamlMap(root, file, ""));
}

QuadrotorParams LoadQuadrotorYaml(const std::string& path) {
  return ParseQuadrotorYaml(ReadTextFile(path), path);
}

namespace {
YAML::Node Seq(const Vec3& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(v[i]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
}  // namespace

YAML::Node QuadrotorToYaml(const QuadrotorParams& q) {
  YAML::Node n;
  n["mass"] = q.mass_kg;
  n["inertia"] = Seq(q.inertia_kgm2);
  YAML::Node rotors(YAML::NodeType::Sequence);
  for (const Vec3& r : q.rotor_positions_B) rotors.push_back(Seq(r));
  n["rotor_positions"] = rotors;
  YAML::Node spin(YAML::NodeType::Sequence);
  for (int i = 0; i < 4; ++i) spin.push_back(q.rotor_spin[i]);
  spin.SetStyle(YAML::EmitterStyle::Flow);
  n["rotor_spin"] = spin;
  n["thrust_map"] = Seq(q.thrust_map);
  n["kappa"] = q.kappa_m;
  n["motor_omega_min"] = q.motor_omega_min_radps;
  n["motor_omega_max"] = q.motor_omega_max_radps;
  n["motor_tau"] = q.motor_tau_s;
  n["thrust_min"] = q.thrust_min_n;
  n["thrust_max"] = q.thrust_max_n;
  n["body_rate_max"] = Seq(q.body_rate_max_radps);
  n["drag_linear"] = Seq(q.drag_linear);
  n["drag_quadratic"] = Seq(q.drag_quadratic);
  n["power_coefficients"]["c1"] = q.power.c1;
  n["power_coefficients"]["c3"] = q.power.c3;
  n["power_coefficients"]["c6"] = q.power.c6;
  n["battery_energy_j"] = q.battery_energy_j;
  n["collision_radius_m"] = q.collision_radius_m;
  n["controller"]["kp_acc"] = q.controller.kp_acc;
  n["controller"]["kd_acc"] = q.controller.kd_acc;
  n["controller"]["kp_att_xy"] = q.controller.kp_att_xy;
  n["controller"]["kp_att_z"] = q.controller.kp_att_z;
  n["controller"]["kp_rate"] = Seq(q.controller.kp_rate);
  n["controller"]["compensate_drag"] = q.controller.compensate_drag;
  n["controller"]["ki_acc"] = q.controller.ki_acc;
  n["controller"]["integral_limit_mps2"] = q.controller.integral_limit_mps2;
  return n;
}

}  // namespace eaae::io
