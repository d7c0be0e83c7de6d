#include "native_map.hpp"

#include <algorithm>
#include <limits>

#include "eaae/core/parallel.hpp"

namespace eaae {

NativeMap::NativeMap(const GridGeometry& geometry, const SensorModel& model, int threads,
                     std::shared_ptr<ThreadPool> pool)
    : OccupancyMap(geometry, model),
      log_odds_(static_cast<size_t>(geometry.size()), std::numeric_limits<float>::quiet_NaN()),
      state_(static_cast<size_t>(geometry.size()), static_cast<std::uint8_t>(VoxelState::kUnknown)),
      stamp_(static_cast<size_t>(geometry.size()), 0),
      pool_(pool ? std::move(pool) : std::make_shared<ThreadPool>(threads)) {
  walkers_.resize(static_cast<size_t>(pool_->threads() > 1 ? pool_->threads() : 0));
  dense_state_ = state_.data();
  for (Walker& w : walkers_) w.stamp.assign(stamp_.size(), 0);
}

void NativeMap::Apply(std::int64_t index, float delta, ScanUpdate* update) {
  float& l = log_odds_[static_cast<size_t>(index)];
  std::uint8_t& state = state_[static_cast<size_t>(index)];
  const auto before = static_cast<VoxelState>(state);
  const float base = l != l ? 0.0f : l;
  l = std::clamp(base + delta, clamp_min_log_, clamp_max_log_);
  const VoxelState after = StateOf(l);
  state = static_cast<std::uint8_t>(after);
  if (update != nullptr) {
    ++update->updated_voxels;
    if (after != before) update->changed.push_back(index);
    if (before == VoxelState::kUnknown) ++update->newly_known;
  }
}

void NativeMap::ApplyAll(std::span<const std::int64_t> voxels, float delta, ScanUpdate* update) {
  constexpr size_t kMinPerShare = 4096;  // below this the hand-off costs more than it saves
  if (walkers_.empty() || update == nullptr || voxels.size() < 2 * kMinPerShare) {
    for (std::int64_t i : voxels) Apply(i, delta, update);
    return;
  }
  // The voxels are distinct: contiguous shares update in parallel, and their changes appended in
  // share order are the changes in voxel order.
  const size_t per = (voxels.size() + walkers_.size() - 1) / walkers_.size();
  pool_->ParallelFor(static_cast<int>(walkers_.size()), [&](int k) {
    Walker& w = walkers_[static_cast<size_t>(k)];
    w.update.changed.clear();
    w.update.updated_voxels = 0;
    w.update.newly_known = 0;
    const size_t begin = std::min(voxels.size(), static_cast<size_t>(k) * per);
    const size_t end = std::min(voxels.size(), begin + per);
    for (size_t x = begin; x < end; ++x) Apply(voxels[x], delta, &w.update);
  });
  for (const Walker& w : walkers_) {
    update->changed.insert(update->changed.end(), w.update.changed.begin(), w.update.changed.end());
    update->updated_voxels += w.update.updated_voxels;
    update->newly_known += w.update.newly_known;
  }
}

namespace {

// OctoMap's computeRayKeys over the grid's linear indices: the origin's voxel included, the
// end's excluded, stopping where the ray leaves the grid (the grid is convex, so it never
// re-enters). Written for the optimiser: register state, selects, values rather than
// std::min references (measured 2.1 ms -> 1.25 ms per frame; integer masks were slower).
struct RayWalker {
  double tx, ty, tz, dx, dy, dz, length;
  std::int64_t index, sx, sy, sz;
  int cx, cy, cz, ex, ey, ez, stx, sty, stz;
  bool alive{false};

  // Returns the origin voxel's index, or -1 when the ray has no voxel to visit.
  std::int64_t Start(const GridGeometry& g, const Vec3& origin_W, const Vec3& end_W) {
    alive = false;
    const Index3 key0 = g.KeyOf(origin_W), key_end = g.KeyOf(end_W);
    if (key0 == key_end) return -1;
    const Index3 c = key0 - g.key_lo(), ce = key_end - g.key_lo();
    const double res = g.resolution_m();
    Vec3 dir = end_W - origin_W;
    length = dir.norm();
    dir /= length;
    const std::int64_t stride[3] = {1, g.dims().x(),
                                    static_cast<std::int64_t>(g.dims().x()) * g.dims().y()};
    int step[3];
    double t_max[3], t_delta[3];
    InitDda(origin_W, dir, key0, res, step, t_max, t_delta);
    tx = t_max[0], ty = t_max[1], tz = t_max[2];
    dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
    stx = step[0], sty = step[1], stz = step[2];
    sx = step[0] * stride[0], sy = step[1] * stride[1], sz = step[2] * stride[2];
    cx = c.x(), cy = c.y(), cz = c.z();
    ex = ce.x(), ey = ce.y(), ez = ce.z();
    index = g.Linear(c);
    alive = true;
    return index;
  }

  // Advances one voxel; returns its index, or -1 (and stops) at the end.
  std::int64_t Step(const int* dims) {
    const bool bx = tx < ty && tx < tz;
    const bool by = !bx && ty < tz;
    const bool bz = !bx && !by;
    cx += bx ? stx : 0;
    cy += by ? sty : 0;
    cz += bz ? stz : 0;
    tx += bx ? dx : 0.0;
    ty += by ? dy : 0.0;
    tz += bz ? dz : 0.0;
    index += bx ? sx : (by ? sy : sz);
    const bool outside = static_cast<unsigned>(cx) >= static_cast<unsigned>(dims[0]) ||
                         static_cast<unsigned>(cy) >= static_cast<unsigned>(dims[1]) ||
                         static_cast<unsigned>(cz) >= static_cast<unsigned>(dims[2]);
    const bool at_end = cx == ex && cy == ey && cz == ez;
    // By value: std::min returns a reference, which made the compiler spill t to the stack.
    const double txy = tx < ty ? tx : ty;
    const double t_next = txy < tz ? txy : tz;
    if (outside || at_end || t_next > length) {
      alive = false;
      return -1;
    }
    return index;
  }
};

}  // namespace

template <typename F>
void NativeMap::TraverseAll(const Vec3& origin_W, std::span<const Vec3> ends_W, F&& visit) const {
  const GridGeometry& g = geometry_;
  if (!g.InGrid(g.CoordOf(origin_W))) {
    // Origin outside the grid (not the case for a UAV inside its bounds): the generic walk.
    for (const Vec3& end : ends_W) {
      TraverseRay(origin_W, end, g.resolution_m(), [&](const Index3& key) {
        const Index3 c = key - g.key_lo();
        if (g.InGrid(c)) visit(g.Linear(c));
      });
    }
    return;
  }
  const int dims[3] = {g.dims().x(), g.dims().y(), g.dims().z()};
  RayWalker w;
  for (const Vec3& end : ends_W) {
    std::int64_t i = w.Start(g, origin_W, end);
    while (i >= 0) {
      visit(i);
      i = w.Step(dims);
    }
  }
}

void NativeMap::WalkInBlocks(const Vec3& origin_W, std::uint8_t free_mark, size_t blocks) {
  ends_.assign(hit_centers_.begin(), hit_centers_.end());
  ends_.insert(ends_.end(), free_centers_.begin(), free_centers_.end());
  const auto shares = static_cast<int>(walkers_.size());
  const size_t per = (ends_.size() + blocks - 1) / blocks;
  pool_->ParallelFor(shares, [&](int k) {
    Walker& w = walkers_[static_cast<size_t>(k)];
    w.visited.clear();
    w.block_end.clear();
    for (size_t b = static_cast<size_t>(k); b < blocks; b += walkers_.size()) {
      const size_t begin = std::min(ends_.size(), b * per);
      const size_t end = std::min(ends_.size(), begin + per);
      TraverseAll(origin_W, std::span<const Vec3>(ends_.data() + begin, end - begin),
                  [&](std::int64_t i) {
                    auto& st = w.stamp[static_cast<size_t>(i)];
                    if (st == free_mark) return;
                    st = free_mark;
                    w.visited.push_back(i);
                  });
      w.block_end.push_back(w.visited.size());
    }
  });
}

void NativeMap::SetTouchedBox(const Vec3& origin_W, ScanUpdate* update) const {
  // Every updated voxel lies in the box of the origin and the ray ends.
  Vec3 lo = origin_W, hi = origin_W;
  for (const auto* list : {&hit_centers_, &free_centers_}) {
    for (const Vec3& p : *list) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Index3 last = geometry_.dims() - Index3::Ones();
  update->touched_min = geometry_.CoordOf(lo).cwiseMax(Index3::Zero()).cwiseMin(last);
  update->touched_max = geometry_.CoordOf(hi).cwiseMax(Index3::Zero()).cwiseMin(last);
  if (free_.empty() && occupied_.empty()) {
    update->touched_min = geometry_.dims();
    update->touched_max = Index3::Constant(-1);
  }
}

void NativeMap::Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                          std::span<const Vec3> free_ends_W, ScanUpdate* update) {
  if (frame_ >= 127) {
    std::fill(stamp_.begin(), stamp_.end(), std::uint8_t{0});
    for (Walker& w : walkers_) std::fill(w.stamp.begin(), w.stamp.end(), std::uint8_t{0});
    frame_ = 0;
  }
  ++frame_;
  const auto occ_mark = static_cast<std::uint8_t>(2 * frame_);
  const auto free_mark = static_cast<std::uint8_t>(2 * frame_ + 1);
  Discretize(hits_W, free_ends_W, pool_.get());
  occupied_.clear();
  free_.clear();
  // Occupied first, so that a voxel both hit and passed through in this frame counts as hit.
  for (const Vec3& p : hit_centers_) {
    const auto i = geometry_.IndexOf(p);
    if (!i) continue;
    auto& s = stamp_[static_cast<size_t>(*i)];
    if (s != occ_mark) {
      s = occ_mark;
      occupied_.push_back(*i);
    }
  }
  auto visit = [&](std::int64_t i) {
    auto& s = stamp_[static_cast<size_t>(i)];
    if (s == occ_mark || s == free_mark) return;
    s = free_mark;
    free_.push_back(i);
  };
  if (walkers_.size() <= 1) {
    TraverseAll(origin_W, hit_centers_, visit);
    TraverseAll(origin_W, free_centers_, visit);
  } else {
    // The rays in blocks dealt round the walkers (hits are short, free rays long: contiguous
    // halves would leave one walker idle), each walker with its own stamps. Merging the blocks'
    // first-visit lists in block order gives the voxels in the order one walk of every ray
    // would: a voxel's first visit overall lies in the earliest block that has it, and that
    // block's walker had not seen it in an earlier block of its own.
    constexpr size_t kBlocksPerWalker = 8;
    const size_t blocks = kBlocksPerWalker * walkers_.size();
    WalkInBlocks(origin_W, free_mark, blocks);
    for (size_t b = 0; b < blocks; ++b) {
      const Walker& w = walkers_[b % walkers_.size()];
      const size_t j = b / walkers_.size();
      const size_t begin = j == 0 ? 0 : w.block_end[j - 1];
      for (size_t x = begin; x < w.block_end[j]; ++x) visit(w.visited[x]);
    }
  }
  ApplyAll(free_, miss_log_, update);
  ApplyAll(occupied_, hit_log_, update);
  if (update != nullptr) SetTouchedBox(origin_W, update);
}

void NativeMap::ForEachKnown(const std::function<void(std::int64_t, float)>& f) const {
  const auto n = static_cast<std::int64_t>(log_odds_.size());
  for (std::int64_t i = 0; i < n; ++i) {
    const float l = log_odds_[static_cast<size_t>(i)];
    if (l == l) f(i, l);
  }
}

}  // namespace eaae
