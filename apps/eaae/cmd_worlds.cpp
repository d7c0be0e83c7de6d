#include <fmt/format.h>

#include "commands.hpp"
#include "eaae/io/world_io.hpp"

namespace eaae::cli {

Runner AddWorldsCommand(CLI::App& app) {
  app.add_subcommand("worlds", "List the built-in worlds: name, bounds and obstacle count");
  return []() {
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
