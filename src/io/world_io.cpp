#include <fmt/format.h>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>

#include "eaae/core/error.hpp"
#include "eaae/io/mesh_io.hpp"
#include "eaae/io/sdf_world.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "eaae/mapping/grid.hpp"

namespace eaae::io {
namespace {

// The line a ParameterError from WorldSpec/World validation refers to.
int LineForWorldError(const YamlMap& root, const std::vector<YAML::Node>& obstacles,
                      const std::string& message) {
  // The entry of a list the message names (world.<list>[i]...), if it has one.
  const auto entry = [&](const std::string& prefix, const std::vector<YAML::Node>& nodes) {
    if (message.rfind(prefix, 0) != 0) return -1;
    size_t i = 0, pos = prefix.size();
    while (pos < message.size() && std::isdigit(static_cast<unsigned char>(message[pos]))) {
      i = i * 10 + static_cast<size_t>(message[pos++] - '0');
    }
    return i < nodes.size() ? nodes[i].Mark().line + 1 : -1;
  };
  if (const int line = entry("world.obstacles[", obstacles); line >= 0) return line;
  if (root.Has("wind_zones") && root.node()["wind_zones"].IsSequence()) {
    if (const int line = entry("world.wind_zones[", root.Sequence("wind_zones")); line >= 0) {
      return line;
    }
  }
  if (root.Has("starts") && root.node()["starts"].IsSequence()) {
    if (const int line = entry("world.starts[", root.Sequence("starts")); line >= 0) return line;
  }
  if (message.rfind("world.start.", 0) == 0) return root.LineOf("start");
  if (message.rfind("world.bounds", 0) == 0 || message.rfind("world bounds", 0) == 0) {
    return root.LineOf("bounds");
  }
  if (message.rfind("world.pointcloud", 0) == 0 || message.rfind("point cloud", 0) == 0) {
    return root.LineOf("pointcloud");
  }
  return root.Line();
}

// A mesh entry's `transform`, row-major: four rows of four numbers (the SPEC's form) or the same
// sixteen numbers in one flat list. Each number is read as every YAML number is (finite, its
// line named on an error).
std::vector<double> ReadTransform(const YamlMap& m, const std::string& path) {
  const YAML::Node t = m.node()["transform"];
  bool nested = t.IsSequence() && t.size() == 4;
  for (size_t r = 0; nested && r < 4; ++r) nested = t[r].IsSequence();
  if (!nested) {
    if (!t.IsSequence() || t.size() != 16) {
      m.Fail("transform", "must be 4 rows of 4 numbers (row-major) or a flat list of 16");
    }
    return m.Doubles("transform", 16);
  }
  std::vector<double> out;
  for (size_t r = 0; r < 4; ++r) {
    // Each row as a list of its own, so that its errors name it: transform[r].
    const std::string key = fmt::format("transform[{}]", r);
    YAML::Node row(YAML::NodeType::Map);
    row.force_insert(key, t[r]);
    const std::vector<double> v = YamlMap(row, m.file(), path).Doubles(key.c_str(), 4);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

// A mesh entry's placement: `transform` (4 x 4, row-major, rigid) or `pose`, and `scale`.
MeshPlacement ReadPlacement(const YamlMap& m, const std::string& path) {
  MeshPlacement p;
  const double scale = m.Double("scale", 1.0);
  if (!(std::isfinite(scale) && scale > 0.0)) {
    m.Fail("scale", fmt::format("scale {} is not > 0", scale));
  }
  p.scale = Vec3::Constant(scale);
  if (m.Has("transform") && m.Has("pose")) {
    m.Fail("pose", "give transform or pose, not both");
  }
  if (m.Has("transform")) {
    const std::vector<double> t = ReadTransform(m, path);
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = t[static_cast<size_t>(4 * r + c)];
    constexpr double kRigid = 1e-6;
    const Mat3 R = T.topLeftCorner<3, 3>();
    const double off = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
    const double bottom = (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
    if (!T.allFinite() || off > kRigid || R.determinant() < 0.0 || bottom > kRigid) {
      m.Fail("transform",
             fmt::format("transform is not rigid (rotation off orthonormal by {:.3g}, det {:.3g}, "
                         "bottom row off [0 0 0 1] by {:.3g}); use scale for scaling",
                         off, R.determinant(), bottom));
    }
    p.R_WM = R;
    p.p_WM = T.topRightCorner<3, 1>();
  } else if (m.Has("pose")) {
    const YamlMap pose = m.Map("pose");
    pose.AllowOnly({"position", "rpy"});
    p.p_WM = pose.Has("position") ? pose.Vector3("position") : Vec3::Zero();
    const Vec3 rpy = pose.Has("rpy") ? pose.Vector3("rpy") : Vec3::Zero();
    p.R_WM = RotationFromRpy(rpy.x(), rpy.y(), rpy.z());
  }
  return p;
}

void AddSdf(SdfObstacles sdf, WorldSpec* spec) {
  spec->boxes.insert(spec->boxes.end(), sdf.boxes.begin(), sdf.boxes.end());
  spec->cylinders.insert(spec->cylinders.end(), sdf.cylinders.begin(), sdf.cylinders.end());
  for (TriangleMesh& m : sdf.meshes) spec->meshes.push_back(std::move(m));
}

// The lattice point of most clearance (capped) at flying height, nearest the middle among
// equals: a start for a world that names none.
Vec3 FreeStart(const WorldSpec& spec, const StartSearch& search) {
  WorldSpec probe = spec;
  probe.start_p_W = 0.5 * (spec.bounds.min_W + spec.bounds.max_W);
  probe.start_clearance_m = 0.0;
  const World world(probe);
  const Vec3 lo = spec.bounds.min_W, hi = spec.bounds.max_W, mid = 0.5 * (lo + hi);
  const double z = lo.z() + std::min(search.height_m, 0.5 * (hi.z() - lo.z()));
  // A coarser lattice over a floor wider than max_points steps: one distance query per point.
  const double area_m2 = (hi.x() - lo.x()) * (hi.y() - lo.y());
  const double step_m =
      std::max(search.step_m, std::sqrt(area_m2 / std::max(search.max_points, 1.0)));
  Vec3 best = mid;
  double best_clear = -1.0, best_off = 0.0;
  for (double x = lo.x() + step_m; x < hi.x(); x += step_m) {
    for (double y = lo.y() + step_m; y < hi.y(); y += step_m) {
      const Vec3 p(x, y, z);
      const double clear = std::min(world.Distance(p, search.enough_m), (p - lo).minCoeff());
      const double edge = std::min(clear, (hi - p).minCoeff());
      const double off = (p - mid).head<2>().norm();
      if (edge > best_clear + 1e-9 || (std::abs(edge - best_clear) <= 1e-9 && off < best_off)) {
        best = p, best_clear = edge, best_off = off;
      }
    }
  }
  return best;
}

WorldSpec SdfWorldSpec(const std::string& path, const std::optional<StartPose>& start,
                       double map_resolution_m, double max_voxels, const StartSearch& search) {
  SdfObstacles sdf = LoadSdfWorld(path);
  WorldSpec spec;
  spec.name = std::filesystem::path(path).stem().string();
  spec.bounds = sdf.bounds;
  const Vec3 size = spec.bounds.Size();
  if ((size.array() <= 0.0).any()) {
    throw InputError(path, 0,
                     fmt::format("its collision geometry (planes aside) spans {} x {} x {} m: no "
                                 "volume to explore",
                                 size.x(), size.y(), size.z()));
  }
  spec.point_resolution_m = map_resolution_m;
  AddSdf(std::move(sdf), &spec);
  try {
    // The voxel budget before the world is built or a start searched for over its floor.
    (void)GridGeometry(spec.bounds, map_resolution_m, max_voxels);
  } catch (const ParameterError& e) {
    throw InputError(path, 0, e.what());
  }
  try {
    if (start) {
      spec.start_p_W = start->p_W;
      spec.start_yaw_rad = start->yaw_rad;
    } else {
      spec.start_p_W = FreeStart(spec, search);
    }
    spec.Validate();
    World world(spec);
  } catch (const ParameterError& e) {
    throw InputError(path, 0, start ? fmt::format("the start given: {}", e.what()) : e.what());
  }
  return spec;
}

bool IsSdfFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".world" || ext == ".sdf";
}

// The obstacles of a world file into `spec`: boxes first, then cylinders, as WorldSpec stores
// them; returns each one's node in that order, for messages.
std::vector<YAML::Node> ReadObstacles(const YamlMap& root, WorldSpec* out) {
  WorldSpec& spec = *out;
  const std::string& file = root.file();
  std::vector<YAML::Node> obstacles;
  if (root.Has("obstacles") && !root.node()["obstacles"].IsNull())
    obstacles = root.Sequence("obstacles");
  std::vector<YAML::Node> box_nodes, cylinder_nodes;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const YamlMap o(obstacles[i], file, fmt::format("obstacles[{}]", i));
    const std::string type = o.String("type");
    if (type == "box") {
      o.AllowOnly({"type", "center", "size", "yaw"});
      spec.boxes.push_back(Box{o.Vector3("center"), o.Vector3("size"), o.Double("yaw", 0.0)});
      box_nodes.push_back(obstacles[i]);
    } else if (type == "cylinder") {
      o.AllowOnly({"type", "center", "radius", "height"});
      spec.cylinders.push_back(
          Cylinder{o.Vector3("center"), o.Double("radius"), o.Double("height")});
      cylinder_nodes.push_back(obstacles[i]);
    } else {
      o.Fail("type",
             fmt::format("unknown obstacle type '{}' (box or cylinder)", type.substr(0, 40)));
    }
  }
  std::vector<YAML::Node> ordered = box_nodes;
  ordered.insert(ordered.end(), cylinder_nodes.begin(), cylinder_nodes.end());
  return ordered;
}

// The wind zones of a world file into `spec`: {min, max, wind} or {min, max, sheltered: true}.
void ReadWindZones(const YamlMap& root, WorldSpec* out) {
  if (!root.Has("wind_zones") || root.node()["wind_zones"].IsNull()) return;
  const std::vector<YAML::Node> nodes = root.Sequence("wind_zones");
  for (size_t i = 0; i < nodes.size(); ++i) {
    const YamlMap z(nodes[i], root.file(), fmt::format("wind_zones[{}]", i));
    z.AllowOnly({"min", "max", "wind", "sheltered"});
    WindZone zone;
    zone.box.min_W = z.Vector3("min");
    zone.box.max_W = z.Vector3("max");
    zone.sheltered = z.Bool("sheltered", false);
    if (zone.sheltered == z.Has("wind")) {
      z.Fail(zone.sheltered ? "wind" : "sheltered",
             "a wind zone has either its own wind or sheltered: true");
    }
    if (!zone.sheltered) zone.wind_W_mps = z.Vector3("wind");
    const Vec3 size = zone.box.Size();
    if (!(size.array() > 0.0).all()) z.Fail("max", "each coordinate must be above min's");
    out->wind_zones.push_back(zone);
  }
}

// The meshes of a world file, placed, into `spec`; relative paths from `base_dir`.
void ReadMeshes(const YamlMap& root, const std::string& base_dir, WorldSpec* out) {
  WorldSpec& spec = *out;
  const std::string& file = root.file();
  std::vector<YAML::Node> mesh_nodes;
  if (root.Has("meshes") && !root.node()["meshes"].IsNull()) mesh_nodes = root.Sequence("meshes");
  for (size_t i = 0; i < mesh_nodes.size(); ++i) {
    const std::string where = fmt::format("meshes[{}]", i);
    const YamlMap m(mesh_nodes[i], file, where);
    m.AllowOnly({"file", "scale", "transform", "pose"});
    std::filesystem::path path = m.String("file");
    if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
    const MeshPlacement placement = ReadPlacement(m, where);
    try {
      spec.meshes.push_back(Placed(LoadMesh(path.string()), placement));
    } catch (const InputError& e) {
      throw InputError(file, m.LineOf("file"), fmt::format("meshes[{}]: {}", i, e.what()));
    }
  }
}

}  // namespace

WorldSpec ParseWorldYaml(const std::string& text, const std::string& file,
                         const std::string& base_dir, double map_resolution_m, double max_voxels) {
  const YAML::Node node = ParseYaml(text, file);
  const YamlMap root(node, file, "");
  root.AllowOnly({"name", "bounds", "enclosed", "start", "starts", "obstacles", "pointcloud",
                  "meshes", "sdf", "wind_zones"});
  WorldSpec spec;
  spec.name = root.String("name", std::filesystem::path(file).stem().string());
  const YamlMap bounds = root.Map("bounds");
  bounds.AllowOnly({"min", "max"});
  spec.bounds.min_W = bounds.Vector3("min");
  spec.bounds.max_W = bounds.Vector3("max");
  spec.enclosed = root.Bool("enclosed", false);
  const YamlMap start = root.Map("start");
  start.AllowOnly({"position", "yaw"});
  spec.start_p_W = start.Vector3("position");
  spec.start_yaw_rad = start.Double("yaw", 0.0);
  if (root.Has("starts")) {
    for (const YAML::Node& n : root.Sequence("starts")) {
      const YamlMap m(n, file, fmt::format("starts[{}]", spec.starts.size()));
      m.AllowOnly({"position", "yaw"});
      spec.starts.push_back(StartPose{m.Vector3("position"), m.Double("yaw", 0.0)});
    }
  }

  const std::vector<YAML::Node> ordered = ReadObstacles(root, &spec);
  spec.point_resolution_m = map_resolution_m;
  if (root.Has("pointcloud")) {
    const YamlMap pc = root.Map("pointcloud");
    pc.AllowOnly({"file"});
    std::filesystem::path p = pc.String("file");
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    try {
      spec.points_W = LoadPcd(p.string());
    } catch (const InputError& e) {
      // The PCD's own message already names its file and line; say which world wanted it.
      throw InputError(file, pc.LineOf("file"), e.what());
    }
  }

  ReadMeshes(root, base_dir, &spec);
  ReadWindZones(root, &spec);
  if (root.Has("sdf")) {
    const YamlMap m = root.Map("sdf");
    m.AllowOnly({"file"});
    std::filesystem::path path = m.String("file");
    if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
    try {
      AddSdf(LoadSdfWorld(path.string()), &spec);
    } catch (const InputError& e) {
      throw InputError(file, m.LineOf("file"), fmt::format("sdf: {}", e.what()));
    }
  }

  auto validate = [&] {
    (void)GridGeometry(spec.bounds, map_resolution_m, max_voxels);
    World world(spec);  // checks the start's clearance too
  };
  try {
    spec.Validate();
    validate();
  } catch (const ParameterError& e) {
    throw InputError(file, LineForWorldError(root, ordered, e.what()), e.what());
  }
  return spec;
}

WorldSpec LoadWorldSpec(const std::string& name_or_path, double map_resolution_m, double max_voxels,
                        const std::optional<StartPose>& start, const StartSearch& search) {
  // A start given replaces the file's; the world is validated with it.
  auto with_start = [&](WorldSpec spec, const std::string& file) {
    if (!start) return spec;
    spec.start_p_W = start->p_W;
    spec.start_yaw_rad = start->yaw_rad;
    try {
      spec.Validate();
      World world(spec);
    } catch (const ParameterError& e) {
      throw InputError(file, 0, fmt::format("the start given: {}", e.what()));
    }
    return spec;
  };
  for (const BuiltinWorld& w : BuiltinWorlds()) {
    if (name_or_path == w.name) {
      const std::string file = std::string("builtin:") + w.name;
      return with_start(ParseWorldYaml(w.yaml, file, ".", map_resolution_m, max_voxels), file);
    }
  }
  if (!std::filesystem::exists(name_or_path)) {
    std::string names;
    for (const BuiltinWorld& w : BuiltinWorlds())
      names += (names.empty() ? "" : ", ") + std::string(w.name);
    throw InputError(name_or_path, 0,
                     fmt::format("no such world file or built-in world ({})", names));
  }
  if (IsSdfFile(name_or_path)) {
    return SdfWorldSpec(name_or_path, start, map_resolution_m, max_voxels, search);
  }
  const std::string text = ReadTextFile(name_or_path);
  const std::string dir = std::filesystem::path(name_or_path).parent_path().string();
  return with_start(
      ParseWorldYaml(text, name_or_path, dir.empty() ? "." : dir, map_resolution_m, max_voxels),
      name_or_path);
}

}  // namespace eaae::io
