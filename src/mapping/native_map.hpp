#pragma once
// Dense native backend: one float of log-odds per voxel inside the bounds (NaN unknown) and a
// per-voxel frame stamp so that each voxel is updated once per frame.
#include <memory>
#include <vector>

#include "eaae/core/parallel.hpp"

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
  void WalkInBlocks(const Vec3& origin_W, std::uint8_t free_mark, size_t blocks);
  /// The box of the voxels a frame from origin_W to the ray ends can have updated.
  void SetTouchedBox(const Vec3& origin_W, ScanUpdate* update) const;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> state_;  // StateOf(log_odds_), kept with it
  // One byte per voxel keeps the stamps cache-resident during ray traversal; they cycle and are
  // cleared once every 127 frames.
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
  std::vector<Vec3> ends_;  // scratch: hit centres then free ends
  std::shared_ptr<ThreadPool> pool_;
};

}  // namespace eaae
