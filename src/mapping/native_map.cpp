#include "native_map.hpp"

#include <algorithm>
#include <limits>

#include "eaae/core/parallel.hpp"

namespace eaae {

NativeMap::NativeMap(const GridGeometry& geometry, const SensorModel& model, int threads,
                     std::shared_ptr<ThreadPool> pool)
    : OccupancyMap(geometry, model),
      log_odds_(geometry.size(), std::numeric_limits<float>::quiet_NaN()),
      pool_(pool ? std::move(pool) : std::make_shared<ThreadPool>(threads)) {
  walkers_.resize(static_cast<size_t>(pool_->threads() > 1 ? pool_->threads() : 0));
  log_odds_pages_ = &log_odds_;
}

void NativeMap::ApplyRun(std::span<const std::int64_t> voxels, float delta, ScanUpdate* update) {
  // Consecutive voxels of a ray mostly share a page: one lookup per page change.
  constexpr int kBits = VoxelPages<float>::kPageBits;
  constexpr std::int64_t kMask = VoxelPages<float>::kPageSize - 1;
  std::int64_t page = -1;
  float* l = nullptr;
  for (std::int64_t i : voxels) {
    if ((i >> kBits) != page) {
      page = i >> kBits;
      l = log_odds_.Page(i);
    }
    float& log_odds = l[i & kMask];
    const VoxelState before = StateOf(log_odds);
    const float base = log_odds != log_odds ? 0.0f : log_odds;
    log_odds = std::clamp(base + delta, clamp_min_log_, clamp_max_log_);
    const VoxelState after = StateOf(log_odds);
    if (update != nullptr) {
      ++update->updated_voxels;
      if (after != before) update->changed.push_back(i);
      if (before == VoxelState::kUnknown) ++update->newly_known;
    }
  }
}

void NativeMap::ApplyAll(std::span<const std::int64_t> voxels, float delta, ScanUpdate* update) {
  constexpr size_t kMinPerShare = 4096;  // below this the hand-off costs more than it saves
  if (walkers_.empty() || update == nullptr || voxels.size() < 2 * kMinPerShare) {
    ApplyRun(voxels, delta, update);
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
    ApplyRun(voxels.subspan(begin, end - begin), delta, &w.update);
  });
  for (const Walker& w : walkers_) {
    update->changed.insert(update->changed.end(), w.update.changed.begin(), w.update.changed.end());
    update->updated_voxels += w.update.updated_voxels;
    update->newly_known += w.update.newly_known;
  }
}

namespace {

// OctoMap's computeRayKeys over the indices of the frame's box: the origin's voxel included,
// the end's excluded, stopping where the ray leaves the box (which holds the origin's and the
// end's voxels, so within the grid the ray never leaves it before its end). Written for the
// optimiser: register state, selects, values rather than std::min references (measured 2.1 ms
// -> 1.25 ms per frame; integer masks were slower).
struct RayWalker {
  double tx, ty, tz, dx, dy, dz, length;
  std::int64_t index, sx, sy, sz;             // box index and its steps
  int cx, cy, cz, ex, ey, ez, stx, sty, stz;  // box coordinates

  // False when the ray has no voxel to visit; else the origin's voxel is the first.
  [[gnu::always_inline]] bool Start(const GridGeometry& g, const BoxStamps& box,
                                    const Vec3& origin_W, const Vec3& end_W) {
    const Index3 key0 = g.KeyOf(origin_W), key_end = g.KeyOf(end_W);
    if (key0 == key_end) return false;
    const Index3 c = key0 - g.key_lo(), ce = key_end - g.key_lo();
    const double res = g.resolution_m();
    Vec3 dir = end_W - origin_W;
    length = dir.norm();
    dir /= length;
    const std::int64_t stride[3] = {1, box.stride_y(), box.stride_z()};
    int step[3];
    double t_max[3], t_delta[3];
    InitDda(origin_W, dir, key0, res, step, t_max, t_delta);
    tx = t_max[0], ty = t_max[1], tz = t_max[2];
    dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
    stx = step[0], sty = step[1], stz = step[2];
    sx = step[0] * stride[0], sy = step[1] * stride[1], sz = step[2] * stride[2];
    const Index3 b = c - box.lo(), be = ce - box.lo();
    cx = b.x(), cy = b.y(), cz = b.z();
    ex = be.x(), ey = be.y(), ez = be.z();
    index = box.Index(c);
    return true;
  }

  // Advances one voxel; false (and stops) at the end.
  bool Step(const int* dims) {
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
    return !(outside || at_end || t_next > length);
  }
};

}  // namespace

template <typename F>
void NativeMap::TraverseAll(const Vec3& origin_W, std::span<const Vec3> ends_W, F&& visit) const {
  const GridGeometry& g = geometry_;
  const BoxStamps& box = stamp_;  // every walker's stamps cover the same box
  if (!g.InGrid(g.CoordOf(origin_W))) {
    // Origin outside the grid (not the case for a UAV inside its bounds): the generic walk.
    for (const Vec3& end : ends_W) {
      TraverseRay(origin_W, end, g.resolution_m(), [&](const Index3& key) {
        const Index3 c = key - g.key_lo();
        if (g.InGrid(c) && box.Contains(c)) visit(box.Index(c));
      });
    }
    return;
  }
  const int dims[3] = {box.dims().x(), box.dims().y(), box.dims().z()};
  RayWalker start;
  for (const Vec3& end : ends_W) {
    if (!start.Start(g, box, origin_W, end)) continue;
    // A copy whose address never escapes (Start may not be inlined) stays in registers: the
    // visit's byte stores could alias a walker in memory, forcing its reload at every step.
    RayWalker w = start;
    do {
      visit(w.index);
    } while (w.Step(dims));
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
                  [&, stamps = w.stamp.view()](std::int64_t v) {
                    auto& st = stamps.stamps[v];
                    if (st == free_mark) return;
                    st = free_mark;
                    w.visited.push_back(static_cast<std::uint32_t>(v));
                  });
      w.block_end.push_back(w.visited.size());
    }
  });
}

void NativeMap::FrameBox(const Vec3& origin_W, Index3* lo, Index3* hi) const {
  Vec3 p_lo = origin_W, p_hi = origin_W;
  for (const auto* list : {&hit_centers_, &free_centers_}) {
    for (const Vec3& p : *list) {
      p_lo = p_lo.cwiseMin(p);
      p_hi = p_hi.cwiseMax(p);
    }
  }
  const Index3 last = geometry_.dims() - Index3::Ones();
  *lo = geometry_.CoordOf(p_lo).cwiseMax(Index3::Zero()).cwiseMin(last);
  *hi = geometry_.CoordOf(p_hi).cwiseMax(Index3::Zero()).cwiseMin(last);
}

void NativeMap::Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                          std::span<const Vec3> free_ends_W, ScanUpdate* update) {
  if (frame_ >= 127) {
    stamp_.Clear();
    for (Walker& w : walkers_) w.stamp.Clear();
    frame_ = 0;
  }
  ++frame_;
  const auto occ_mark = static_cast<std::uint8_t>(2 * frame_);
  const auto free_mark = static_cast<std::uint8_t>(2 * frame_ + 1);
  Discretize(hits_W, free_ends_W, pool_.get());
  // Every voxel a ray crosses lies in the box of its ends' voxels; a voxel's margin round the
  // frame's box leaves room for rounding in the walk.
  Index3 lo, hi;
  FrameBox(origin_W, &lo, &hi);
  const Index3 last = geometry_.dims() - Index3::Ones();
  const Index3 stamp_lo = (lo - Index3::Ones()).cwiseMax(Index3::Zero());
  const Index3 stamp_hi = (hi + Index3::Ones()).cwiseMin(last);
  stamp_.Cover(stamp_lo, stamp_hi);
  for (Walker& w : walkers_) w.stamp.Cover(stamp_lo, stamp_hi);
  occupied_.clear();
  free_.clear();
  // Occupied first, so that a voxel both hit and passed through in this frame counts as hit.
  const BoxStamps::View stamps = stamp_.view();
  for (const Vec3& p : hit_centers_) {
    const Index3 c = geometry_.CoordOf(p);
    if (!geometry_.InGrid(c)) continue;
    auto& s = stamps.stamps[stamps.Index(c)];
    if (s != occ_mark) {
      s = occ_mark;
      occupied_.push_back(geometry_.Linear(c));
    }
  }
  // First visits as box indices (4 bytes each), turned into grid indices after the walk.
  free_box_.clear();
  auto visit = [&](std::int64_t v) {
    auto& s = stamps.stamps[v];
    if (s == occ_mark || s == free_mark) return;
    s = free_mark;
    free_box_.push_back(static_cast<std::uint32_t>(v));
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
  free_.resize(free_box_.size());
  for (size_t k = 0; k < free_box_.size(); ++k)
    free_[k] = geometry_.Linear(stamp_.Coord(free_box_[k]));
  ApplyAll(free_, miss_log_, update);
  ApplyAll(occupied_, hit_log_, update);
  if (update != nullptr) {
    // Every updated voxel lies in the frame's box.
    const bool any = !free_.empty() || !occupied_.empty();
    update->touched_min = any ? lo : geometry_.dims();
    update->touched_max = any ? hi : Index3::Constant(-1);
  }
}

void NativeMap::Apply(const VoxelUpdate& voxels, ScanUpdate* update) {
  const std::int64_t n = geometry_.size();
  const auto inside = [n](std::int64_t i) { return i >= 0 && i < n; };
  const bool all_inside = std::all_of(voxels.miss.begin(), voxels.miss.end(), inside) &&
                          std::all_of(voxels.hit.begin(), voxels.hit.end(), inside);
  if (!all_inside) {
    OccupancyMap::Apply(voxels, update);
    return;
  }
  ApplyAll(voxels.miss, miss_log_, update);
  ApplyAll(voxels.hit, hit_log_, update);
  if (update == nullptr) return;
  Index3 lo = geometry_.dims(), hi = Index3::Constant(-1);
  for (const auto* list : {&voxels.miss, &voxels.hit}) {
    for (std::int64_t i : *list) {
      const Index3 c = geometry_.Coord(i);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  }
  if (update->Touched()) {
    lo = lo.cwiseMin(update->touched_min);
    hi = hi.cwiseMax(update->touched_max);
  }
  update->touched_min = lo;
  update->touched_max = hi;
}

void NativeMap::ForEachKnown(const std::function<void(std::int64_t, float)>& f) const {
  log_odds_.ForEachPage([&](std::int64_t first, const float* values, int count) {
    for (int k = 0; k < count; ++k) {
      if (values[k] == values[k]) f(first + k, values[k]);
    }
  });
}

std::int64_t NativeMap::MemoryBytes() const {
  std::int64_t bytes = log_odds_.bytes() + static_cast<std::int64_t>(stamp_.bytes());
  for (const Walker& w : walkers_) bytes += static_cast<std::int64_t>(w.stamp.bytes());
  return bytes;
}

}  // namespace eaae
