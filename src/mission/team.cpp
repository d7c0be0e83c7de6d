#include "eaae/mission/team.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include <fmt/format.h>

#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"

namespace eaae {
namespace {

constexpr int kBlockBits = 3;  // 8 x 8 x 8 voxels a block
constexpr std::int64_t kBlockKeyBytes = 8;
constexpr std::int64_t kBlockBitsBytes = (1 << (3 * kBlockBits)) * 2 / 8;

// The claim a UAV makes now: its current (or pending) goal's frontier voxels, sorted, and the
// goal's start time as its id (-1: none).
std::pair<double, std::vector<std::int64_t>> ClaimOf(const MissionState& st) {
  const ActiveGoal* g = st.pending ? &st.pending->goal : (st.goal ? &*st.goal : nullptr);
  if (Mission::Done(st) || g == nullptr || g->voxels.empty()) return {-1.0, {}};
  std::vector<std::int64_t> v = g->voxels;
  std::sort(v.begin(), v.end());
  return {g->record.t_start_s, std::move(v)};
}

// A failed UAV is out of the air (landed or fallen): no longer kept apart from.
bool Failed(const MissionState& st) { return st.end == Termination::kFailed; }

}  // namespace

StartPose TeamStart(const World& world, const MissionConfig& config, int k) {
  const std::vector<StartPose>& listed = world.starts();
  if (!listed.empty()) {
    if (static_cast<size_t>(k) < listed.size()) return listed[static_cast<size_t>(k)];
    throw ParameterError(fmt::format("mission.uavs = {} is more than the {} starts the world lists",
                                     config.mission.uavs, listed.size()));
  }
  const StartPose first{world.start_p_W(), world.start_yaw_rad()};
  if (k == 0) return first;
  const int side = k % 2 == 1 ? 1 : -1;
  const double across_m = side * ((k + 1) / 2) * config.mission.uav_spacing_m;
  const Vec3 left_W(-std::sin(first.yaw_rad), std::cos(first.yaw_rad), 0.0);
  const Vec3 dir_W = across_m > 0.0 ? left_W : Vec3(-left_W);
  const double dist_m = std::abs(across_m);
  const double radius_m = config.quad.collision_radius_m;
  StartPose s{first.p_W + across_m * left_W, first.yaw_rad};
  const Aabb& b = world.bounds();
  const bool inside = ((s.p_W.array() - radius_m) >= b.min_W.array()).all() &&
                      ((s.p_W.array() + radius_m) <= b.max_W.array()).all();
  const auto hit = world.Raycast(first.p_W, dir_W, dist_m + radius_m);
  if (!inside || hit.has_value()) {
    throw ParameterError(
        fmt::format("mission.uav_spacing_m = {} puts UAV {} at ({:.2f}, {:.2f}, {:.2f}), {}",
                    config.mission.uav_spacing_m, k + 1, s.p_W.x(), s.p_W.y(), s.p_W.z(),
                    inside ? "behind an obstacle seen from the start" : "outside the bounds"));
  }
  return s;
}

std::int64_t LinkBytes(const GridGeometry& geometry, const VoxelUpdate& update) {
  std::unordered_set<std::int64_t> blocks;
  const Index3 dims = geometry.dims();
  const std::int64_t bx = (dims.x() >> kBlockBits) + 1, by = (dims.y() >> kBlockBits) + 1;
  for (const auto* list : {&update.hit, &update.miss}) {
    for (std::int64_t i : *list) {
      const Index3 c = geometry.Coord(i);
      blocks.insert((c.x() >> kBlockBits) +
                    bx * ((c.y() >> kBlockBits) + by * (c.z() >> kBlockBits)));
    }
  }
  return static_cast<std::int64_t>(blocks.size()) * (kBlockKeyBytes + kBlockBitsBytes);
}

Team::Team(const World& world, const MissionConfig& config) : link_(config.link) {
  MissionConfig c = config;
  c.Finalize();
  frame_s_ = 1.0 / c.sensor.rate_hz;
  separation_m_ = c.mission.uav_separation_m;
  fail_uav_ = c.mission.fail_uav;
  fail_at_s_ = c.mission.fail_at_s;
  announce_failure_ = c.mission.fail_announced;
  if (fail_uav_ > c.mission.uavs) {
    throw ParameterError(fmt::format("mission.fail_uav = {} must be at most mission.uavs = {}",
                                     fail_uav_, c.mission.uavs));
  }
  for (int k = 0; k < c.mission.uavs; ++k) {
    MissionConfig ck = c;
    ck.seed = c.seed + static_cast<std::uint64_t>(k);
    missions_.push_back(std::make_unique<Mission>(world, ck, TeamStart(world, c, k)));
  }
}

TeamState Team::NewState() const {
  TeamState st(missions_.front()->config().seed);
  const size_t n = missions_.size();
  for (const auto& m : missions_) {
    st.uavs.push_back(m->NewState());
    st.uavs.back().share_map = n > 1;
  }
  st.link_free_s.assign(n, 0.0);
  st.heard.assign(n, std::vector<std::vector<std::int64_t>>(n));
  st.heard_status.assign(n, std::vector<UavStatus>(n));
  for (size_t k = 0; k < n; ++k) st.uavs[k].team_index = static_cast<int>(k);
  st.heard_s.assign(n, std::vector<double>(n, -std::numeric_limits<double>::infinity()));
  st.claim_sent_for.assign(n, -1.0);
  st.claim_sent_s.assign(n, -std::numeric_limits<double>::infinity());
  st.failure_sent.assign(n, 0);
  st.min_separation_m = std::numeric_limits<double>::infinity();
  return st;
}

bool Team::Done(const TeamState& st) {
  return std::all_of(st.uavs.begin(), st.uavs.end(),
                     [](const MissionState& s) { return Mission::Done(s); });
}

void Team::Step(TeamState& st, double t_s, const std::atomic<bool>* interrupt) const {
  if (st.finished) throw std::logic_error("Team::Step: the state was finished");
  const Stopwatch wall;
  while (!Done(st) && st.t_s + 1e-9 < t_s) {
    const double next = std::min(t_s, st.t_s + frame_s_);
    for (size_t k = 0; k < missions_.size(); ++k) {
      MissionState& u = st.uavs[k];
      if (!Mission::Done(u)) missions_[k]->Step(u, StepUntil{next}, interrupt);
      if (static_cast<int>(k) + 1 == fail_uav_ && next + 1e-9 >= fail_at_s_) missions_[k]->Fail(u);
    }
    st.t_s = next;
    for (size_t k = 0; k < missions_.size(); ++k) {
      if (!Failed(st.uavs[k])) (void)missions_[k]->GiveWay(st.uavs[k]);
    }
    Exchange(st);
    if (interrupt != nullptr && interrupt->load()) {
      for (size_t k = 0; k < missions_.size(); ++k) {
        // Each UAV's own Step has ended it kInterrupted; one already done keeps its ending.
        if (!Mission::Done(st.uavs[k])) missions_[k]->Step(st.uavs[k], StepUntil{}, interrupt);
      }
    }
  }
  st.wall_s += wall.ElapsedS();
}

void Team::Exchange(TeamState& st) const {
  const size_t n = missions_.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (Failed(st.uavs[i]) || Failed(st.uavs[j])) continue;
      const double d = (st.uavs[i].sim.state().p_WB - st.uavs[j].sim.state().p_WB).norm();
      st.min_separation_m = std::min(st.min_separation_m, d);
    }
  }
  if (n < 2) return;
  for (size_t k = 0; k < n; ++k) {
    MissionState& u = st.uavs[k];
    if (Failed(u)) {
      // One last message, when the failure is announced; then its radio is silent.
      if (announce_failure_ && st.failure_sent[k] == 0) {
        LinkMessage last;
        last.status = missions_[k]->Status(u);
        last.status->failed = true;
        last.bytes = last.status->Bytes();
        last.has_claim = true;  // nothing claimed
        Send(st, static_cast<int>(k), std::move(last));
        st.failure_sent[k] = 1;
      }
      continue;
    }
    const GridGeometry& g = u.map->geometry();
    for (VoxelUpdate& v : u.outbox) {
      LinkMessage m;
      m.bytes = LinkBytes(g, v);
      m.has_map = true;
      m.map = std::move(v);
      Send(st, static_cast<int>(k), std::move(m));
    }
    u.outbox.clear();
    auto [id, voxels] = ClaimOf(u);
    LinkMessage status;
    status.status = missions_[k]->Status(u);
    status.bytes = status.status->Bytes();
    // The claim's voxels when it changes and again every kClaimResend_s; its id every frame.
    if (id != st.claim_sent_for[k] || st.t_s - st.claim_sent_s[k] >= kClaimResend_s) {
      status.has_claim = true;
      status.bytes += static_cast<std::int64_t>(voxels.size() * sizeof(std::int64_t));
      status.claim = std::move(voxels);
      st.claim_sent_for[k] = id;
      st.claim_sent_s[k] = st.t_s;
    } else if (id < 0.0) {
      status.has_claim = true;  // no goal: nothing claimed (a few bytes)
    }
    Send(st, static_cast<int>(k), std::move(status));
  }
  Deliver(st);
  // What each UAV knows of its teammates now, from what it heard: their statuses, their claims,
  // and balls where their plans put them now, of the separation and the tracking error. A ball
  // is never larger than 0.9 of the distance to it, so that a UAV already nearer than that is
  // not inside one (it may part, not come nearer).
  for (size_t r = 0; r < n; ++r) {
    MissionState& u = st.uavs[r];
    std::vector<std::int64_t>& c = u.claimed_voxels;
    c.clear();
    u.keep_out->clear();
    u.teammates.clear();
    for (size_t s = 0; s < n; ++s) {
      if (s == r || st.t_s - st.heard_s[r][s] > kHeartbeat_s || st.heard_status[r][s].failed) {
        continue;
      }
      c.insert(c.end(), st.heard[r][s].begin(), st.heard[r][s].end());
      const UavStatus& mate = st.heard_status[r][s];
      u.teammates.push_back(mate);
      const Vec3 p_W = mate.PlanAt(st.t_s);
      const double d_m = (p_W - u.estimate.p_WB).norm();
      u.keep_out->push_back(
          KeepOut{p_W, std::min(separation_m_ + Mission::kTrackingAllowance_m, 0.9 * d_m)});
    }
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    u.decisions.keep_out = *u.keep_out;
  }
}

void Team::Send(TeamState& st, int from, LinkMessage m) const {
  const size_t n = missions_.size();
  const Vec3& p_from = st.uavs[static_cast<size_t>(from)].sim.state().p_WB;
  for (size_t r = 0; r < n; ++r) {
    if (static_cast<int>(r) == from) continue;
    const bool in_range =
        link_.range_m <= 0.0 || (st.uavs[r].sim.state().p_WB - p_from).norm() <= link_.range_m;
    // The stream is drawn for every receiver, in range or not, so that one UAV's range does not
    // shift the drops of the others.
    const bool dropped =
        link_.drop_probability > 0.0 && st.link_rng.Bernoulli(link_.drop_probability);
    if (in_range && !dropped) m.to.push_back(static_cast<int>(r));
  }
  ++st.messages_sent;
  st.bytes_sent += m.bytes;
  // A broadcast: the sender's radio is busy for the message's bytes, then the latency.
  double& free_s = st.link_free_s[static_cast<size_t>(from)];
  const double start_s = std::max(st.t_s, free_s);
  const double transfer_s =
      link_.bandwidth_Bps > 0.0 ? static_cast<double>(m.bytes) / link_.bandwidth_Bps : 0.0;
  free_s = start_s + transfer_s;
  m.from = from;
  m.arrive_s = free_s + link_.latency_s;
  if (!m.to.empty()) st.in_flight.push_back(std::move(m));
}

void Team::Deliver(TeamState& st) const {
  // Messages arrive in their order of sending per sender (one radio each); across senders the
  // order of sending is kept too, so that a run repeats.
  std::deque<LinkMessage> later;
  while (!st.in_flight.empty()) {
    LinkMessage m = std::move(st.in_flight.front());
    st.in_flight.pop_front();
    if (m.arrive_s > st.t_s + 1e-9) {
      later.push_back(std::move(m));
      continue;
    }
    for (int r : m.to) {
      MissionState& u = st.uavs[static_cast<size_t>(r)];
      if (m.has_map && !Mission::Done(u)) missions_[static_cast<size_t>(r)]->Receive(u, m.map);
      const auto ri = static_cast<size_t>(r), si = static_cast<size_t>(m.from);
      if (m.has_claim) st.heard[ri][si] = m.claim;
      if (m.status) {
        st.heard_status[ri][si] = *m.status;
        st.heard_s[ri][si] = st.t_s;
      }
      ++st.messages_delivered;
      st.bytes_delivered += m.bytes;
    }
  }
  st.in_flight = std::move(later);
}

TeamResult Team::Finish(TeamState& st) const {
  if (!Done(st) || st.finished) {
    throw std::logic_error("Team::Finish: the team is not done, or was finished");
  }
  st.finished = true;
  TeamResult out;
  for (size_t k = 0; k < missions_.size(); ++k) {
    MissionState& u = st.uavs[k];
    const double voxels = static_cast<double>(u.map->geometry().size());
    out.own_explored_fraction.push_back(static_cast<double>(u.own_known_voxels) / voxels);
    out.uavs.push_back(missions_[k]->Finish(u));
    out.team_time_s = std::max(out.team_time_s, out.uavs.back().explore_time_s);
    out.energy_j += out.uavs.back().energy_j;
  }
  for (const MissionState& u : st.uavs) out.yields.push_back(u.yields);
  out.min_separation_m = st.min_separation_m;
  out.link_bytes_sent = st.bytes_sent;
  out.link_bytes_delivered = st.bytes_delivered;
  out.messages_sent = st.messages_sent;
  out.messages_delivered = st.messages_delivered;
  out.wall_time_s = st.wall_s;
  return out;
}

}  // namespace eaae
