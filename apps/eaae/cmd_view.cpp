#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "eaae/experiments/replay.hpp"

namespace eaae::cli {

Runner AddViewCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Write DIR/replay.html: the run replayed in 3D, one file that opens offline");
  cmd->add_option("DIR", *dir, "a run folder written by eaae run")->required();
  return [dir]() {
    const ReplayOutcome r = WriteReplayPage(*dir);
    fmt::print("{}: {:.1f} MB, {} occupied voxels, {} decisions, {} path samples\n",
               r.page.string(), static_cast<double>(r.bytes) / 1e6, r.voxels, r.decisions,
               r.samples);
    return 0;
  };
}

}  // namespace eaae::cli
