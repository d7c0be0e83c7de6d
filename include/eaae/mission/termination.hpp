#pragma once
// How a mission ended (the SPEC's summary.json "termination").
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "eaae/core/params.hpp"

namespace eaae {

enum class Termination {
  kComplete,         ///< no frontier cluster of exploration.min_cluster_size voxels is left
  kUnreachable,      ///< clusters are left, but none can be reached or observed
  kReturnedHome,     ///< the battery would not pay for more; landed at the start
  kTimeLimit,        ///< mission.max_time_s reached
  kStuck,            ///< no gain for stuck_time_s, or decisions failing after yaw scans
  kCollision,        ///< the body touched an obstacle (or the state diverged)
  kBatteryDepleted,  ///< the battery ran out in flight
  kInterrupted,      ///< SIGINT or SIGTERM (or the caller's interrupt flag)
  kFailed,           ///< a team's UAV stopped by fault injection (mission.fail_uav)
  kLandedAway,       ///< at battery.critical_fraction, or with no way home: landed where it was
};

/// Every termination with the SPEC's name, in declaration order: the one list of them.
inline constexpr Choice<Termination> kTerminations[] = {
    {Termination::kComplete, "complete"},
    {Termination::kUnreachable, "unreachable"},
    {Termination::kReturnedHome, "returned_home"},
    {Termination::kTimeLimit, "time_limit"},
    {Termination::kStuck, "stuck"},
    {Termination::kCollision, "collision"},
    {Termination::kBatteryDepleted, "battery_depleted"},
    {Termination::kInterrupted, "interrupted"},
    {Termination::kFailed, "failed"},
    {Termination::kLandedAway, "landed_away"}};

/// The SPEC's name: "complete", "unreachable", "returned_home", ...
inline const char* ToString(Termination t) { return NameIn(kTerminations, t); }
/// The termination of that name; nullopt for any other text.
inline std::optional<Termination> ParseTermination(std::string_view name) {
  return ValueIn(kTerminations, name);
}
inline std::ostream& operator<<(std::ostream& os, Termination t) { return os << ToString(t); }

}  // namespace eaae
