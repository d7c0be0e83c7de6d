#pragma once
// The run configuration file (--config) and the DIR/config.yaml a run writes: sections by
// module (quadrotor, sensor, map, exploration, planner, mission). Every key is optional but
// `quadrotor`, which when present is a whole quadrotor file; unknown keys and out-of-range
// values are errors naming the key and line.
#include <string>

#include "eaae/mission/mission.hpp"

namespace eaae::io {

/// Applies the file's overrides to `config` (then validated by the caller's Finalize()).
void ApplyConfigYaml(const std::string& text, const std::string& file, MissionConfig* config);
/// Every parameter of the configuration, in the format ApplyConfigYaml reads back; each number
/// in the shortest text that reads back as the same double.
std::string ConfigToYaml(const MissionConfig& config);
/// Every key of the config file, the quadrotor's included, as a markdown table: key, default
/// (after Finalize), allowed values, meaning; from MissionConfig's field list, as the reader
/// and the writer are. The README's reference is this table.
std::string ConfigReferenceMarkdown();

}  // namespace eaae::io
