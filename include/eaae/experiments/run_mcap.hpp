#pragma once
// A run folder as one MCAP file (DIR/run.mcap) that Foxglove opens without a plugin, and the
// same file read back as the run's timeline, decisions and voxels (docs/mcap.md).
//
// Channels (JSON messages): /uav/pose (foxglove.PoseInFrame, frame "world"), /tf
// (foxglove.FrameTransforms, world -> base_link), /uav/path (foxglove.SceneUpdate: the path a
// second at a time, coloured by power), /decisions/candidates (foxglove.SceneUpdate: a line from
// the UAV to each candidate's viewpoint, coloured by predicted energy, the decision record in the
// entity's metadata), /map/occupied (foxglove.PointCloud: the voxels first seen at that time),
// /events (foxglove.Log), and the plain number channels /power, /battery (with a battery or the
// plant's cells), /wind (with wind in the plant) and /uav/state (the timeline's other columns).
// A team's file holds each UAV's channels under /uavK (frames uavK/base_link).
//
// Log times: mission time in ns from the run's epoch, kMcapEpochNs (the Unix epoch: t = 0 s is
// 1970-01-01T00:00:00Z), the same in every run so that runs line up.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "eaae/experiments/results.hpp"
#include "eaae/io/mcap.hpp"

namespace eaae {

/// The epoch of run.mcap's log times, ns (mission time 0).
inline constexpr std::uint64_t kMcapEpochNs = 0;

struct McapExport {
  std::filesystem::path file;
  std::uintmax_t bytes{0};
  std::map<std::string, std::uint64_t> messages;  ///< per topic
  std::string compression;                        ///< "zstd" or "none"
};

/// The run folder `dir` (timeline.csv, decisions.json, voxels.csv, summary.json as `eaae run`
/// writes them) or a team's folder (uav1, uav2, ... each such a folder) as MCAP bytes.
/// InputError naming the file (and line or field) for a missing or malformed input.
std::string RunMcapBytes(const std::filesystem::path& dir, io::mcap::Compression compression);
/// Writes RunMcapBytes(dir) to `file` (DIR/run.mcap when empty), whole or not at all.
McapExport ExportRunMcap(const std::filesystem::path& dir, const std::filesystem::path& file,
                         io::mcap::Compression compression);

/// What a run.mcap gives back: timeline.csv's columns (in its column order, each value rounded to
/// the decimals timeline.csv prints), decisions.json's list, voxels.csv's columns.
struct McapRun {
  NumericCsv timeline, voxels;
  nlohmann::json decisions = nlohmann::json::array();
};
/// Reads the channels of one UAV (`ns` "" for a lone run, "/uav2" for a team's UAV 2) from an
/// MCAP file's bytes. A log recorded elsewhere in these schemas reads too: without eaae's
/// metadata its first message is t = 0; without the decision records in the candidates'
/// metadata, each decision is its lines' geometry. InputError naming `file` and the byte offset
/// (a malformed or truncated file) or the topic and message (a message that is not what its
/// schema says).
McapRun ParseRunMcap(const std::string& bytes, const std::string& file, const std::string& ns);

/// The run.mcap that stands in for a run folder's timeline.csv and decisions.json, and the
/// namespace of the run in it: DIR/run.mcap (""), or for a team's UAV folder DIR = T/uavK
/// without one, T/run.mcap ("/uavK"). None when neither is there.
std::optional<std::pair<std::filesystem::path, std::string>> FindRunMcap(
    const std::filesystem::path& dir);

/// A run folder's timeline: timeline.csv when it is there (ReadNumericCsv), else its run.mcap
/// (FindRunMcap); InputError as ReadNumericCsv for a missing `required` column or a missing file
/// (naming timeline.csv), or as ParseRunMcap.
NumericCsv ReadRunTimeline(const std::filesystem::path& dir,
                           const std::vector<std::string>& required = {});
/// decisions.json, else the run.mcap's decisions; InputError for a malformed file.
nlohmann::json ReadRunDecisions(const std::filesystem::path& dir);
/// voxels.csv, else the run.mcap's /map/occupied.
NumericCsv ReadRunVoxels(const std::filesystem::path& dir,
                         const std::vector<std::string>& required = {});
/// The file the timeline came from (for messages): timeline.csv or the run.mcap.
std::filesystem::path RunTimelineFile(const std::filesystem::path& dir);

}  // namespace eaae
