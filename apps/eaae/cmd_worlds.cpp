#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "eaae/io/world_io.hpp"
#include "parse_util.hpp"

namespace eaae::cli {
namespace {

// How far from the start the nearest obstacle is looked for, m.
constexpr double kClearanceHorizon_m = 10.0;

void PrintInfo(const World& world) {
  const WorldSpec& s = world.spec();
  const Aabb& b = world.bounds();
  fmt::print("world            {}\n", s.name);
  fmt::print("bounds           [{:g}, {:g}, {:g}] to [{:g}, {:g}, {:g}] m{}\n", b.min_W.x(),
             b.min_W.y(), b.min_W.z(), b.max_W.x(), b.max_W.y(), b.max_W.z(),
             s.enclosed ? ", enclosed" : "");
  fmt::print("boxes            {}\n", s.boxes.size());
  fmt::print("cylinders        {}\n", s.cylinders.size());
  fmt::print("cloud points     {}\n", s.points_W.size());
  fmt::print("meshes           {} ({} triangles)\n", s.meshes.size(), world.TriangleCount());
  for (const TriangleMesh& m : s.meshes) {
    const Aabb mb = m.Bounds();
    fmt::print("  {:>9} triangles  [{:.3g}, {:.3g}, {:.3g}] to [{:.3g}, {:.3g}, {:.3g}]  {}\n",
               m.triangles.size(), mb.min_W.x(), mb.min_W.y(), mb.min_W.z(), mb.max_W.x(),
               mb.max_W.y(), mb.max_W.z(), m.source);
  }
  const Vec3 p = world.start_p_W();
  const double clearance = world.Distance(p, kClearanceHorizon_m);
  fmt::print("start            ({:g}, {:g}, {:g}), yaw {:g} rad; clearance {}\n", p.x(), p.y(),
             p.z(), world.start_yaw_rad(),
             clearance >= kClearanceHorizon_m ? fmt::format("over {:g} m", kClearanceHorizon_m)
                                              : fmt::format("{:.3f} m", clearance));
}

}  // namespace

Runner AddWorldsCommand(CLI::App& app) {
  auto info = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "worlds", "List the built-in worlds: name, bounds and obstacle count; or describe one world");
  cmd->add_option("--info", *info,
                  "describe this world instead (built-in name, world YAML or SDF world): what it "
                  "holds, triangles, bounds, start clearance");
  return [info]() {
    if (!info->empty()) {
      PrintInfo(World(io::LoadWorldSpec(*info)));
      return 0;
    }
    for (const io::BuiltinWorld& w : io::BuiltinWorlds()) {
      const World world(io::LoadWorldSpec(w.name));
      const Aabb& b = world.bounds();
      fmt::print("{:<10} bounds [{:g}, {:g}, {:g}] to [{:g}, {:g}, {:g}]  obstacles {}{}\n", w.name,
                 b.min_W.x(), b.min_W.y(), b.min_W.z(), b.max_W.x(), b.max_W.y(), b.max_W.z(),
                 world.ObstacleCount(), world.spec().enclosed ? "  enclosed" : "");
    }
    return 0;
  };
}

}  // namespace eaae::cli
