#pragma once
// Small parsers for command-line values, and the configuration the commands run with.
#include <functional>
#include <string>
#include <vector>

#include "eaae/mission/mission.hpp"

namespace eaae::cli {

/// "1,2,3" -> {1, 2, 3}; exactly `count` finite numbers or InputError naming the option.
std::vector<double> ParseNumberList(const std::string& text, size_t count,
                                    const std::string& option);

/// The configuration a command runs with: the defaults, the overrides of the YAML file at
/// `path` (none when empty), then `adjust` (the command's own options), finalized. InputError
/// naming the file's line on a bad key, or the file (--config without one) on a value out of
/// range.
MissionConfig LoadMissionConfig(const std::string& path,
                                const std::function<void(MissionConfig&)>& adjust);

}  // namespace eaae::cli
