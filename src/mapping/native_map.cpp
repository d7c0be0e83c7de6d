#include "native_map.hpp"

#include <emmintrin.h>

#include <algorithm>
#include <atomic>
#include <limits>

#include "eaae/core/parallel.hpp"

namespace eaae {

NativeMap::NativeMap(const GridGeometry& geometry, const SensorModel& model, int threads,
                     std::shared_ptr<ThreadPool> pool)
    : OccupancyMap(geometry, model),
      book_(occupied_log_, hit_log_, miss_log_, clamp_min_log_, clamp_max_log_),
      codes_(geometry.size(), LogOddsCodes::kUnknown),
      pool_(pool ? std::move(pool) : std::make_shared<ThreadPool>(threads)) {
  walkers_.resize(static_cast<size_t>(pool_->threads() > 1 ? pool_->threads() : 0));
  log_odds_codes_ = &codes_;
}

void NativeMap::ApplyRun(std::span<const std::int64_t> voxels, bool hit, ScanUpdate* update) {
  // Consecutive voxels of a ray mostly share a page: one lookup per page change.
  constexpr int kBits = VoxelPages<std::uint16_t>::kPageBits;
  constexpr std::int64_t kMask = VoxelPages<std::uint16_t>::kPageSize - 1;
  std::int64_t page = -1;
  std::uint16_t* l = nullptr;
  for (std::int64_t i : voxels) {
    if ((i >> kBits) != page) {
      page = i >> kBits;
      l = codes_.Page(i);
    }
    std::uint16_t& code = l[i & kMask];
    const std::uint16_t before = code;
    code = hit ? book_.AfterHit(before) : book_.AfterMiss(before);
    if (update != nullptr) {
      ++update->updated_voxels;
      if (StateOfCode(code) != StateOfCode(before)) update->changed.push_back(i);
      if (before == LogOddsCodes::kUnknown) ++update->newly_known;
    }
  }
}

void NativeMap::ApplyAll(std::span<const std::int64_t> voxels, bool hit, ScanUpdate* update) {
  constexpr size_t kMinPerShare = 4096;  // below this the hand-off costs more than it saves
  if (walkers_.empty() || update == nullptr || voxels.size() < 2 * kMinPerShare) {
    ApplyRun(voxels, hit, update);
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
    ApplyRun(voxels.subspan(begin, end - begin), hit, &w.update);
  });
  for (const Walker& w : walkers_) {
    update->changed.insert(update->changed.end(), w.update.changed.begin(), w.update.changed.end());
    update->updated_voxels += w.update.updated_voxels;
    update->newly_known += w.update.newly_known;
  }
}

namespace {

// OctoMap's computeRayKeys over the indices of the frame's box, two rays at a time: the origin's
// voxel included, the end's excluded, stopping where a ray leaves the box (which holds the
// origin's and the end's voxels, so within the grid a ray never leaves it before its end).
// A step waits on the one before it (compare, select, add); one ray alone leaves the core idle,
// and a branch on the axis to step is mispredicted at random. So the two rays' border
// distances share SSE2 registers (lane 0 and 1), the axis is chosen by masks, and the integer
// part follows from the masks. The arithmetic is that of one ray walked alone: t + (b ? d : 0)
// and the same comparisons, so the voxels are the same.
struct RayPair {
  // A lane's voxel as its progress along each axis from the box's face it moves away from, in
  // 21-bit fields of one word (x low): a step adds one to a field, and a field reaches bit 20
  // when adding (2^20 - the box's size) to it carries, which is where the ray leaves the box.
  static constexpr int kFieldBits = 21;
  static constexpr std::uint64_t kOne[3] = {1, std::uint64_t{1} << kFieldBits,
                                            std::uint64_t{1} << (2 * kFieldBits)};
  static constexpr std::uint64_t kCarry = (kOne[0] | kOne[1] | kOne[2]) << (kFieldBits - 1);
  static constexpr std::uint64_t kNever = ~std::uint64_t{0};  // an end outside the box

  __m128d tx, ty, tz, dx, dy, dz, length;
  std::int64_t index[2];
  std::int64_t stride[2][3];  // the box index's step along each axis
  std::uint64_t progress[2], end[2];
  std::uint64_t leave{0};  // per field 2^20 - the box's size on that axis
  int alive{0};            // bit r: lane r has a voxel to visit

  explicit RayPair(const int* dims) {
    for (int i = 0; i < 3; ++i)
      leave += ((std::uint64_t{1} << (kFieldBits - 1)) - dims[i]) * kOne[i];
  }

  // Sets lane r to the ray; false (the lane dead) when the ray has no voxel to visit.
  bool Start(int r, const GridGeometry& g, const BoxStamps& box, const int* dims,
             const Vec3& origin_W, const Vec3& end_W, double lane[7][2]) {
    const Index3 key0 = g.KeyOf(origin_W), key_end = g.KeyOf(end_W);
    if (key0 == key_end) return false;
    const Index3 c0 = key0 - g.key_lo(), ce = key_end - g.key_lo();
    Vec3 dir = end_W - origin_W;
    const double len = dir.norm();
    dir /= len;
    const std::int64_t strides[3] = {1, box.stride_y(), box.stride_z()};
    int step[3];
    double t_max[3], t_delta[3];
    InitDda(origin_W, dir, key0, g.resolution_m(), step, t_max, t_delta);
    const Index3 b = c0 - box.lo(), be = ce - box.lo();
    progress[r] = 0;
    end[r] = 0;
    for (int i = 0; i < 3; ++i) {
      lane[i][r] = t_max[i];
      lane[3 + i][r] = t_delta[i];
      stride[r][i] = step[i] * strides[i];
      const auto along = [&](int c) { return step[i] < 0 ? dims[i] - 1 - c : c; };
      progress[r] += static_cast<std::uint64_t>(along(b[i])) * kOne[i];
      // An end outside the box is never reached: the ray leaves the box first.
      if (be[i] < 0 || be[i] >= dims[i]) end[r] = kNever;
      if (end[r] != kNever) end[r] += static_cast<std::uint64_t>(along(be[i])) * kOne[i];
    }
    lane[6][r] = len;
    index[r] = box.Index(c0);
    alive |= 1 << r;
    return true;
  }
  void Load(const double lane[7][2]) {
    __m128d* v[7] = {&tx, &ty, &tz, &dx, &dy, &dz, &length};
    for (int i = 0; i < 7; ++i) *v[i] = _mm_loadu_pd(lane[i]);
  }

  // Advances both lanes one voxel; clears the bit of a lane that reached its end.
  [[gnu::always_inline]] void Step() {
    const __m128d bx = _mm_and_pd(_mm_cmplt_pd(tx, ty), _mm_cmplt_pd(tx, tz));
    const __m128d by = _mm_andnot_pd(bx, _mm_cmplt_pd(ty, tz));
    const __m128d bz = _mm_andnot_pd(_mm_or_pd(bx, by), _mm_castsi128_pd(_mm_set1_epi32(-1)));
    tx = _mm_add_pd(tx, _mm_and_pd(bx, dx));
    ty = _mm_add_pd(ty, _mm_and_pd(by, dy));
    tz = _mm_add_pd(tz, _mm_and_pd(bz, dz));
    const __m128d t_next = _mm_min_pd(_mm_min_pd(tx, ty), tz);
    int stop = _mm_movemask_pd(_mm_cmpgt_pd(t_next, length));
    const int kx = _mm_movemask_pd(bx), ky = _mm_movemask_pd(by);
    for (int r = 0; r < 2; ++r) {
      const int axis = 2 - 2 * ((kx >> r) & 1) - ((ky >> r) & 1);
      index[r] += stride[r][axis];
      progress[r] += kOne[axis];
      const bool outside = ((progress[r] + leave) & kCarry) != 0;
      stop |= (outside || progress[r] == end[r]) << r;
    }
    alive &= ~stop;
  }
};

}  // namespace

void NativeMap::FirstVisits::Append(const std::uint32_t* voxels, size_t n) const {
  // Branch-free: whether a voxel was seen already is close to random along a ray. The fields
  // are copied: a byte store may alias them, so the compiler would reload them every voxel.
  std::uint8_t* const st = stamps;
  const std::uint8_t occ = occupied, fresh_mark = mark;
  std::uint32_t* const first = out->Grow(n);
  std::uint32_t* o = first;
  for (size_t k = 0; k < n; ++k) {
    const std::uint32_t v = voxels[k];
    const std::uint8_t s = st[v];
    const auto is_occ = static_cast<std::uint8_t>(-static_cast<int>(s == occ));
    st[v] = static_cast<std::uint8_t>(fresh_mark ^ ((fresh_mark ^ s) & is_occ));  // occ stays
    *o = v;
    o += static_cast<size_t>((s != occ) & (s != fresh_mark));
  }
  out->size += static_cast<size_t>(o - first);
}

void NativeMap::TraverseAll(const Vec3& origin_W, std::span<const Vec3> ends_W, VoxelList* lanes,
                            const FirstVisits& visits) const {
  const GridGeometry& g = geometry_;
  const BoxStamps& box = stamp_;  // every walker's stamps cover the same box
  const bool fits = (box.dims().array() < (1 << (RayPair::kFieldBits - 1))).all();
  if (!g.InGrid(g.CoordOf(origin_W)) || !fits) {
    // Origin outside the grid (not the case for a UAV inside its bounds), or a box longer than
    // the pair's fields (100 km at 0.1 m): the generic walk.
    for (const Vec3& end : ends_W) {
      TraverseRay(origin_W, end, g.resolution_m(), [&](const Index3& key) {
        const Index3 c = key - g.key_lo();
        if (!g.InGrid(c) || !box.Contains(c)) return;
        const auto v = static_cast<std::uint32_t>(box.Index(c));
        visits.Append(&v, 1);
      });
    }
    return;
  }
  const int dims[3] = {box.dims().x(), box.dims().y(), box.dims().z()};
  // Each axis moves one way and stays in the box, so a ray visits at most this many voxels.
  const size_t most = static_cast<size_t>(dims[0]) + dims[1] + dims[2];
  // Each lane's voxels go to its own buffer and are visited ray after ray, in the order one
  // walk of every ray would visit them.
  lanes->clear();
  std::uint32_t* const a = lanes->Grow(2 * most);
  std::uint32_t* const b = a + most;
  size_t i = 0;
  while (i < ends_W.size()) {
    RayPair pair(dims);
    double lane[7][2] = {};
    for (int r = 0; r < 2; ++r) {
      while (i < ends_W.size() && !pair.Start(r, g, box, dims, origin_W, ends_W[i++], lane)) {
      }
    }
    if (pair.alive == 0) break;
    if (pair.alive == 1) {
      // Lane 1 found no ray: it holds a copy of lane 0 and steps harmlessly, unrecorded.
      for (int k = 0; k < 7; ++k) lane[k][1] = lane[k][0];
      for (int k = 0; k < 3; ++k) pair.stride[1][k] = pair.stride[0][k];
      pair.index[1] = pair.index[0];
      pair.progress[1] = pair.progress[0];
      pair.end[1] = pair.end[0];
    }
    pair.Load(lane);
    size_t n[2] = {0, 0};
    // A copy whose address never escapes stays in registers: the buffers' stores could alias a
    // pair in memory, forcing its reload at every step.
    RayPair w = pair;
    while (w.alive != 0) {
      a[n[0]] = static_cast<std::uint32_t>(w.index[0]);
      b[n[1]] = static_cast<std::uint32_t>(w.index[1]);
      n[0] += static_cast<size_t>(w.alive & 1);
      n[1] += static_cast<size_t>(w.alive >> 1);
      w.Step();
    }
    visits.Append(a, n[0]);
    visits.Append(b, n[1]);
  }
}

void NativeMap::WalkInBlocks(const Vec3& origin_W, std::uint8_t free_mark, size_t blocks) {
  ends_.assign(hit_centers_.begin(), hit_centers_.end());
  ends_.insert(ends_.end(), free_centers_.begin(), free_centers_.end());
  const auto shares = static_cast<int>(walkers_.size());
  const size_t per = (ends_.size() + blocks - 1) / blocks;
  blocks_.resize(blocks);
  // Blocks taken as walkers come free: the cores need not be equally fast (on a shared host one
  // was measured a quarter slower than the other). Each walker takes its blocks in increasing
  // order, which the merge needs.
  std::atomic<size_t> next{0};
  pool_->ParallelFor(shares, [&](int k) {
    Walker& w = walkers_[static_cast<size_t>(k)];
    w.visited.clear();
    for (size_t b = next++; b < blocks; b = next++) {
      const size_t begin = std::min(ends_.size(), b * per);
      const size_t end = std::min(ends_.size(), begin + per);
      const size_t first = w.visited.size;
      // The walker's stamps hold free marks only.
      TraverseAll(origin_W, std::span<const Vec3>(ends_.data() + begin, end - begin), &w.lanes,
                  FirstVisits{w.stamp.view().stamps, free_mark, free_mark, &w.visited});
      blocks_[b] = Block{k, first, w.visited.size};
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
  const FirstVisits visits{stamps.stamps, occ_mark, free_mark, &free_box_};
  if (walkers_.size() <= 1) {
    TraverseAll(origin_W, hit_centers_, &lanes_, visits);
    TraverseAll(origin_W, free_centers_, &lanes_, visits);
  } else {
    // The rays in blocks taken by the walkers as they come free (hits are short, free rays long:
    // contiguous halves would leave one walker idle), each walker with its own stamps. Merging
    // the blocks' first-visit lists in block order gives the voxels in the order one walk of
    // every ray would: a voxel's first visit overall lies in the earliest block that has it, and
    // that block's walker had not seen it in an earlier block of its own.
    constexpr size_t kBlocksPerWalker = 16;
    WalkInBlocks(origin_W, free_mark, kBlocksPerWalker * walkers_.size());
    for (const Block& b : blocks_) {
      visits.Append(walkers_[static_cast<size_t>(b.walker)].visited.data() + b.begin,
                    b.end - b.begin);
    }
  }
  free_.resize(free_box_.size);
  for (size_t k = 0; k < free_box_.size; ++k)
    free_[k] = geometry_.Linear(stamp_.Coord(free_box_.data()[k]));
  ApplyAll(free_, false, update);
  ApplyAll(occupied_, true, update);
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
  ApplyAll(voxels.miss, false, update);
  ApplyAll(voxels.hit, true, update);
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
  codes_.ForEachPage([&](std::int64_t first, const std::uint16_t* codes, int count) {
    for (int k = 0; k < count; ++k) {
      if (codes[k] != LogOddsCodes::kUnknown) f(first + k, book_.Value(codes[k]));
    }
  });
}

std::int64_t NativeMap::MemoryBytes() const {
  std::int64_t bytes = codes_.bytes() + book_.bytes() + static_cast<std::int64_t>(stamp_.bytes());
  for (const Walker& w : walkers_) bytes += static_cast<std::int64_t>(w.stamp.bytes());
  return bytes;
}

}  // namespace eaae
