#pragma once
// Figures through Debian's python3-matplotlib (the plotting script is compiled into the library).
// Missing Python or matplotlib is a result, not an exception: the caller warns and goes on.
#include <filesystem>
#include <string>

#include "eaae/mapping/occupancy_map.hpp"
#include "eaae/mission/mission.hpp"

namespace eaae {

struct PlotOutcome {
  bool ok{false};
  std::string message;  ///< why it failed, when it did
};

/// The top-down picture data of a run as JSON text: per map column occupied (any occupied voxel),
/// free (any free voxel) or unknown; the flown path with its power; the decision points; with a
/// tour policy, the tour planned at the last decision at or before tour_at_s (the last one when
/// negative).
std::string MapPictureJson(const OccupancyMap& map, const MissionResult& result,
                           const std::string& title, double tour_at_s = -1.0);
/// DIR/map.png from MapPictureJson's data.
PlotOutcome RenderMapPicture(const std::string& data_json, const std::filesystem::path& png);
/// The report's figures into fig_dir from the report's figure data (see report.hpp).
PlotOutcome RenderReportFigures(const std::string& data_json, const std::filesystem::path& fig_dir);

}  // namespace eaae
