#include "eaae/io/config_yaml.hpp"

#include <fmt/format.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/io/params_yaml.hpp"
#include "eaae/io/quadrotor_yaml.hpp"
#include "eaae/io/yaml_reader.hpp"

namespace eaae::io {
namespace {

// Every section but `quadrotor` (a whole quadrotor file, io/quadrotor_yaml): its name and the
// struct whose field list it is, in the order config.yaml is written.
template <typename Config, typename F>
void ForEachSection(Config& c, F&& f) {
  f("sensor", c.sensor);
  f("map", c.map);
  f("esdf", c.esdf);
  f("exploration", c.decision);
  f("planner", c.decision.planner);
  f("mission", c.mission);
  f("local_planner", c.local);
  f("battery", c.battery);
  f("simulation", c.sim);
  f("plant", c.plant);
}

constexpr const char* kPolicyKey = "policy";
constexpr const char* kSeedKey = "seed";
constexpr const char* kQuadrotorKey = "quadrotor";
constexpr double kMaxSeed = 9e15;  // integers a double holds exactly

}  // namespace

void ApplyConfigYaml(const std::string& text, const std::string& file, MissionConfig* c) {
  const YAML::Node root_node = ParseYaml(text, file);
  // An empty file is more likely a truncated or wrong one than a wish for the defaults.
  if (root_node.IsNull())
    throw InputError(file, 0, "empty file: no sections (write {} to override nothing)");
  const YamlMap root(root_node, file, "");
  std::vector<std::string> keys = {kQuadrotorKey, kPolicyKey, kSeedKey};
  ForEachSection(*c, [&](const char* name, auto&) { keys.emplace_back(name); });
  root.AllowOnly(keys);
  if (root.Has(kQuadrotorKey)) c->quad = ReadQuadrotor(root.Map(kQuadrotorKey));
  ForEachSection(*c, [&](const char* name, auto& params) {
    if (root.Has(name)) ReadSection(root.Map(name), name, &params);
  });
  if (root.Has(kPolicyKey)) c->policy = root.String(kPolicyKey);
  if (root.Has(kSeedKey)) {
    const double s = root.Double(kSeedKey);
    if (s < 0 || s != std::floor(s) || s > kMaxSeed)
      root.Fail(kSeedKey, "must be a non-negative integer");
    c->seed = static_cast<std::uint64_t>(s);
  }
}

std::string ConfigToYaml(const MissionConfig& config) {
  MissionConfig c = config;
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  e << YAML::Key << kPolicyKey << YAML::Value << c.policy;
  e << YAML::Key << kSeedKey << YAML::Value << c.seed;
  e << YAML::Key << kQuadrotorKey << YAML::Value << QuadrotorToYaml(c.quad);
  ForEachSection(c, [&](const char* name, auto& params) { WriteSection(&e, name, params); });
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string ConfigReferenceMarkdown() {
  MissionConfig defaults;
  defaults.Finalize();
  std::string md = "| key | default | allowed | meaning |\n|---|---|---|---|\n";
  md += fmt::format("| `{}` | {} | {} | the selection rule |\n", kPolicyKey, defaults.policy,
                    fmt::join(PolicyNames(), ", "));
  md += fmt::format("| `{}` | {} | integers in [0, 9e15] | drives every random stream |\n",
                    kSeedKey, defaults.seed);
  ForEachSection(defaults,
                 [&](const char* name, auto& params) { md += MarkdownRows(name, params); });
  return md;
}

}  // namespace eaae::io
