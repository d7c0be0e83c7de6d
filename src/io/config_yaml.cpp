#include "eaae/io/config_yaml.hpp"

#include <fmt/format.h>

#include "eaae/core/error.hpp"
#include "eaae/io/quadrotor_yaml.hpp"
#include "eaae/io/yaml_reader.hpp"

namespace eaae::io {
namespace {

void ReadSensor(const YamlMap& m, CameraParams* s) {
  m.AllowOnly({"width", "height", "hfov_rad", "range_min_m", "range_max_m", "rate_hz",
               "depth_noise_k", "dropout_probability", "spurious_points_per_frame", "offset_m",
               "pitch_rad", "threads"});
  s->width = m.Int("width", s->width);
  s->height = m.Int("height", s->height);
  s->hfov_rad = m.Double("hfov_rad", s->hfov_rad);
  s->range_min_m = m.Double("range_min_m", s->range_min_m);
  s->range_max_m = m.Double("range_max_m", s->range_max_m);
  s->rate_hz = m.Double("rate_hz", s->rate_hz);
  s->depth_noise_k = m.Double("depth_noise_k", s->depth_noise_k);
  s->dropout_probability = m.Double("dropout_probability", s->dropout_probability);
  s->spurious_points_per_frame = m.Int("spurious_points_per_frame", s->spurious_points_per_frame);
  if (m.Has("offset_m")) s->offset_B = m.Vector3("offset_m");
  s->pitch_rad = m.Double("pitch_rad", s->pitch_rad);
  s->threads = m.Int("threads", s->threads);
  ValidateAt(m, "sensor", [&] { s->Validate(); });
}

void ReadMap(const YamlMap& m, MapParams* p) {
  m.AllowOnly({"resolution_m", "backend", "max_voxels", "threads"});
  p->resolution_m = m.Double("resolution_m", p->resolution_m);
  p->threads = m.Int("threads", p->threads);
  p->max_voxels = m.Double("max_voxels", p->max_voxels);
  if (m.Has("backend")) {
    const std::string b = m.String("backend");
    if (b == "native") {
      p->backend = MapBackend::kNative;
    } else if (b == "octomap") {
      p->backend = MapBackend::kOctomap;
    } else {
      m.Fail("backend", fmt::format("must be native or octomap, got '{}'", b.substr(0, 40)));
    }
  }
  ValidateAt(m, "map", [&] { p->Validate(); });
}

void ReadExploration(const YamlMap& m, DecisionParams* d) {
  m.AllowOnly({"top_k", "min_cluster_size", "viewpoints_per_candidate", "threads",
               "feasibility_radius_m", "samples_per_ring", "max_scored_points", "lloyd_iterations",
               "clearance_margin_m"});
  d->top_k = m.Int("top_k", d->top_k);
  d->min_cluster_size = m.Int("min_cluster_size", d->min_cluster_size);
  d->viewpoints_per_candidate = m.Int("viewpoints_per_candidate", d->viewpoints_per_candidate);
  d->threads = m.Int("threads", d->threads);
  d->viewpoints.feasibility_radius_m =
      m.Double("feasibility_radius_m", d->viewpoints.feasibility_radius_m);
  d->viewpoints.samples_per_ring = m.Int("samples_per_ring", d->viewpoints.samples_per_ring);
  d->viewpoints.max_scored_points = m.Int("max_scored_points", d->viewpoints.max_scored_points);
  d->clustering.lloyd_iterations = m.Int("lloyd_iterations", d->clustering.lloyd_iterations);
  d->clearance_margin_m = m.Double("clearance_margin_m", d->clearance_margin_m);
  ValidateAt(m, "exploration", [&] { d->Validate(); });
}

void ReadPlanner(const YamlMap& m, PlannerParams* p) {
  m.AllowOnly({"max_speed_mps", "max_acc_mps2", "max_yaw_rate_radps", "primitive_duration_s",
               "time_weight", "risk_weight", "heuristic_weight", "safe_distance_m",
               "closed_set_resolution_m", "goal_tolerance_m", "max_expansions", "timeout_ms",
               "check_dt_s", "max_refinements", "lattice_step_m"});
  p->max_speed_mps = m.Double("max_speed_mps", p->max_speed_mps);
  p->max_acc_mps2 = m.Double("max_acc_mps2", p->max_acc_mps2);
  p->max_yaw_rate_radps = m.Double("max_yaw_rate_radps", p->max_yaw_rate_radps);
  p->primitive_duration_s = m.Double("primitive_duration_s", p->primitive_duration_s);
  p->time_weight = m.Double("time_weight", p->time_weight);
  p->risk_weight = m.Double("risk_weight", p->risk_weight);
  p->heuristic_weight = m.Double("heuristic_weight", p->heuristic_weight);
  p->safe_distance_m = m.Double("safe_distance_m", p->safe_distance_m);
  p->closed_set_resolution_m = m.Double("closed_set_resolution_m", p->closed_set_resolution_m);
  p->goal_tolerance_m = m.Double("goal_tolerance_m", p->goal_tolerance_m);
  p->max_expansions = m.Int("max_expansions", p->max_expansions);
  p->timeout_ms = m.Double("timeout_ms", p->timeout_ms);
  p->check_dt_s = m.Double("check_dt_s", p->check_dt_s);
  p->max_refinements = m.Int("max_refinements", p->max_refinements);
  p->lattice_step_m = m.Double("lattice_step_m", p->lattice_step_m);
  ValidateAt(m, "planner", [&] { p->Validate(); });
}

void ReadMission(const YamlMap& m, MissionParams* p) {
  m.AllowOnly({"max_time_s", "stuck_time_s", "stuck_min_gain", "goal_tolerance_m",
               "cluster_seen_fraction", "safety_check_period_s", "decision_latency_s",
               "latency_spike_probability", "latency_spike_s", "max_replans_per_goal",
               "max_failed_decisions", "vehicle_free_radius_m", "timeline_dt_s",
               "use_local_planner", "local_replan_period_s"});
  p->max_time_s = m.Double("max_time_s", p->max_time_s);
  p->stuck_time_s = m.Double("stuck_time_s", p->stuck_time_s);
  p->stuck_min_gain = m.Double("stuck_min_gain", p->stuck_min_gain);
  p->goal_tolerance_m = m.Double("goal_tolerance_m", p->goal_tolerance_m);
  p->cluster_seen_fraction = m.Double("cluster_seen_fraction", p->cluster_seen_fraction);
  p->safety_check_period_s = m.Double("safety_check_period_s", p->safety_check_period_s);
  p->decision_latency_s = m.Double("decision_latency_s", p->decision_latency_s);
  p->latency_spike_probability =
      m.Double("latency_spike_probability", p->latency_spike_probability);
  p->latency_spike_s = m.Double("latency_spike_s", p->latency_spike_s);
  p->max_replans_per_goal = m.Int("max_replans_per_goal", p->max_replans_per_goal);
  p->max_failed_decisions = m.Int("max_failed_decisions", p->max_failed_decisions);
  p->vehicle_free_radius_m = m.Double("vehicle_free_radius_m", p->vehicle_free_radius_m);
  p->timeline_dt_s = m.Double("timeline_dt_s", p->timeline_dt_s);
  p->use_local_planner = m.Bool("use_local_planner", p->use_local_planner);
  p->local_replan_period_s = m.Double("local_replan_period_s", p->local_replan_period_s);
  ValidateAt(m, "mission", [&] { p->Validate(); });
}

// Speed and acceleration limits come from the planner section.
void ReadLocalPlanner(const YamlMap& m, LocalPlannerParams* p) {
  m.AllowOnly({"horizon_m", "knot_interval_s", "smoothness_weight", "collision_weight",
               "feasibility_weight", "fidelity_weight", "safe_distance_m", "max_iterations",
               "max_reallocations", "check_dt_s"});
  p->horizon_m = m.Double("horizon_m", p->horizon_m);
  p->knot_interval_s = m.Double("knot_interval_s", p->knot_interval_s);
  p->smoothness_weight = m.Double("smoothness_weight", p->smoothness_weight);
  p->collision_weight = m.Double("collision_weight", p->collision_weight);
  p->feasibility_weight = m.Double("feasibility_weight", p->feasibility_weight);
  p->fidelity_weight = m.Double("fidelity_weight", p->fidelity_weight);
  p->safe_distance_m = m.Double("safe_distance_m", p->safe_distance_m);
  p->max_iterations = m.Int("max_iterations", p->max_iterations);
  p->max_reallocations = m.Int("max_reallocations", p->max_reallocations);
  p->check_dt_s = m.Double("check_dt_s", p->check_dt_s);
  ValidateAt(m, "local_planner", [&] { p->Validate(); });
}

}  // namespace

void ApplyConfigYaml(const std::string& text, const std::string& file, MissionConfig* c) {
  const YAML::Node root_node = ParseYaml(text, file);
  // An empty file is more likely a truncated or wrong one than a wish for the defaults.
  if (root_node.IsNull())
    throw InputError(file, 0, "empty file: no sections (write {} to override nothing)");
  const YamlMap root(root_node, file, "");
  root.AllowOnly({"quadrotor", "sensor", "map", "exploration", "planner", "local_planner",
                  "mission", "policy", "seed"});
  if (root.Has("quadrotor")) c->quad = ReadQuadrotor(root.Map("quadrotor"));
  if (root.Has("sensor")) ReadSensor(root.Map("sensor"), &c->sensor);
  if (root.Has("map")) ReadMap(root.Map("map"), &c->map);
  if (root.Has("exploration")) ReadExploration(root.Map("exploration"), &c->decision);
  if (root.Has("planner")) ReadPlanner(root.Map("planner"), &c->decision.planner);
  if (root.Has("local_planner")) ReadLocalPlanner(root.Map("local_planner"), &c->local);
  if (root.Has("mission")) ReadMission(root.Map("mission"), &c->mission);
  if (root.Has("policy")) c->policy = root.String("policy");
  if (root.Has("seed")) {
    const double s = root.Double("seed");
    if (s < 0 || s != std::floor(s) || s > 9e15)
      root.Fail("seed", "must be a non-negative integer");
    c->seed = static_cast<std::uint64_t>(s);
  }
}

std::string ConfigToYaml(const MissionConfig& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  e << YAML::Key << "policy" << YAML::Value << c.policy;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "quadrotor" << YAML::Value << QuadrotorToYaml(c.quad);
  const CameraParams& s = c.sensor;
  e << YAML::Key << "sensor" << YAML::Value << YAML::BeginMap << YAML::Key << "width" << YAML::Value
    << s.width << YAML::Key << "height" << YAML::Value << s.height << YAML::Key << "hfov_rad"
    << YAML::Value << s.hfov_rad << YAML::Key << "range_min_m" << YAML::Value << s.range_min_m
    << YAML::Key << "range_max_m" << YAML::Value << s.range_max_m << YAML::Key << "rate_hz"
    << YAML::Value << s.rate_hz << YAML::Key << "depth_noise_k" << YAML::Value << s.depth_noise_k
    << YAML::Key << "dropout_probability" << YAML::Value << s.dropout_probability << YAML::Key
    << "spurious_points_per_frame" << YAML::Value << s.spurious_points_per_frame << YAML::Key
    << "offset_m" << YAML::Value << YAML::Flow
    << std::vector<double>{s.offset_B.x(), s.offset_B.y(), s.offset_B.z()} << YAML::Key
    << "pitch_rad" << YAML::Value << s.pitch_rad << YAML::Key << "threads" << YAML::Value
    << s.threads << YAML::EndMap;
  e << YAML::Key << "map" << YAML::Value << YAML::BeginMap << YAML::Key << "resolution_m"
    << YAML::Value << c.map.resolution_m << YAML::Key << "backend" << YAML::Value
    << (c.map.backend == MapBackend::kOctomap ? "octomap" : "native") << YAML::Key << "max_voxels"
    << YAML::Value << c.map.max_voxels << YAML::EndMap;
  const DecisionParams& d = c.decision;
  e << YAML::Key << "exploration" << YAML::Value << YAML::BeginMap << YAML::Key << "top_k"
    << YAML::Value << d.top_k << YAML::Key << "min_cluster_size" << YAML::Value
    << d.min_cluster_size << YAML::Key << "viewpoints_per_candidate" << YAML::Value
    << d.viewpoints_per_candidate << YAML::Key << "threads" << YAML::Value << d.threads << YAML::Key
    << "feasibility_radius_m" << YAML::Value << d.viewpoints.feasibility_radius_m << YAML::Key
    << "samples_per_ring" << YAML::Value << d.viewpoints.samples_per_ring << YAML::Key
    << "max_scored_points" << YAML::Value << d.viewpoints.max_scored_points << YAML::Key
    << "lloyd_iterations" << YAML::Value << d.clustering.lloyd_iterations << YAML::Key
    << "clearance_margin_m" << YAML::Value << d.clearance_margin_m << YAML::EndMap;
  const PlannerParams& p = d.planner;
  e << YAML::Key << "planner" << YAML::Value << YAML::BeginMap << YAML::Key << "max_speed_mps"
    << YAML::Value << p.max_speed_mps << YAML::Key << "max_acc_mps2" << YAML::Value
    << p.max_acc_mps2 << YAML::Key << "max_yaw_rate_radps" << YAML::Value << p.max_yaw_rate_radps
    << YAML::Key << "primitive_duration_s" << YAML::Value << p.primitive_duration_s << YAML::Key
    << "time_weight" << YAML::Value << p.time_weight << YAML::Key << "risk_weight" << YAML::Value
    << p.risk_weight << YAML::Key << "heuristic_weight" << YAML::Value << p.heuristic_weight
    << YAML::Key << "safe_distance_m" << YAML::Value << p.safe_distance_m << YAML::Key
    << "closed_set_resolution_m" << YAML::Value << p.closed_set_resolution_m << YAML::Key
    << "goal_tolerance_m" << YAML::Value << p.goal_tolerance_m << YAML::Key << "max_expansions"
    << YAML::Value << p.max_expansions << YAML::Key << "timeout_ms" << YAML::Value << p.timeout_ms
    << YAML::Key << "check_dt_s" << YAML::Value << p.check_dt_s << YAML::Key << "max_refinements"
    << YAML::Value << p.max_refinements << YAML::Key << "lattice_step_m" << YAML::Value
    << p.lattice_step_m << YAML::EndMap;
  const MissionParams& m = c.mission;
  e << YAML::Key << "mission" << YAML::Value << YAML::BeginMap << YAML::Key << "max_time_s"
    << YAML::Value << m.max_time_s << YAML::Key << "stuck_time_s" << YAML::Value << m.stuck_time_s
    << YAML::Key << "stuck_min_gain" << YAML::Value << m.stuck_min_gain << YAML::Key
    << "goal_tolerance_m" << YAML::Value << m.goal_tolerance_m << YAML::Key
    << "cluster_seen_fraction" << YAML::Value << m.cluster_seen_fraction << YAML::Key
    << "safety_check_period_s" << YAML::Value << m.safety_check_period_s << YAML::Key
    << "decision_latency_s" << YAML::Value << m.decision_latency_s << YAML::Key
    << "latency_spike_probability" << YAML::Value << m.latency_spike_probability << YAML::Key
    << "latency_spike_s" << YAML::Value << m.latency_spike_s << YAML::Key << "max_replans_per_goal"
    << YAML::Value << m.max_replans_per_goal << YAML::Key << "max_failed_decisions" << YAML::Value
    << m.max_failed_decisions << YAML::Key << "vehicle_free_radius_m" << YAML::Value
    << m.vehicle_free_radius_m << YAML::Key << "timeline_dt_s" << YAML::Value << m.timeline_dt_s
    << YAML::Key << "use_local_planner" << YAML::Value << m.use_local_planner << YAML::Key
    << "local_replan_period_s" << YAML::Value << m.local_replan_period_s << YAML::EndMap;
  const LocalPlannerParams& l = c.local;
  e << YAML::Key << "local_planner" << YAML::Value << YAML::BeginMap << YAML::Key << "horizon_m"
    << YAML::Value << l.horizon_m << YAML::Key << "knot_interval_s" << YAML::Value
    << l.knot_interval_s << YAML::Key << "smoothness_weight" << YAML::Value << l.smoothness_weight
    << YAML::Key << "collision_weight" << YAML::Value << l.collision_weight << YAML::Key
    << "feasibility_weight" << YAML::Value << l.feasibility_weight << YAML::Key << "fidelity_weight"
    << YAML::Value << l.fidelity_weight << YAML::Key << "safe_distance_m" << YAML::Value
    << l.safe_distance_m << YAML::Key << "max_iterations" << YAML::Value << l.max_iterations
    << YAML::Key << "max_reallocations" << YAML::Value << l.max_reallocations << YAML::Key
    << "check_dt_s" << YAML::Value << l.check_dt_s << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace eaae::io
