#pragma once
// Native backend: a 16-bit code of each voxel's log-odds (LogOddsCodes: the float to the bit;
// 0 unknown, the top bit occupied) in pages allocated as space becomes known (VoxelPages), and,
// per frame, a stamp byte for each voxel of the frame's box so that each voxel is updated once
// per frame.
#include <algorithm>
#include <memory>
#include <vector>

#include "eaae/core/parallel.hpp"

#include "box_stamps.hpp"
#include "eaae/mapping/log_odds_codes.hpp"
#include "eaae/mapping/occupancy_map.hpp"

namespace eaae {

class NativeMap final : public OccupancyMap {
 public:
  /// `pool`: the threads that walk the rays (one of its own of `threads` when null).
  NativeMap(const GridGeometry& geometry, const SensorModel& model, int threads = 1,
            std::shared_ptr<ThreadPool> pool = nullptr);
  std::string backend_name() const override { return "native"; }
  std::unique_ptr<OccupancyMap> Clone() const override {
    std::unique_ptr<NativeMap> copy(new NativeMap(*this));
    copy->log_odds_codes_ = &copy->codes_;
    return copy;
  }
  float LogOdds(std::int64_t index) const override { return book_.Value(codes_.Get(index)); }
  void Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                 std::span<const Vec3> free_ends_W, ScanUpdate* update) override;
  void ForEachKnown(const std::function<void(std::int64_t, float)>& f) const override;
  void SetLogOdds(std::int64_t index, float log_odds) override {
    codes_.Set(index, book_.Code(log_odds));
  }
  void LastFrameUpdate(VoxelUpdate* out) const override {
    out->hit = occupied_;
    out->miss = free_;
  }
  void Apply(const VoxelUpdate& voxels, ScanUpdate* update) override;
  std::int64_t MemoryBytes() const override;

 private:
  NativeMap(const NativeMap&) = default;  // Clone's, which points log_odds_codes_ at the copy
  /// Updates each of the voxels in turn by one hit (hit) or one miss (log-odds, clamped).
  void ApplyRun(std::span<const std::int64_t> voxels, bool hit, ScanUpdate* update);
  /// Apply to each of distinct voxels, in parallel shares when there are many.
  void ApplyAll(std::span<const std::int64_t> voxels, bool hit, ScanUpdate* update);
  /// Box indices, grown without clearing what is past its size.
  struct VoxelList {
    std::vector<std::uint32_t> storage;
    size_t size{0};
    void clear() { size = 0; }
    const std::uint32_t* data() const { return storage.data(); }
    /// Room for n more after `size`.
    std::uint32_t* Grow(size_t n) {
      if (storage.size() < size + n) storage.resize(std::max(2 * storage.size(), size + n));
      return storage.data() + size;
    }
  };
  /// Keeps the voxels (box indices) not seen yet this frame: a voxel is seen when its stamp
  /// holds `occupied` or `mark`; a kept one is stamped `mark` and appended to `out`.
  struct FirstVisits {
    std::uint8_t* stamps;
    std::uint8_t occupied, mark;
    VoxelList* out;
    void Append(const std::uint32_t* voxels, size_t n) const;
  };
  /// Takes, ray after ray, each voxel a ray from origin_W to an end crosses (OctoMap's
  /// computeRayKeys: the origin's voxel included, the end's excluded) into `visits`; `lanes`:
  /// scratch for the voxels of the two rays walked side by side.
  void TraverseAll(const Vec3& origin_W, std::span<const Vec3> ends_W, VoxelList* lanes,
                   const FirstVisits& visits) const;
  /// Walks every ray in blocks taken by the walkers as they come free; each walker's first
  /// visits (by its own stamps, `free_mark` this frame) in its `visited`, each block's part of
  /// them in `blocks_`.
  void WalkInBlocks(const Vec3& origin_W, std::uint8_t free_mark, size_t blocks);
  /// The grid-coordinate box of the origin and the ray ends (every voxel the frame can update),
  /// clipped to the grid; empty (max below min) without ray ends.
  void FrameBox(const Vec3& origin_W, Index3* lo, Index3* hi) const;
  LogOddsCodes book_;
  VoxelPages<std::uint16_t> codes_;
  // The frame's stamps, over its box: they cycle and are cleared once every 127 frames.
  BoxStamps stamp_;
  std::uint8_t frame_{0};
  std::vector<std::int64_t> occupied_, free_;  // the last frame's voxels (LastFrameUpdate)
  VoxelList free_box_;                         // free_ as box indices
  // Per pool thread: its own stamps (same cycle as stamp_) and first-visit list.
  struct alignas(64) Walker {
    BoxStamps stamp;
    VoxelList visited;  // its blocks' first visits, block after block
    ScanUpdate update;  // its share's changes in ApplyAll
    VoxelList lanes;
  };
  VoxelList lanes_;  // the walk's scratch with one thread
  // Per block of rays: the walker that took it and where its first visits lie in the walker's
  // `visited`.
  struct Block {
    int walker;
    size_t begin, end;
  };
  std::vector<Block> blocks_;
  std::vector<Walker> walkers_;
  std::vector<Vec3> ends_;  // scratch: hit centres then free ends
  std::shared_ptr<ThreadPool> pool_;
};

}  // namespace eaae
