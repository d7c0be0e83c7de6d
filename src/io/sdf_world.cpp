#include "eaae/io/sdf_world.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sdf/sdf.hh>
#include <set>
#include <sstream>

#include "eaae/core/error.hpp"
#include "eaae/io/mesh_io.hpp"

namespace eaae::io {
namespace {

namespace fs = std::filesystem;

constexpr double kUpright = 1e-9;  // |sin| of a tilt below which a shape counts as upright

// The stock models almost every Gazebo world includes, so they load without Gazebo installed.
constexpr const char* kGroundPlaneSdf = R"(<?xml version="1.0"?>
<sdf version="1.6">
  <model name="ground_plane">
    <static>true</static>
    <link name="link">
      <collision name="collision">
        <geometry><plane><normal>0 0 1</normal><size>100 100</size></plane></geometry>
      </collision>
    </link>
  </model>
</sdf>
)";
constexpr const char* kSunSdf = R"(<?xml version="1.0"?>
<sdf version="1.6">
  <light type="directional" name="sun">
    <direction>-0.5 0.1 -0.9</direction>
  </light>
</sdf>
)";

std::string ModelConfig(const std::string& name) {
  return fmt::format(
      "<?xml version=\"1.0\"?>\n<model>\n  <name>{}</name>\n  <version>1.0</version>\n"
      "  <sdf version=\"1.6\">model.sdf</sdf>\n</model>\n",
      name);
}

// The stock models as files (libsdformat resolves includes to directories): written once per
// user into the temporary directory, each file by an atomic rename.
std::string StockModelDir(const std::string& name) {
  const fs::path root = fs::temp_directory_path() / fmt::format("eaae-stock-models-{}", getuid());
  const fs::path dir = root / name;
  const std::string sdf = name == "ground_plane" ? kGroundPlaneSdf : kSunSdf;
  auto write = [&](const fs::path& p, const std::string& text) {
    std::ifstream in(p);
    std::stringstream have;
    have << in.rdbuf();
    if (in && have.str() == text) return;
    fs::create_directories(p.parent_path());
    const fs::path tmp = p.string() + fmt::format(".{}", getpid());
    std::ofstream(tmp) << text;
    fs::rename(tmp, p);
  };
  write(dir / "model.sdf", sdf);
  write(dir / "model.config", ModelConfig(name));
  return dir.string();
}

std::vector<std::string> SplitPath(const char* env) {
  std::vector<std::string> out;
  const char* v = std::getenv(env);
  if (v == nullptr) return out;
  std::stringstream ss(v);
  std::string part;
  while (std::getline(ss, part, ':')) {
    if (!part.empty()) out.push_back(part);
  }
  return out;
}

// Whether a path names a file or directory; one the system cannot look up (too long, say) does
// not, where fs::exists would throw.
bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

struct Resolver {
  std::vector<std::string> paths;
  std::vector<std::string> unresolved;

  // model://NAME[/rest] -> a path, or "" when nowhere.
  std::string Find(const std::string& uri) {
    const std::string scheme = "model://";
    if (uri.rfind(scheme, 0) != 0) {
      if (uri.rfind("file://", 0) == 0 && Exists(uri.substr(7))) return uri.substr(7);
      unresolved.push_back(uri);
      return "";
    }
    const std::string rest = uri.substr(scheme.size());
    for (const std::string& dir : paths) {
      const fs::path p = fs::path(dir) / rest;
      if (Exists(p)) return p.string();
    }
    if (rest == "ground_plane" || rest == "sun") return StockModelDir(rest);
    unresolved.push_back(uri);
    return "";
  }
};

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// The text between <tag ...> and </tag> of each element `tag` in order (no nesting of the same
// tag, as <include>, <uri> and <sdf> are used).
std::vector<std::string> Elements(const std::string& text, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag, close = "</" + tag + ">";
  for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const size_t after = at + open.size();
    if (after >= text.size() || (text[after] != '>' && !std::isspace(text[after]))) continue;
    const size_t body = text.find('>', after);
    if (body == std::string::npos) break;
    if (text[body - 1] == '/') continue;  // <tag/>
    const size_t end = text.find(close, body);
    if (end == std::string::npos) break;
    out.push_back(text.substr(body + 1, end - body - 1));
    at = end;
  }
  return out;
}

std::string WithoutComments(std::string text) {
  for (size_t a = text.find("<!--"); a != std::string::npos; a = text.find("<!--", a)) {
    const size_t b = text.find("-->", a);
    text.erase(a, b == std::string::npos ? std::string::npos : b + 3 - a);
  }
  return text;
}

// The SDF file of a model directory: the one its model.config names, else model.sdf.
fs::path ModelFile(const fs::path& dir) {
  if (fs::is_regular_file(dir)) return dir;
  const std::vector<std::string> sdf =
      Elements(WithoutComments(ReadAll(dir / "model.config")), "sdf");
  if (!sdf.empty() && !Trimmed(sdf.front()).empty()) return dir / Trimmed(sdf.front());
  return dir / "model.sdf";
}

// Every <include> below a file, resolved before libsdformat loads it: libsdformat recurses
// without end on a model that includes itself, and only prints the includes it cannot resolve
// inside included models.
void CheckIncludes(const fs::path& file, Resolver& resolver, std::vector<std::string>& stack,
                   std::set<std::string>& done) {
  for (const std::string& block : Elements(WithoutComments(ReadAll(file)), "include")) {
    const std::vector<std::string> uris = Elements(block, "uri");
    if (uris.empty()) continue;
    const std::string uri = Trimmed(uris.front());
    if (std::find(stack.begin(), stack.end(), uri) != stack.end()) {
      throw InputError(file.string(), 0,
                       fmt::format("a loop of includes: {} -> {}", fmt::join(stack, " -> "), uri));
    }
    if (done.count(uri) != 0) continue;
    std::string found = resolver.Find(uri);
    if (found.empty() && uri.rfind("model://", 0) != 0) {
      const fs::path local = file.parent_path() / uri;
      if (Exists(local)) found = local.string();
    }
    if (found.empty()) {
      throw InputError(file.string(), 0,
                       fmt::format("cannot resolve include {} (searched {})", uri,
                                   fmt::join(resolver.paths, ", ")));
    }
    stack.push_back(uri);
    CheckIncludes(ModelFile(found), resolver, stack, done);
    stack.pop_back();
    done.insert(uri);
  }
}

Vec3 V(const ignition::math::Vector3d& v) { return Vec3(v.X(), v.Y(), v.Z()); }

struct Pose {
  Mat3 R{Mat3::Identity()};
  Vec3 p{Vec3::Zero()};
  Pose operator*(const Pose& b) const { return Pose{R * b.R, R * b.p + p}; }
  Vec3 operator*(const Vec3& v) const { return R * v + p; }
};

Pose FromIgn(const ignition::math::Pose3d& x) {
  const ignition::math::Quaterniond& q = x.Rot();
  return Pose{Quat(q.W(), q.X(), q.Y(), q.Z()).normalized().toRotationMatrix(), V(x.Pos())};
}

TriangleMesh Revolved(const std::string& source, const Pose& X,
                      const std::vector<std::pair<double, double>>& profile) {
  // A solid of revolution about the local z axis from a (radius, z) profile, bottom to top.
  TriangleMesh m;
  m.source = source;
  const int n = kSdfSegments;
  for (const auto& [r, z] : profile) {
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      m.vertices_W.push_back(X * Vec3(r * std::cos(a), r * std::sin(a), z));
    }
  }
  const int rings = static_cast<int>(profile.size());
  for (int i = 0; i + 1 < rings; ++i) {
    for (int k = 0; k < n; ++k) {
      const int a = i * n + k, b = i * n + (k + 1) % n, c = (i + 1) * n + (k + 1) % n,
                d = (i + 1) * n + k;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    }
  }
  // Caps: fans to centre points on the axis.
  const int bottom = static_cast<int>(m.vertices_W.size());
  m.vertices_W.push_back(X * Vec3(0, 0, profile.front().second));
  m.vertices_W.push_back(X * Vec3(0, 0, profile.back().second));
  for (int k = 0; k < n; ++k) {
    m.triangles.emplace_back(bottom, (k + 1) % n, k);
    m.triangles.emplace_back(bottom + 1, (rings - 1) * n + k, (rings - 1) * n + (k + 1) % n);
  }
  return m;
}

// Rings of a sphere of radius r centred at z0, from angle lo to hi (polar, from -pi/2).
void SphereRings(double r, double z0, double lo, double hi, int steps,
                 std::vector<std::pair<double, double>>* profile) {
  for (int i = 0; i <= steps; ++i) {
    const double t = lo + (hi - lo) * i / steps;
    profile->emplace_back(r * std::cos(t), z0 + r * std::sin(t));
  }
}

class Collector {
 public:
  Collector(std::string file, Resolver* resolver) : file_(std::move(file)), resolver_(resolver) {}
  SdfObstacles out;

  void Model(const sdf::Model& model, const Pose& X_WM, bool parent_static,
             const std::string& scope) {
    const bool is_static = parent_static || model.Static();
    const std::string name = scope.empty() ? model.Name() : scope + "::" + model.Name();
    for (uint64_t i = 0; i < model.ModelCount(); ++i) {
      const sdf::Model& child = *model.ModelByIndex(i);
      Model(child, X_WM * Resolve(child.SemanticPose(), name + "::" + child.Name()), is_static,
            name);
    }
    if (!is_static) {
      if (model.LinkCount() > 0) ++out.skipped_dynamic_models;
      return;
    }
    for (uint64_t l = 0; l < model.LinkCount(); ++l) {
      const sdf::Link& link = *model.LinkByIndex(l);
      const std::string link_name = name + "::" + link.Name();
      const Pose X_WL = X_WM * Resolve(link.SemanticPose(), link_name);
      for (uint64_t c = 0; c < link.CollisionCount(); ++c) {
        const sdf::Collision& col = *link.CollisionByIndex(c);
        const std::string where = link_name + "::" + col.Name();
        Geometry(*col.Geom(), X_WL * Resolve(col.SemanticPose(), where), where);
      }
    }
  }

 private:
  Pose Resolve(const sdf::SemanticPose& sp, const std::string& where) const {
    ignition::math::Pose3d x;
    const sdf::Errors errors = sp.Resolve(x);
    if (!errors.empty()) {
      throw InputError(file_, 0, fmt::format("{}: pose: {}", where, errors.front().Message()));
    }
    return FromIgn(x);
  }

  void Grow(const Vec3& p) {
    if (!any_) {
      out.bounds.min_W = out.bounds.max_W = p;
      any_ = true;
    }
    out.bounds.min_W = out.bounds.min_W.cwiseMin(p);
    out.bounds.max_W = out.bounds.max_W.cwiseMax(p);
  }
  void Grow(const TriangleMesh& m) {
    for (const Vec3& v : m.vertices_W) Grow(v);
  }

  // The tilt of a frame's z axis off +z, as |sin|.
  static double Tilt(const Pose& X) { return X.R.col(2).head<2>().norm(); }

  void Geometry(const sdf::Geometry& g, const Pose& X, const std::string& where) {
    const std::string source = fmt::format("{} ({})", file_, where);
    switch (g.Type()) {
      case sdf::GeometryType::BOX:
        return AddBox(V(g.BoxShape()->Size()), X, source);
      case sdf::GeometryType::CYLINDER:
        return AddCylinder(g.CylinderShape()->Radius(), g.CylinderShape()->Length(), X, source);
      case sdf::GeometryType::SPHERE: {
        std::vector<std::pair<double, double>> profile;
        SphereRings(g.SphereShape()->Radius(), 0.0, -0.5 * M_PI, 0.5 * M_PI, kSdfSegments / 2,
                    &profile);
        return AddMesh(Revolved(source, X, profile));
      }
      case sdf::GeometryType::CAPSULE: {
        std::vector<std::pair<double, double>> profile;
        const double r = g.CapsuleShape()->Radius(), h = 0.5 * g.CapsuleShape()->Length();
        SphereRings(r, -h, -0.5 * M_PI, 0.0, kSdfSegments / 4, &profile);
        SphereRings(r, h, 0.0, 0.5 * M_PI, kSdfSegments / 4, &profile);
        return AddMesh(Revolved(source, X, profile));
      }
      case sdf::GeometryType::PLANE:
        return AddPlane(*g.PlaneShape(), X, source);
      case sdf::GeometryType::MESH:
        return AddMeshFile(*g.MeshShape(), X, where);
      case sdf::GeometryType::EMPTY:
        return;
      default:
        throw InputError(file_, 0,
                         fmt::format("{}: geometry type {} is not supported (box, cylinder, "
                                     "sphere, capsule, plane, mesh)",
                                     where, static_cast<int>(g.Type())));
    }
  }

  void AddMesh(TriangleMesh m) {
    Grow(m);
    out.meshes.push_back(std::move(m));
  }

  // An upright box is a yawed Box obstacle; a tilted one, its 12 triangles.
  void AddBox(const Vec3& size, const Pose& X, const std::string& source) {
    const Vec3 h = 0.5 * size;
    std::vector<Vec3> corners_W;
    for (int k = 0; k < 8; ++k) {
      corners_W.push_back(
          X * Vec3((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z()));
    }
    if (Tilt(X) < kUpright) {
      out.boxes.push_back(Box{X.p, size, std::atan2(X.R(1, 0), X.R(0, 0))});
      for (const Vec3& c : corners_W) Grow(c);
      return;
    }
    TriangleMesh m;
    m.source = source;
    m.vertices_W = corners_W;
    const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                             {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    for (const auto& f : faces) {
      m.triangles.emplace_back(f[0], f[1], f[2]);
      m.triangles.emplace_back(f[0], f[2], f[3]);
    }
    AddMesh(std::move(m));
  }

  // An upright cylinder is a Cylinder obstacle; a tilted one, a revolved mesh.
  void AddCylinder(double r, double len, const Pose& X, const std::string& source) {
    if (Tilt(X) >= kUpright) return AddMesh(Revolved(source, X, {{r, -0.5 * len}, {r, 0.5 * len}}));
    out.cylinders.push_back(Cylinder{X.p, r, len});
    Grow(X.p - Vec3(r, r, 0.5 * len));
    Grow(X.p + Vec3(r, r, 0.5 * len));
  }

  // A plane is its finite rectangle (it does not grow the bounds: a ground plane is the floor).
  void AddPlane(const sdf::Plane& p, const Pose& X, const std::string& source) {
    const Vec3 n = V(p.Normal()).normalized();
    const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
    const double a = 0.5 * p.Size().X(), b = 0.5 * p.Size().Y();
    TriangleMesh m;
    m.source = source;
    for (const Vec3& c :
         std::vector<Vec3>{-a * u - b * w, a * u - b * w, a * u + b * w, -a * u + b * w}) {
      m.vertices_W.push_back(X * c);
    }
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    out.meshes.push_back(std::move(m));
    ++out.planes;
  }

  void AddMeshFile(const sdf::Mesh& mesh, const Pose& X, const std::string& where) {
    const std::string path = MeshPath(mesh, where);
    MeshPlacement placement;
    placement.scale = V(mesh.Scale());
    placement.R_WM = X.R;
    placement.p_WM = X.p;
    if (!(placement.scale.array() > 0.0).all()) {
      throw InputError(file_, 0,
                       fmt::format("{}: mesh scale {} {} {} is not > 0", where, placement.scale.x(),
                                   placement.scale.y(), placement.scale.z()));
    }
    TriangleMesh m;
    try {
      m = Placed(LoadMesh(path), placement);
    } catch (const InputError& e) {
      throw InputError(file_, 0, fmt::format("{}: {}", where, e.what()));
    }
    AddMesh(std::move(m));
  }

  std::string MeshPath(const sdf::Mesh& mesh, const std::string& where) const {
    const std::string uri = mesh.Uri();
    if (uri.rfind("model://", 0) == 0) {
      const std::string p = resolver_->Find(uri);
      if (!p.empty()) return p;
      throw InputError(file_, 0,
                       fmt::format("{}: cannot resolve mesh {} (searched {})", where, uri,
                                   fmt::join(resolver_->paths, ", ")));
    }
    std::string p = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
    if (fs::path(p).is_relative()) {
      p = (fs::path(mesh.FilePath().empty() ? file_ : mesh.FilePath()).parent_path() / p).string();
    }
    return p;
  }

  std::string file_;
  Resolver* resolver_;
  bool any_{false};
};

}  // namespace

std::vector<std::string> ModelSearchPaths(const std::string& world_file) {
  std::vector<std::string> paths;
  const fs::path beside = fs::path(world_file).parent_path() / "models";
  paths.push_back(beside.string());
  for (const char* env : {"SDF_PATH", "GAZEBO_MODEL_PATH", "GZ_SIM_RESOURCE_PATH"}) {
    for (const std::string& p : SplitPath(env)) paths.push_back(p);
  }
  return paths;
}

namespace {

// libsdformat builds its description of SDF (every element it knows, from its embedded spec)
// anew for each file it reads: built once here. Each load gets a root of its own whose element
// descriptions are the shared ones: libsdformat only reads those (it clones the description of
// each element a file holds before filling it in), and a deep copy of the whole spec per file was
// most of what a small or a bad file cost.
sdf::SDFPtr FreshDescription() {
  static const sdf::SDFPtr description = [] {
    auto d = std::make_shared<sdf::SDF>();
    sdf::init(d);
    return d;
  }();
  const sdf::ElementPtr spec = description->Root();
  auto root = std::make_shared<sdf::Element>();
  root->SetName(spec->GetName());
  root->SetRequired(spec->GetRequired());
  root->SetDescription(spec->GetDescription());
  for (size_t i = 0; i < spec->GetAttributeCount(); ++i) {
    const sdf::ParamPtr a = spec->GetAttribute(static_cast<unsigned>(i));
    root->AddAttribute(a->GetKey(), a->GetTypeName(), a->GetDefaultAsString(), a->GetRequired(),
                       a->GetDescription());
  }
  for (size_t i = 0; i < spec->GetElementDescriptionCount(); ++i) {
    root->AddElementDescription(spec->GetElementDescription(static_cast<unsigned>(i)));
  }
  auto copy = std::make_shared<sdf::SDF>();
  copy->Root(root);
  return copy;
}

}  // namespace

SdfObstacles LoadSdfWorld(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "no such SDF world file");
  Resolver resolver;
  resolver.paths = ModelSearchPaths(path);
  sdf::ParserConfig config;
  {
    std::vector<std::string> stack;
    std::set<std::string> done;
    CheckIncludes(path, resolver, stack, done);
    resolver.unresolved.clear();
  }
  // Every model:// URI through our resolver, in our order of paths.
  config.SetFindCallback([&](const std::string& uri) { return resolver.Find(uri); });
  sdf::Root root;
  // libsdformat prints its own messages too; ours is the one line below.
  sdf::Console::Instance()->SetQuiet(true);
  sdf::Errors errors;
  {
    // Includes inside included model files are resolved through libsdformat's global config,
    // not the one given to Load: ours stands in for it while this world loads.
    static std::mutex global_config;
    const std::lock_guard<std::mutex> lock(global_config);
    sdf::ParserConfig& global = sdf::ParserConfig::GlobalConfig();
    const sdf::ParserConfig saved = global;
    global = config;
    try {
      // Root::Load(path, config) less its libsdformat::init, from the copy of the description.
      const sdf::SDFPtr parsed = FreshDescription();
      if (!sdf::readFile(path, config, parsed, errors)) {
        errors.push_back({sdf::ErrorCode::FILE_READ, "Unable to read file:" + path});
      } else {
        const sdf::Errors loaded = root.Load(parsed, config);
        errors.insert(errors.end(), loaded.begin(), loaded.end());
      }
    } catch (const std::exception& e) {
      // libsdformat throws on some bad values it converts (std::stoi on a version "1.x"): bad
      // input, refused as its errors are.
      errors.push_back({sdf::ErrorCode::FILE_READ, fmt::format("libsdformat threw: {}", e.what())});
    } catch (...) {
      global = saved;
      throw;
    }
    global = saved;
  }
  if (!resolver.unresolved.empty()) {
    throw InputError(path, 0,
                     fmt::format("cannot resolve include {} (searched {})",
                                 resolver.unresolved.front(), fmt::join(resolver.paths, ", ")));
  }
  for (const sdf::Error& e : errors) {
    // Warnings come as errors with code NONE-like severities; any real error stops here.
    std::string message = e.Message();
    std::replace(message.begin(), message.end(), '\n', ' ');
    const std::string file = e.FilePath().value_or(path);
    throw InputError(file, e.LineNumber().value_or(0), message.substr(0, 300));
  }
  if (root.WorldCount() == 0) throw InputError(path, 0, "holds no <world>");
  const sdf::World& world = *root.WorldByIndex(0);
  Collector collector(path, &resolver);
  for (uint64_t i = 0; i < world.ModelCount(); ++i) {
    const sdf::Model& m = *world.ModelByIndex(i);
    ignition::math::Pose3d x;
    const sdf::Errors pe = m.SemanticPose().Resolve(x);
    if (!pe.empty()) {
      throw InputError(path, 0, fmt::format("{}: pose: {}", m.Name(), pe.front().Message()));
    }
    collector.Model(m, FromIgn(x), false, "");
  }
  return collector.out;
}

}  // namespace eaae::io
