#pragma once
// Small parsers for command-line values, and the configuration the commands run with.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "eaae/io/world_io.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/world/world.hpp"

namespace eaae::cli {

/// "1,2,3" -> {1, 2, 3}; exactly `count` finite numbers or InputError naming the option.
std::vector<double> ParseNumberList(const std::string& text, size_t count,
                                    const std::string& option);

/// CLI::Range(lo, hi) that also refuses nan and inf: CLI::Range lets NaN through (no comparison
/// with it fails), and a NaN option would reach the arithmetic (a step count cast from it).
CLI::Validator FiniteRange(double lo, double hi);

/// The whole of `input` as a finite number (a leading '+' allowed); nullopt otherwise.
std::optional<double> ParseFinite(const std::string& input);

/// A flag that sets the configuration field `key` (SECTION.NAME): its description and the
/// check of its value are the field list's (FindField), so they cannot drift from config files.
template <typename P, typename T>
CLI::Option* AddFieldOption(CLI::App* cmd, const std::string& flag, T* value, const P& params,
                            const std::string& key) {
  const FieldInfo f = FindField(params, key.substr(key.find('.') + 1));
  const Range r = f.range;
  CLI::Validator check(
      [r](std::string& input) -> std::string {
        const std::optional<double> parsed = ParseFinite(input);
        if (!parsed) return fmt::format("'{}' is not a finite number", input);
        const double v = *parsed;
        if (std::is_integral_v<T> && v != std::floor(v)) {
          return fmt::format("'{}' is not a whole number", input);
        }
        if (!r.Contains(v)) return fmt::format("'{}' must be {}", input, r.Describe());
        return std::string();
      },
      r.Describe());
  return cmd->add_option(flag, *value, fmt::format("{} ({})", f.doc, key))->check(check);
}

/// InputError naming `option` unless p is inside the world's bounds and clear of its obstacles by
/// radius_m: a pose past the bounds would reach the map's integer voxel keys.
void CheckPose(const World& world, const Vec3& p_W, double radius_m, const std::string& option);

/// What --world takes, for every command's help.
inline constexpr const char* kWorldOptionHelp =
    "built-in world name, world YAML file, or Gazebo SDF world (.world, .sdf)";

/// --start "X,Y,Z,YAW" (m, m, m, rad); none for an empty text. InputError naming --start.
std::optional<StartPose> ParseStart(const std::string& text);

/// The configuration a command runs with: the defaults, the overrides of the YAML file at
/// `path` (none when empty), then `adjust` (the command's own options), finalized. InputError
/// naming the file's line on a bad key, or the file (--config without one) on a value out of
/// range.
MissionConfig LoadMissionConfig(const std::string& path,
                                const std::function<void(MissionConfig&)>& adjust);

}  // namespace eaae::cli
