#pragma once
// A team: several UAVs over one world, each a Mission (its own decision layer, map, battery and
// home) and a MissionState, stepped in lockstep one camera frame at a time. Between the steps a
// link model carries what each UAV sends: its frames' voxel updates (eaae/mapping/
// occupancy_map.hpp VoxelUpdate, sized as changed 8^3 blocks of two bits a voxel) and its status
// (UavStatus: pose, plan over the next seconds, role, goal, home, energy left; and the frontier
// voxels of the cluster it is flying to). Each UAV acts on what it heard alone: its decisions
// leave out the clusters its teammates claim and take the frontier cells the assignment by
// energy gives it; it keeps out of balls where its teammates' plans put them now, and gives way
// (Mission::GiveWay) when its plan and a teammate's come too near. Teammates are not seen by the
// cameras, so never written into a map.
#include <atomic>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "eaae/core/random.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"

namespace eaae {

/// The start of team member k (0-based): the world's k-th listed start (World::starts; a
/// ParameterError naming mission.uavs when it lists fewer), else the world's start for k = 0,
/// then spacing_m apart on alternate sides across the start's heading (+1, -1, +2, ...). Throws
/// ParameterError naming mission.uav_spacing_m when one lies outside the bounds or behind an
/// obstacle as seen from the start (with the body's radius).
StartPose TeamStart(const World& world, const MissionConfig& config, int k);

/// Bytes a frame's voxel update takes on the link: per 8 x 8 x 8 block touched, an 8-byte key
/// and 2 bits a voxel (untouched, hit, missed).
std::int64_t LinkBytes(const GridGeometry& geometry, const VoxelUpdate& update);

struct TeamResult {
  std::vector<MissionResult> uavs;
  double team_time_s{0.0};  ///< until the last UAV's mission ended
  double energy_j{0.0};     ///< every UAV's rotor energy
  /// The least distance between two UAVs' true positions, sampled every frame, m (infinite
  /// for one UAV).
  double min_separation_m{0.0};
  std::int64_t link_bytes_sent{0}, link_bytes_delivered{0};
  std::int64_t messages_sent{0}, messages_delivered{0};
  /// Per UAV: the fraction of the bounds its own camera made known first in its own map.
  std::vector<double> own_explored_fraction;
  double wall_time_s{0.0};
  std::vector<int> yields;  ///< per UAV: its brakes for a teammate
};

/// A message on its way: sent at sent_s by `from`, due at arrive_s for each receiver that gets
/// it (in range at the sending, not dropped).
struct LinkMessage {
  int from{0};
  double arrive_s{0.0};
  std::int64_t bytes{0};
  bool has_map{false};
  VoxelUpdate map;
  bool has_claim{false};
  std::vector<std::int64_t> claim;  ///< sorted; empty: the sender has no goal
  std::optional<UavStatus> status;
  std::vector<int> to;
};

struct TeamState {
  std::vector<MissionState> uavs;
  std::deque<LinkMessage> in_flight;  ///< in order of arrival per sender
  /// Per UAV: when its radio is free to send again (bandwidth), s.
  std::vector<double> link_free_s;
  /// Per receiver, per sender: the claim last heard, the status last heard, and when it
  /// arrived (-infinity: never).
  std::vector<std::vector<std::vector<std::int64_t>>> heard;
  std::vector<std::vector<UavStatus>> heard_status;
  std::vector<std::vector<double>> heard_s;
  /// Per UAV: the goal it last sent a claim for (its start time; -1 none), and when.
  std::vector<double> claim_sent_for, claim_sent_s;
  /// Per UAV: it has sent word of its failure (mission.fail_announced).
  std::vector<char> failure_sent;
  RandomStream link_rng;
  double t_s{0.0};
  double min_separation_m{0.0};
  std::int64_t bytes_sent{0}, bytes_delivered{0}, messages_sent{0}, messages_delivered{0};
  double wall_s{0.0};
  bool finished{false};
  explicit TeamState(std::uint64_t seed) : link_rng(seed, "link") {}
};

class Team {
 public:
  /// config.mission.uavs UAVs; UAV k's random streams from seed + k (UAV 0's are a lone
  /// mission's). Throws ParameterError for a bad configuration or start.
  Team(const World& world, const MissionConfig& config);
  int size() const { return static_cast<int>(missions_.size()); }
  const Mission& uav(int k) const { return *missions_[static_cast<size_t>(k)]; }
  TeamState NewState() const;
  /// Flies every UAV until `t_s` or until all have ended; the link delivers between frames.
  void Step(TeamState& st, double t_s, const std::atomic<bool>* interrupt = nullptr) const;
  static bool Done(const TeamState& st);
  /// Once, when done: each UAV's result and the team's.
  TeamResult Finish(TeamState& st) const;

  /// A claim is sent again at this period, so that a dropped one is made good, s.
  static constexpr double kClaimResend_s = 1.0;
  /// A teammate not heard from for this long (out of range, or failed silently) is no longer
  /// kept out of, and its claim lapses, s.
  static constexpr double kHeartbeat_s = 2.0;

 private:
  void Exchange(TeamState& st) const;
  void Send(TeamState& st, int from, LinkMessage m) const;
  void Deliver(TeamState& st) const;
  double frame_s_{0.0};
  bool announce_failure_{true};
  double separation_m_{0.0};
  int fail_uav_{0};
  double fail_at_s_{0.0};
  LinkParams link_;
  std::vector<std::unique_ptr<Mission>> missions_;
};

}  // namespace eaae
