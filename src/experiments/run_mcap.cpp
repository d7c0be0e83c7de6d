#include "eaae/experiments/run_mcap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "eaae/core/error.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "foxglove_schemas.hpp"
#include "json_fields.hpp"

namespace eaae {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Compression = io::mcap::Compression;

// timeline.csv's columns in its order with the decimals it prints them at (TimelineCsv): read
// back, each value is rounded to them, so a run's file and its MCAP give equal columns.
struct Column {
  const char* name;
  int decimals;
};
constexpr Column kTimelineColumns[] = {
    {"t", 3},
    {"x", 4},
    {"y", 4},
    {"z", 4},
    {"yaw", 4},
    {"vx", 4},
    {"vy", 4},
    {"vz", 4},
    {"power_w", 3},
    {"energy_j", 3},
    {"explored_fraction", 6},
    {"soc", 6},
    {"sortie", 0},
    {"voltage", 4},
    {"current", 4},
    {"soc_charge", 6},
    {"wind_x", 4},
    {"wind_y", 4},
    {"wind_z", 4},
    {"airspeed", 4},
    {"mass_kg", 4},
    {"model_power_w", 3},
    {"x_estimate", 4},
    {"y_estimate", 4},
    {"z_estimate", 4},
    {"mass_estimate_kg", 4},
    {"wind_estimate_x", 4},
    {"wind_estimate_y", 4},
    {"wind_estimate_z", 4},
    {"clearance_margin_m", 3},
};

// The plain number channels and the timeline columns each carries; /uav/state takes the rest.
struct NumberChannel {
  const char* topic;
  const char* schema;
  const char* description;
  std::vector<std::string> columns;
};
const std::vector<NumberChannel>& NumberChannels() {
  static const std::vector<NumberChannel> kChannels{
      {"/power",
       "eaae.Power",
       "Rotor power (W), the energy spent so far (J) and, with the plant, the model's power (W)",
       {"power_w", "energy_j", "model_power_w"}},
      {"/battery",
       "eaae.Battery",
       "The battery's state of charge (0-1), sortie, and with the plant's cells the pack's voltage "
       "(V), current (A) and charge left (0-1)",
       {"soc", "sortie", "voltage", "current", "soc_charge"}},
      {"/wind",
       "eaae.Wind",
       "The wind at the UAV in the world frame (m/s) and its airspeed (m/s)",
       {"wind_x", "wind_y", "wind_z", "airspeed"}},
      {"/uav/state",
       "eaae.UavState",
       "The UAV's velocity in the world frame (m/s), the explored fraction (0-1) and the "
       "timeline's other columns",
       {}},
  };
  return kChannels;
}
bool InPoseOrTime(const std::string& c) {
  return c == "t" || c == "x" || c == "y" || c == "z" || c == "yaw";
}

int DecimalsOf(const std::string& name) {
  for (const Column& c : kTimelineColumns) {
    if (name == c.name) return c.decimals;
  }
  return -1;  // a column this version does not know: kept as read
}
double Round(double v, int decimals) {
  if (decimals < 0) return v;
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

std::uint64_t TimeNs(double t_s, const std::string& file, int line) {
  if (!(t_s >= 0.0 && t_s < 1e9)) {
    throw InputError(file, line, fmt::format("time {} s is not in [0, 1e9)", t_s));
  }
  return kMcapEpochNs + static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}
json Stamp(std::uint64_t t_ns) {
  return {{"sec", t_ns / 1000000000ull}, {"nsec", t_ns % 1000000000ull}};
}
json Vec(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
// A yaw as timeline.csv prints it, wrapped and then rounded, so that +-3.1416 lies just past
// +-pi: clamped to [-pi, pi] first, the quaternion's yaw reads back with the printed sign (the
// angle moves by less than the printed precision).
json YawQuaternion(double yaw) {
  yaw = std::clamp(yaw, -M_PI, M_PI);
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(0.5 * yaw)}, {"w", std::cos(0.5 * yaw)}};
}
json Rgba(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
// Blue (low) through green to red (high), u in [0, 1].
json Ramp(double u) {
  u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0);
  return Rgba(u, 1.0 - std::abs(2.0 * u - 1.0), 1.0 - u, 1.0);
}
json IdentityPose() {
  return {{"position", Vec(0, 0, 0)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
std::string Base64(const std::string& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    if (i + 2 < in.size()) v |= static_cast<unsigned char>(in[i + 2]);
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += i + 1 < in.size() ? kBase64[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kBase64[v & 63] : '=';
  }
  return out;
}
// Nullopt for text that is not base64.
std::optional<std::string> FromBase64(const std::string& in) {
  if (in.size() % 4 != 0) return std::nullopt;
  std::string out;
  out.reserve(in.size() / 4 * 3);
  for (std::size_t i = 0; i < in.size(); i += 4) {
    std::uint32_t v = 0;
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = in[i + static_cast<std::size_t>(k)];
      const char* at = c == '\0' ? nullptr : std::strchr(kBase64, c);
      int d = 0;
      if (c == '=' && i + 4 == in.size() && k >= 2) {
        ++pad;
      } else if (at != nullptr && pad == 0) {
        d = static_cast<int>(at - kBase64);
      } else {
        return std::nullopt;
      }
      v = (v << 6) | static_cast<std::uint32_t>(d);
    }
    out += static_cast<char>((v >> 16) & 0xff);
    if (pad < 2) out += static_cast<char>((v >> 8) & 0xff);
    if (pad < 1) out += static_cast<char>(v & 0xff);
  }
  return out;
}

// ---- Writing ----

struct Schemas {
  std::uint16_t pose, tf, scene, cloud, log;
  std::map<std::string, std::uint16_t> numbers;  // by topic
};

struct Pending {
  std::uint16_t channel;
  std::uint64_t t_ns;
  std::string data;
};

json ReadJsonFile(const fs::path& path) {
  if (!fs::is_regular_file(path)) {
    throw InputError(path.string(), 0, "missing (is this a run folder written by eaae run?)");
  }
  return json_fields::Parse(io::ReadTextFile(path.string()), path.string());
}

// One UAV's run folder into messages; `ns` "" or "/uavK", `frame` its body frame.
void AddRun(const fs::path& dir, const std::string& ns, const std::string& frame,
            const Schemas& schemas, io::mcap::Writer* w, std::vector<Pending>* out) {
  const NumericCsv tl = ReadNumericCsv(dir / "timeline.csv", {"t", "x", "y", "z", "yaw"});
  const std::string tl_file = (dir / "timeline.csv").string();
  const json decisions = ReadJsonFile(dir / "decisions.json");
  const std::string dec_file = (dir / "decisions.json").string();
  if (!decisions.is_array()) throw InputError(dec_file, 0, "not a list of decisions");
  const NumericCsv vox = ReadNumericCsv(dir / "voxels.csv", {"x", "y", "z", "t"});
  const json summary = ReadJsonFile(dir / "summary.json");
  const json_fields::Object s(summary, (dir / "summary.json").string(), "");

  const std::map<std::string, std::string> meta{{"frame_id", frame}};
  const std::uint16_t pose = w->AddChannel(schemas.pose, ns + "/uav/pose", "json", meta);
  const std::uint16_t tf = w->AddChannel(schemas.tf, ns + "/tf", "json", meta);
  const std::uint16_t path = w->AddChannel(schemas.scene, ns + "/uav/path", "json");
  const std::uint16_t cands = w->AddChannel(schemas.scene, ns + "/decisions/candidates", "json");
  const std::uint16_t cloud = w->AddChannel(schemas.cloud, ns + "/map/occupied", "json");
  const std::uint16_t events = w->AddChannel(schemas.log, ns + "/events", "json");
  auto push = [&](std::uint16_t ch, std::uint64_t t, const json& j) {
    out->push_back({ch, t, j.dump()});
  };

  // Which columns each number channel carries here; a channel with none is left out.
  std::vector<std::pair<std::uint16_t, std::vector<std::size_t>>> numbers;
  std::vector<bool> taken(tl.names.size(), false);
  for (std::size_t k = 0; k < tl.names.size(); ++k) taken[k] = InPoseOrTime(tl.names[k]);
  for (const NumberChannel& nc : NumberChannels()) {
    std::vector<std::size_t> cols;
    for (std::size_t k = 0; k < tl.names.size(); ++k) {
      const bool mine = nc.columns.empty() ? !taken[k]
                                           : std::find(nc.columns.begin(), nc.columns.end(),
                                                       tl.names[k]) != nc.columns.end();
      if (mine && !taken[k]) cols.push_back(k);
    }
    for (std::size_t k : cols) taken[k] = true;
    if (cols.empty()) continue;
    numbers.push_back({w->AddChannel(schemas.numbers.at(nc.topic), ns + nc.topic, "json"), cols});
  }

  const std::vector<double>&t = *tl.Find("t"), &x = *tl.Find("x"), &y = *tl.Find("y"),
        &z = *tl.Find("z"), &yaw = *tl.Find("yaw");
  std::vector<std::uint64_t> t_ns(tl.rows);
  for (std::size_t i = 0; i < tl.rows; ++i) {
    t_ns[i] = TimeNs(t[i], tl_file, tl.lines[i]);
    const json p = {{"position", Vec(x[i], y[i], z[i])}, {"orientation", YawQuaternion(yaw[i])}};
    push(pose, t_ns[i], {{"timestamp", Stamp(t_ns[i])}, {"frame_id", "world"}, {"pose", p}});
    push(tf, t_ns[i],
         {{"transforms",
           {{{"timestamp", Stamp(t_ns[i])},
             {"parent_frame_id", "world"},
             {"child_frame_id", frame},
             {"translation", p["position"]},
             {"rotation", p["orientation"]}}}}});
    for (const auto& [ch, cols] : numbers) {
      json m = {{"timestamp", Stamp(t_ns[i])}};
      for (std::size_t k : cols) m[tl.names[k]] = tl.columns[k][i];
      push(ch, t_ns[i], m);
    }
  }

  // The path a second at a time (each segment joined to the next), coloured by power over the
  // run's range of it.
  const std::vector<double>* power = tl.Find("power_w");
  double p_lo = 0.0, p_hi = 1.0;
  if (power != nullptr && !power->empty()) {
    p_lo = *std::min_element(power->begin(), power->end());
    p_hi = std::max(p_lo + 1e-9, *std::max_element(power->begin(), power->end()));
  }
  for (std::size_t a = 0; a < tl.rows;) {
    std::size_t b = a;
    while (b < tl.rows && std::floor(t[b]) == std::floor(t[a])) ++b;
    const std::size_t last = std::min(b, tl.rows - 1);  // the next second's first point
    json points = json::array(), colors = json::array();
    for (std::size_t i = a; i <= last; ++i) {
      points.push_back(Vec(x[i], y[i], z[i]));
      colors.push_back(Ramp(power ? ((*power)[i] - p_lo) / (p_hi - p_lo) : 0.0));
    }
    const json line = {{"type", 0},  // LINE_STRIP
                       {"pose", IdentityPose()},
                       {"thickness", 0.05},
                       {"scale_invariant", false},
                       {"points", points},
                       {"colors", colors}};
    const json entity = {
        {"timestamp", Stamp(t_ns[last])},
        {"frame_id", "world"},
        {"id", fmt::format("path/{}", static_cast<long long>(std::floor(t[a])))},
        {"lifetime", {{"sec", 0}, {"nsec", 0}}},
        {"frame_locked", false},
        {"metadata",
         {{{"key", "power_w"}, {"value", fmt::format("{:.1f} to {:.1f}", p_lo, p_hi)}}}},
        {"lines", {line}}};
    push(path, t_ns[last], {{"deletions", json::array()}, {"entities", {entity}}});
    a = b;
  }

  // A decision: a line to each candidate's viewpoint, coloured by its predicted energy within
  // the decision (grey: not usable), the chosen one thicker; the whole record in the metadata.
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const json& d = decisions[i];
    const json_fields::Object o(d, dec_file, fmt::format("[{}]", i));
    const double td = o.Number("t");
    const json& pos = o.Get("position");
    o.Numbers("position", 3);
    const json& cs = o.Array("candidates");
    const std::uint64_t tdn = TimeNs(td, dec_file, 0);
    double e_lo = 1e300, e_hi = -1e300;
    for (const json& c : cs) {
      if (c.is_object() && c.value("usable", false) && c.contains("predicted_energy_j") &&
          c["predicted_energy_j"].is_number()) {
        e_lo = std::min(e_lo, c["predicted_energy_j"].get<double>());
        e_hi = std::max(e_hi, c["predicted_energy_j"].get<double>());
      }
    }
    const std::int64_t chosen = d.contains("chosen") && d["chosen"].is_number_integer()
                                    ? d["chosen"].get<std::int64_t>()
                                    : -1;
    json points = json::array(), colors = json::array(), best = json::array();
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const json_fields::Object c(cs[k], dec_file, fmt::format("[{}].candidates[{}]", i, k));
      c.Numbers("viewpoint", 3);
      const json& v = cs[k]["viewpoint"];
      const json from = Vec(pos[0], pos[1], pos[2]), to = Vec(v[0], v[1], v[2]);
      const bool usable = cs[k].value("usable", false) && c.Has("predicted_energy_j");
      const json color =
          usable ? Ramp((c.Number("predicted_energy_j") - e_lo) / std::max(1e-9, e_hi - e_lo))
                 : Rgba(0.5, 0.5, 0.5, 0.6);
      points.push_back(from), points.push_back(to);
      colors.push_back(color), colors.push_back(color);
      if (static_cast<std::int64_t>(k) == chosen) best = {from, to};
    }
    json lines = {{{"type", 2},  // LINE_LIST
                   {"pose", IdentityPose()},
                   {"thickness", 0.03},
                   {"scale_invariant", false},
                   {"points", points},
                   {"colors", colors}}};
    if (!best.empty()) {
      lines.push_back({{"type", 2},
                       {"pose", IdentityPose()},
                       {"thickness", 0.1},
                       {"scale_invariant", false},
                       {"points", best},
                       {"color", Rgba(1.0, 1.0, 1.0, 1.0)}});
    }
    const json entity = {
        {"timestamp", Stamp(tdn)},
        {"frame_id", "world"},
        {"id", "candidates"},  // each decision's set replaces the one before
        {"lifetime", {{"sec", 0}, {"nsec", 0}}},
        {"frame_locked", false},
        {"metadata",
         {{{"key", "decision"}, {"value", d.dump()}},
          {{"key", "status"}, {"value", o.String("status")}},
          {{"key", "predicted_energy_j"},
           {"value", e_hi >= e_lo ? fmt::format("{:.1f} to {:.1f}", e_lo, e_hi) : "none"}}}},
        {"lines", lines}};
    push(cands, tdn, {{"deletions", json::array()}, {"entities", {entity}}});
    std::string what =
        fmt::format("decision {}: {}, {} candidates", i, o.String("status"), cs.size());
    if (chosen >= 0) {
      const json& c = cs[static_cast<std::size_t>(chosen)];
      what += fmt::format(", chose {}", chosen);
      if (c.contains("predicted_energy_j") && c["predicted_energy_j"].is_number()) {
        what += fmt::format(" ({:.1f} J predicted)", c["predicted_energy_j"].get<double>());
      }
    }
    push(events, tdn,
         {{"timestamp", Stamp(tdn)},
          {"level", 2},
          {"message", what},
          {"name", "eaae" + ns},
          {"file", "decisions.json"},
          {"line", 0}});
  }

  // Landings (with the battery's sorties) and the termination, at the end of the timeline.
  if (summary.contains("sorties") && summary["sorties"].is_array()) {
    for (std::size_t k = 0; k < summary["sorties"].size(); ++k) {
      const json_fields::Object so(summary["sorties"][k], (dir / "summary.json").string(),
                                   fmt::format("sorties[{}]", k));
      if (!so.Bool("landed_home")) continue;
      const std::uint64_t tn = TimeNs(so.Number("end_s"), (dir / "summary.json").string(), 0);
      const std::optional<double> soc = so.NullableNumber("soc_at_landing");
      push(events, tn,
           {{"timestamp", Stamp(tn)},
            {"level", 2},
            {"message", fmt::format("landed home after sortie {}{}", k + 1,
                                    soc ? fmt::format(", charge {:.1f} %", 100.0 * *soc) : "")},
            {"name", "eaae" + ns},
            {"file", "summary.json"},
            {"line", 0}});
    }
  }
  const std::uint64_t end_ns = tl.rows > 0 ? t_ns.back() : kMcapEpochNs;
  const std::string termination = s.String("termination", "?");
  push(events, end_ns,
       {{"timestamp", Stamp(end_ns)},
        {"level", termination == "collision" ? 3 : 2},
        {"message",
         fmt::format("termination: {} after {:.1f} s, explored {:.1f} %, {:.1f} J", termination,
                     s.Number("explore_time_s", 0.0), 100.0 * s.Number("explored_fraction", 0.0),
                     s.Number("energy_j", 0.0))},
        {"name", "eaae" + ns},
        {"file", "summary.json"},
        {"line", 0}});

  // The occupied voxels at the time each was first seen, one cloud per time: x, y, z as
  // float32 (millimetres are kept to 1e4 m).
  const std::vector<double>&vx = *vox.Find("x"), &vy = *vox.Find("y"), &vz = *vox.Find("z"),
        &vt = *vox.Find("t");
  std::vector<std::size_t> order(vox.rows);
  for (std::size_t i = 0; i < vox.rows; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return vt[a] < vt[b]; });
  const json fields = {{{"name", "x"}, {"offset", 0}, {"type", 7}},
                       {{"name", "y"}, {"offset", 4}, {"type", 7}},
                       {{"name", "z"}, {"offset", 8}, {"type", 7}}};
  for (std::size_t a = 0; a < order.size();) {
    std::size_t b = a;
    std::string bytes;
    while (b < order.size() && vt[order[b]] == vt[order[a]]) {
      for (double c : {vx[order[b]], vy[order[b]], vz[order[b]]}) {
        const float f = static_cast<float>(c);
        char raw[4];
        std::memcpy(raw, &f, 4);
        bytes.append(raw, 4);  // little-endian on every machine this builds for
      }
      ++b;
    }
    const std::uint64_t tn =
        TimeNs(vt[order[a]], (dir / "voxels.csv").string(), vox.lines[order[a]]);
    push(cloud, tn,
         {{"timestamp", Stamp(tn)},
          {"frame_id", "world"},
          {"pose", IdentityPose()},
          {"point_stride", 12},
          {"fields", fields},
          {"data", Base64(bytes)}});
    a = b;
  }
}

bool IsTeamFolder(const fs::path& dir) {
  return !fs::exists(dir / "timeline.csv") && fs::is_regular_file(dir / "uav1" / "timeline.csv");
}

// ---- Reading ----

[[noreturn]] void Bad(const std::string& file, const std::string& topic, std::size_t index,
                      const std::string& what) {
  throw InputError(file, 0, fmt::format("{} message {}: {}", topic, index, what));
}

json MessageJson(const io::mcap::Message& m, const std::string& file, const std::string& topic,
                 std::size_t index) {
  try {
    json j = json::parse(m.data);
    if (!j.is_object()) Bad(file, topic, index, "not a JSON object");
    return j;
  } catch (const json::parse_error& e) {
    Bad(file, topic, index, fmt::format("not JSON (at byte {} of the message)", e.byte));
  }
}

double NumberAt(const json& j, std::initializer_list<const char*> keys, const std::string& file,
                const std::string& topic, std::size_t index) {
  const json* at = &j;
  std::string path;
  for (const char* k : keys) {
    path += path.empty() ? k : std::string(".") + k;
    if (!at->is_object() || !at->contains(k)) Bad(file, topic, index, "no " + path);
    at = &(*at)[k];
  }
  if (!at->is_number() || !std::isfinite(at->get<double>())) {
    Bad(file, topic, index, path + " is not a finite number");
  }
  return at->get<double>();
}

}  // namespace

std::string RunMcapBytes(const fs::path& dir, Compression compression) {
  io::mcap::WriterOptions options;
  options.compression = compression;
  io::mcap::Writer w(options);
  Schemas schemas{};
  schemas.pose = w.AddSchema("foxglove.PoseInFrame", "jsonschema", foxglove::PoseInFrameSchema());
  schemas.tf =
      w.AddSchema("foxglove.FrameTransforms", "jsonschema", foxglove::FrameTransformsSchema());
  schemas.scene = w.AddSchema("foxglove.SceneUpdate", "jsonschema", foxglove::SceneUpdateSchema());
  schemas.cloud = w.AddSchema("foxglove.PointCloud", "jsonschema", foxglove::PointCloudSchema());
  schemas.log = w.AddSchema("foxglove.Log", "jsonschema", foxglove::LogSchema());
  for (const NumberChannel& nc : NumberChannels()) {
    std::vector<std::string> fields = nc.columns;
    if (fields.empty()) {
      for (const Column& c : kTimelineColumns) {
        bool elsewhere = InPoseOrTime(c.name);
        for (const NumberChannel& o : NumberChannels()) {
          elsewhere =
              elsewhere || std::find(o.columns.begin(), o.columns.end(), c.name) != o.columns.end();
        }
        if (!elsewhere) fields.emplace_back(c.name);
      }
    }
    schemas.numbers[nc.topic] = w.AddSchema(
        nc.schema, "jsonschema", foxglove::NumbersSchema(nc.schema, nc.description, fields));
  }
  std::vector<Pending> pending;
  std::vector<std::string> uavs;
  if (IsTeamFolder(dir)) {
    for (int k = 1; fs::is_directory(dir / fmt::format("uav{}", k)); ++k) {
      const std::string name = fmt::format("uav{}", k);
      AddRun(dir / name, "/" + name, name + "/base_link", schemas, &w, &pending);
      uavs.push_back(name);
    }
  } else {
    AddRun(dir, "", "base_link", schemas, &w, &pending);
  }
  std::string names;
  for (const std::string& u : uavs) names += (names.empty() ? "" : ",") + u;
  w.AddMetadata({"eaae",
                 {{"epoch_ns", std::to_string(kMcapEpochNs)},
                  {"time", "mission time in ns from epoch_ns"},
                  {"uavs", uavs.empty() ? std::string("1") : std::to_string(uavs.size())},
                  {"namespaces", names}}});
  // In time order (ties as added), as a reader streaming the file by chunk expects.
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.t_ns < b.t_ns; });
  for (const Pending& p : pending) w.Write(p.channel, p.t_ns, p.data);
  return w.Finish();
}

McapExport ExportRunMcap(const fs::path& dir, const fs::path& file, Compression compression) {
  McapExport out;
  out.file = file.empty() ? dir / "run.mcap" : file;
  const std::string bytes = RunMcapBytes(dir, compression);
  WriteFileAtomically(out.file, bytes);
  out.bytes = bytes.size();
  out.compression = compression == Compression::kZstd ? "zstd" : "none";
  // The counts as a reader finds them: the file just written, read back whole.
  const io::mcap::File f = io::mcap::Read(bytes, out.file.string());
  for (const auto& [id, ch] : f.channels) out.messages[ch.topic] = 0;
  for (const io::mcap::Message& m : f.messages) ++out.messages[f.channels.at(m.channel_id).topic];
  return out;
}

namespace {
McapRun ParseRunMcapChecked(const std::string& bytes, const std::string& file,
                            const std::string& ns) {
  const io::mcap::File f = io::mcap::Read(bytes, file);
  std::uint64_t epoch = 0;
  bool have_epoch = false;
  for (const io::mcap::Metadata& m : f.metadata) {
    const auto it = m.entries.find("epoch_ns");
    if (m.name != "eaae" || it == m.entries.end()) continue;
    try {
      std::size_t used = 0;
      epoch = std::stoull(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument("trailing");
      have_epoch = true;
    } catch (const std::exception&) {
      throw InputError(file, 0,
                       fmt::format("metadata 'eaae': epoch_ns '{}' is not a whole number",
                                   it->second.substr(0, 30)));
    }
  }
  if (!have_epoch && !f.messages.empty()) epoch = f.messages.front().log_time_ns;
  auto seconds = [&](std::uint64_t t_ns) {
    return t_ns >= epoch ? static_cast<double>(t_ns - epoch) * 1e-9
                         : -static_cast<double>(epoch - t_ns) * 1e-9;
  };
  // Each topic's messages, in log-time order.
  std::map<std::string, std::vector<const io::mcap::Message*>> by_topic;
  for (const io::mcap::Message& m : f.messages) {
    by_topic[f.channels.at(m.channel_id).topic].push_back(&m);
  }
  const std::string pose_topic = ns + "/uav/pose";
  if (!by_topic.count(pose_topic)) {
    throw InputError(file, 0, fmt::format("no {} channel (is this a run's MCAP log?)", pose_topic));
  }
  McapRun run;
  // Rows: the poses.
  std::map<std::string, std::vector<double>> cols;
  std::vector<std::uint64_t> row_ns;
  const auto& poses = by_topic[pose_topic];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const json j = MessageJson(*poses[i], file, pose_topic, i);
    row_ns.push_back(poses[i]->log_time_ns);
    cols["t"].push_back(seconds(poses[i]->log_time_ns));
    cols["x"].push_back(NumberAt(j, {"pose", "position", "x"}, file, pose_topic, i));
    cols["y"].push_back(NumberAt(j, {"pose", "position", "y"}, file, pose_topic, i));
    cols["z"].push_back(NumberAt(j, {"pose", "position", "z"}, file, pose_topic, i));
    const double qx = NumberAt(j, {"pose", "orientation", "x"}, file, pose_topic, i);
    const double qy = NumberAt(j, {"pose", "orientation", "y"}, file, pose_topic, i);
    const double qz = NumberAt(j, {"pose", "orientation", "z"}, file, pose_topic, i);
    const double qw = NumberAt(j, {"pose", "orientation", "w"}, file, pose_topic, i);
    cols["yaw"].push_back(std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz)));
  }
  // The number channels: each value held from its message's time to the next (a log recorded
  // elsewhere may have them at other rates); before its first, its first.
  std::vector<std::string> extra;  // columns this version does not know, in order met
  for (const NumberChannel& nc : NumberChannels()) {
    const std::string topic = ns + nc.topic;
    const auto it = by_topic.find(topic);
    if (it == by_topic.end()) continue;
    const auto& ms = it->second;
    std::vector<json> parsed;
    for (std::size_t i = 0; i < ms.size(); ++i)
      parsed.push_back(MessageJson(*ms[i], file, topic, i));
    std::vector<std::string> names;
    for (std::size_t i = 0; i < parsed.size(); ++i) {
      for (const auto& [k, v] : parsed[i].items()) {
        if (k == "timestamp") continue;
        if (!v.is_number() || !std::isfinite(v.get<double>())) {
          Bad(file, topic, i, fmt::format("'{}' is not a finite number", k.substr(0, 30)));
        }
        if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
      }
    }
    for (const std::string& name : names) {
      if (cols.count(name)) {
        throw InputError(
            file, 0,
            fmt::format("{}: column '{}' is on another channel too", topic, name.substr(0, 30)));
      }
      std::vector<double>& c = cols[name];
      std::size_t m = 0;
      for (std::size_t r = 0; r < row_ns.size(); ++r) {
        while (m + 1 < ms.size() && ms[m + 1]->log_time_ns <= row_ns[r]) ++m;
        // The latest message at or before the row that has the field.
        std::size_t k = m;
        while (k > 0 && (!parsed[k].contains(name) || ms[k]->log_time_ns > row_ns[r])) --k;
        if (!parsed[k].contains(name)) {
          k = 0;
          while (k + 1 < parsed.size() && !parsed[k].contains(name)) ++k;
        }
        c.push_back(parsed[k][name].get<double>());
      }
      if (DecimalsOf(name) < 0) extra.push_back(name);
    }
  }
  for (const Column& c : kTimelineColumns) {
    const auto it = cols.find(c.name);
    if (it == cols.end()) continue;
    run.timeline.names.push_back(c.name);
    std::vector<double> v = it->second;
    for (double& x : v) x = Round(x, c.decimals);
    run.timeline.columns.push_back(std::move(v));
  }
  for (const std::string& name : extra) {
    run.timeline.names.push_back(name);
    run.timeline.columns.push_back(cols[name]);
  }
  run.timeline.rows = row_ns.size();
  run.timeline.lines.assign(row_ns.size(), 0);  // no lines in a binary file

  // Decisions: the record each candidate set carries, else its lines' geometry.
  const std::string cand_topic = ns + "/decisions/candidates";
  if (const auto it = by_topic.find(cand_topic); it != by_topic.end()) {
    for (std::size_t i = 0; i < it->second.size(); ++i) {
      const json j = MessageJson(*it->second[i], file, cand_topic, i);
      if (!j.contains("entities") || !j["entities"].is_array() || j["entities"].empty() ||
          !j["entities"][0].is_object()) {
        Bad(file, cand_topic, i, "no entities");
      }
      const json& e = j["entities"][0];
      std::optional<json> record;
      if (e.contains("metadata") && e["metadata"].is_array()) {
        for (const json& kv : e["metadata"]) {
          if (kv.is_object() && kv.contains("key") && kv["key"] == "decision" &&
              kv.contains("value") && kv["value"].is_string()) {
            try {
              record = json::parse(kv["value"].get<std::string>());
            } catch (const json::parse_error& err) {
              Bad(file, cand_topic, i,
                  fmt::format("metadata 'decision' is not JSON (at byte {})", err.byte));
            }
          }
        }
      }
      if (!record) {
        // A set drawn elsewhere: lines from the UAV to each viewpoint (LINE_LIST pairs).
        json d = {{"t", seconds(it->second[i]->log_time_ns)},
                  {"status", "unknown"},
                  {"chosen", nullptr},
                  {"candidates", json::array()}};
        if (!e.contains("lines") || !e["lines"].is_array() || e["lines"].empty() ||
            !e["lines"][0].contains("points") || !e["lines"][0]["points"].is_array()) {
          Bad(file, cand_topic, i, "neither a 'decision' record nor lines");
        }
        const json& pts = e["lines"][0]["points"];
        for (std::size_t k = 0; k + 1 < pts.size(); k += 2) {
          const double px = NumberAt(pts[k], {"x"}, file, cand_topic, i);
          const double py = NumberAt(pts[k], {"y"}, file, cand_topic, i);
          const double pz = NumberAt(pts[k], {"z"}, file, cand_topic, i);
          if (k == 0) d["position"] = {px, py, pz};
          d["candidates"].push_back({{"viewpoint",
                                      {NumberAt(pts[k + 1], {"x"}, file, cand_topic, i),
                                       NumberAt(pts[k + 1], {"y"}, file, cand_topic, i),
                                       NumberAt(pts[k + 1], {"z"}, file, cand_topic, i)}},
                                     {"cluster_size", 0},
                                     {"status", "unknown"},
                                     {"usable", false},
                                     {"predicted_energy_j", nullptr},
                                     {"duration_s", nullptr}});
        }
        if (!d.contains("position")) d["position"] = {0.0, 0.0, 0.0};
        record = std::move(d);
      }
      run.decisions.push_back(std::move(*record));
    }
  }

  // Voxels: each cloud's points at its time.
  run.voxels.names = {"x", "y", "z", "t"};
  run.voxels.columns.resize(4);
  const std::string cloud_topic = ns + "/map/occupied";
  if (const auto it = by_topic.find(cloud_topic); it != by_topic.end()) {
    for (std::size_t i = 0; i < it->second.size(); ++i) {
      const json j = MessageJson(*it->second[i], file, cloud_topic, i);
      const double stride = NumberAt(j, {"point_stride"}, file, cloud_topic, i);
      if (!j.contains("fields") || !j["fields"].is_array()) Bad(file, cloud_topic, i, "no fields");
      int offset[3] = {-1, -1, -1};
      for (const json& fj : j["fields"]) {
        if (!fj.is_object()) continue;
        const std::string name =
            fj.contains("name") && fj["name"].is_string() ? fj["name"].get<std::string>() : "";
        const int a = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
        if (a < 0) continue;
        if (!fj.contains("type") || fj["type"] != 7) {
          Bad(file, cloud_topic, i, name + " is not FLOAT32 (type 7)");
        }
        const double off = NumberAt(fj, {"offset"}, file, cloud_topic, i);
        if (!(off >= 0.0 && off <= 1024.0))
          Bad(file, cloud_topic, i, name + " offset out of range");
        offset[a] = static_cast<int>(off);
      }
      if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0 || stride < 12 || stride > 1024 ||
          std::max({offset[0], offset[1], offset[2]}) + 4 > stride) {
        Bad(file, cloud_topic, i, "not x, y, z FLOAT32 fields within point_stride");
      }
      if (!j.contains("data") || !j["data"].is_string()) Bad(file, cloud_topic, i, "no data");
      const std::optional<std::string> data = FromBase64(j["data"].get<std::string>());
      const auto st = static_cast<std::size_t>(stride);
      if (!data || data->size() % st != 0) {
        Bad(file, cloud_topic, i, "data is not base64 of whole points");
      }
      const double tv = Round(seconds(it->second[i]->log_time_ns), 2);
      for (std::size_t p = 0; p < data->size(); p += st) {
        for (int a = 0; a < 3; ++a) {
          float v = 0.0f;
          std::memcpy(&v, data->data() + p + static_cast<std::size_t>(offset[a]), 4);
          run.voxels.columns[static_cast<std::size_t>(a)].push_back(Round(v, 3));
        }
        run.voxels.columns[3].push_back(tv);
        ++run.voxels.rows;
      }
    }
  }
  run.voxels.lines.assign(run.voxels.rows, 0);
  return run;
}
}  // namespace

McapRun ParseRunMcap(const std::string& bytes, const std::string& file, const std::string& ns) {
  try {
    return ParseRunMcapChecked(bytes, file, ns);
  } catch (const nlohmann::json::exception& e) {
    // A message whose JSON is of other types than its schema's where no check above names it.
    throw InputError(file, 0, fmt::format("a message not of its schema: {}", e.what()));
  }
}

std::optional<std::pair<fs::path, std::string>> FindRunMcap(const fs::path& dir) {
  if (fs::is_regular_file(dir / "run.mcap")) return std::make_pair(dir / "run.mcap", std::string());
  const fs::path norm = fs::absolute(dir).lexically_normal();
  fs::path leaf = norm.filename();
  fs::path parent = norm.parent_path();
  if (leaf.empty()) {  // "DIR/"
    leaf = parent.filename();
    parent = parent.parent_path();
  }
  // A team's UAV folder: "uav" and a number from 1, no leading zero.
  const std::string name = leaf.string();
  const bool uav_folder =
      name.size() > 3 && name.compare(0, 3, "uav") == 0 && name[3] != '0' &&
      std::all_of(name.begin() + 3, name.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (uav_folder && fs::is_regular_file(parent / "run.mcap")) {
    return std::make_pair(parent / "run.mcap", "/" + leaf.string());
  }
  return std::nullopt;
}

namespace {
// The run.mcap's content for `dir`, or null when it has none.
std::optional<McapRun> McapOf(const fs::path& dir) {
  const auto found = FindRunMcap(dir);
  if (!found) return std::nullopt;
  return ParseRunMcap(io::ReadTextFile(found->first.string(), std::size_t{1} << 30),
                      found->first.string(), found->second);
}
void Require(const NumericCsv& c, const std::vector<std::string>& required,
             const std::string& file) {
  for (const std::string& r : required) {
    if (c.Find(r) == nullptr) throw InputError(file, 0, fmt::format("no column '{}'", r));
  }
}
}  // namespace

fs::path RunTimelineFile(const fs::path& dir) {
  if (fs::exists(dir / "timeline.csv")) return dir / "timeline.csv";
  if (const auto found = FindRunMcap(dir)) return found->first;
  return dir / "timeline.csv";
}

NumericCsv ReadRunTimeline(const fs::path& dir, const std::vector<std::string>& required) {
  if (!fs::exists(dir / "timeline.csv")) {
    if (std::optional<McapRun> run = McapOf(dir)) {
      Require(run->timeline, required, FindRunMcap(dir)->first.string() + " (timeline)");
      return std::move(run->timeline);
    }
  }
  return ReadNumericCsv(dir / "timeline.csv", required);
}

json ReadRunDecisions(const fs::path& dir) {
  const fs::path file = dir / "decisions.json";
  if (!fs::exists(file)) {
    if (std::optional<McapRun> run = McapOf(dir)) return std::move(run->decisions);
    throw InputError(file.string(), 0, "missing (is this a run folder written by eaae run?)");
  }
  return json_fields::Parse(io::ReadTextFile(file.string()), file.string());
}

NumericCsv ReadRunVoxels(const fs::path& dir, const std::vector<std::string>& required) {
  if (!fs::exists(dir / "voxels.csv")) {
    if (std::optional<McapRun> run = McapOf(dir)) {
      Require(run->voxels, required, FindRunMcap(dir)->first.string() + " (voxels)");
      return std::move(run->voxels);
    }
  }
  return ReadNumericCsv(dir / "voxels.csv", required);
}

}  // namespace eaae
