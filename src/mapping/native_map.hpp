#pragma once
// Dense native backend: one float of log-odds per voxel inside the bounds (NaN unknown) and a
// per-voxel frame stamp so that each voxel is updated once per frame.
#include <memory>
#include <vector>

#include "eaae/core/parallel.hpp"

#include "eaae/mapping/occupancy_map.hpp"

namespace eaae {

/// MapParams::ray_seed_stride and ray_stop_after (seed_stride 0: every ray walked whole).
struct RaySharing {
  int seed_stride{0};
  int stop_after{3};
};

class NativeMap final : public OccupancyMap {
 public:
  /// `pool`: the threads that walk the rays (one of its own of `threads` when null).
  NativeMap(const GridGeometry& geometry, const SensorModel& model, int threads = 1,
            std::shared_ptr<ThreadPool> pool = nullptr, RaySharing sharing = {});
  std::string backend_name() const override { return "native"; }
  std::unique_ptr<OccupancyMap> Clone() const override {
    std::unique_ptr<NativeMap> copy(new NativeMap(*this));
    copy->dense_state_ = copy->state_.data();
    return copy;
  }
  float LogOdds(std::int64_t index) const override { return log_odds_[static_cast<size_t>(index)]; }
  void Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                 std::span<const Vec3> free_ends_W, ScanUpdate* update) override;
  void ForEachKnown(const std::function<void(std::int64_t, float)>& f) const override;
  void SetLogOdds(std::int64_t index, float log_odds) override {
    log_odds_[static_cast<size_t>(index)] = log_odds;
    state_[static_cast<size_t>(index)] = static_cast<std::uint8_t>(StateOf(log_odds));
  }

 private:
  NativeMap(const NativeMap&) = default;  // Clone's, which points dense_state_ at the copy
  void Apply(std::int64_t index, float delta, ScanUpdate* update);
  /// Apply to each of distinct voxels, in parallel shares when there are many.
  void ApplyAll(std::span<const std::int64_t> voxels, float delta, ScanUpdate* update);
  template <typename F>
  void TraverseAll(const Vec3& origin_W, std::span<const Vec3> ends_W, F&& visit) const;
  /// Walks every ray in blocks dealt round the walkers; each walker's first visits (by its own
  /// stamps, `free_mark` this frame) per block in its visited and block_end lists.
  void WalkInBlocks(const Vec3& origin_W, std::span<const Vec3> ends_W, std::uint8_t free_mark,
                    size_t blocks);
  /// The same for shared rays: each walked from its end back towards origin_W, until
  /// stop_after voxels in a row hold `seed_mark` in stamp_ (read only).
  void WalkSharedInBlocks(const Vec3& origin_W, std::span<const Vec3> ends_W,
                          std::uint8_t free_mark, std::uint8_t seed_mark, size_t blocks);
  /// Every ray's free voxels (those not `occ_mark`) into free_, in one walk's order.
  void WalkAll(const Vec3& origin_W, std::uint8_t occ_mark, std::uint8_t free_mark);
  /// Whole rays (every seed_stride-th end, and every end outside the grid) first, then the
  /// rest from their ends until they meet the whole rays' voxels.
  void WalkShared(const Vec3& origin_W, std::uint8_t occ_mark, std::uint8_t free_mark,
                  std::uint8_t seed_mark);
  /// Walks each ray from its end's voxel (excluded) towards origin_W's (excluded), visiting
  /// voxels until stop_after in a row hold `seed_mark` in stamp_.
  template <typename F>
  void WalkBack(const Vec3& origin_W, std::span<const Vec3> ends_W, std::uint8_t seed_mark,
                F&& visit) const;
  /// The walkers' first visits, block by block, through `visit`.
  template <typename F>
  void MergeBlocks(size_t blocks, F&& visit) const;
  /// The box of the voxels a frame from origin_W to the ray ends can have updated.
  void SetTouchedBox(const Vec3& origin_W, ScanUpdate* update) const;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> state_;  // StateOf(log_odds_), kept with it
  // One byte per voxel keeps the stamps cache-resident during ray traversal; three marks a
  // frame (hit, free, crossed by a whole ray) cycle and are cleared once every 84 frames.
  std::vector<std::uint8_t> stamp_;
  std::uint8_t frame_{0};
  std::vector<std::int64_t> occupied_, free_;  // scratch, reused
  // Per pool thread: its own stamps (same cycle as stamp_) and first-visit list.
  struct Walker {
    std::vector<std::uint8_t> stamp;
    std::vector<std::int64_t> visited;
    std::vector<size_t> block_end;  // where each of its blocks' visits end in `visited`
    ScanUpdate update;              // its share's changes in ApplyAll
  };
  std::vector<Walker> walkers_;
  std::vector<Vec3> ends_;            // scratch: hit centres then free ends
  std::vector<Vec3> seeds_, shared_;  // scratch: the whole rays' ends and the shared rays'
  RaySharing sharing_;
  std::shared_ptr<ThreadPool> pool_;
};

}  // namespace eaae
