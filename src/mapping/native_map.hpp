#pragma once
// Native backend: a float of log-odds per voxel (NaN unknown; the state follows from it) in
// pages allocated as space becomes known (VoxelPages), and, per frame, a stamp byte for each
// voxel of the frame's box so that each voxel is updated once per frame.
#include <memory>
#include <vector>

#include "eaae/core/parallel.hpp"

#include "box_stamps.hpp"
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
    copy->log_odds_pages_ = &copy->log_odds_;
    return copy;
  }
  float LogOdds(std::int64_t index) const override { return log_odds_.Get(index); }
  void Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                 std::span<const Vec3> free_ends_W, ScanUpdate* update) override;
  void ForEachKnown(const std::function<void(std::int64_t, float)>& f) const override;
  void SetLogOdds(std::int64_t index, float log_odds) override { log_odds_.Set(index, log_odds); }
  void LastFrameUpdate(VoxelUpdate* out) const override {
    out->hit = occupied_;
    out->miss = free_;
  }
  void Apply(const VoxelUpdate& voxels, ScanUpdate* update) override;
  std::int64_t MemoryBytes() const override;

 private:
  NativeMap(const NativeMap&) = default;  // Clone's, which points log_odds_pages_ at the copy
  /// Updates each of the voxels in turn by delta (log-odds, clamped).
  void ApplyRun(std::span<const std::int64_t> voxels, float delta, ScanUpdate* update);
  /// Apply to each of distinct voxels, in parallel shares when there are many.
  void ApplyAll(std::span<const std::int64_t> voxels, float delta, ScanUpdate* update);
  template <typename F>
  void TraverseAll(const Vec3& origin_W, std::span<const Vec3> ends_W, F&& visit) const;
  /// Walks every ray in blocks dealt round the walkers; each walker's first visits (by its own
  /// stamps, `free_mark` this frame) per block in its visited and block_end lists.
  void WalkInBlocks(const Vec3& origin_W, std::uint8_t free_mark, size_t blocks);
  /// The grid-coordinate box of the origin and the ray ends (every voxel the frame can update),
  /// clipped to the grid; empty (max below min) without ray ends.
  void FrameBox(const Vec3& origin_W, Index3* lo, Index3* hi) const;
  VoxelPages<float> log_odds_;
  // The frame's stamps, over its box: they cycle and are cleared once every 127 frames.
  BoxStamps stamp_;
  std::uint8_t frame_{0};
  std::vector<std::int64_t> occupied_, free_;  // the last frame's voxels (LastFrameUpdate)
  std::vector<std::uint32_t> free_box_;        // free_ as box indices
  // Per pool thread: its own stamps (same cycle as stamp_) and first-visit list.
  struct Walker {
    BoxStamps stamp;
    std::vector<std::uint32_t> visited;  // box indices
    std::vector<size_t> block_end;       // where each of its blocks' visits end in `visited`
    ScanUpdate update;                   // its share's changes in ApplyAll
  };
  std::vector<Walker> walkers_;
  std::vector<Vec3> ends_;  // scratch: hit centres then free ends
  std::shared_ptr<ThreadPool> pool_;
};

}  // namespace eaae
