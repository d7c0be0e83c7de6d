#pragma once
// The replay page of a run: one self-contained HTML file (three.js inlined, nothing fetched) that
// replays the mission in 3D from the run's folder.
#include <cstdint>
#include <filesystem>

namespace eaae {

struct ReplayOutcome {
  std::filesystem::path page;  ///< DIR/replay.html
  std::uintmax_t bytes{0};
  std::size_t voxels{0};     ///< occupied voxels drawn
  std::size_t decisions{0};  ///< decision points drawn
  std::size_t samples{0};    ///< timeline rows (UAV 1's)
  std::size_t uavs{1};       ///< UAVs drawn
};

/// Writes DIR/replay.html from DIR's summary.json, config.yaml, timeline.csv, voxels.csv and
/// decisions.json (as `eaae run` writes them; a run.mcap stands in for the last three); the
/// ground-truth world is drawn too when the summary names a built-in world. A team's folder
/// (its summary.json lists per_uav) draws every UAV's path and goals from its folders, UAV 1's
/// decisions with their candidates, and the map every UAV made. InputError naming the file (and
/// line) for a missing or malformed input; nothing is written then.
ReplayOutcome WriteReplayPage(const std::filesystem::path& run_dir);

}  // namespace eaae
