#pragma once
// Euclidean distance field: distance from each voxel centre to the nearest occupied voxel centre
// (optionally counting unknown as occupied), capped at max_distance_m. Updated per frame in the
// region the frame touched, by exact separable distance transforms (Felzenszwalb & Huttenlocher).
// A voxel holds its squared distance in voxels, an integer, in 16 bits: the distance in m is a
// table's entry for it, so each voxel takes two bytes and reads the float it would have held.
#include <memory>
#include <vector>

#include "eaae/core/parallel.hpp"
#include "eaae/core/params.hpp"
#include "eaae/mapping/occupancy_map.hpp"

namespace eaae {

struct EsdfParams {
  double max_distance_m{1.0};  ///< distances are capped here, m
  /// Unknown voxels count as obstacles for the distance. Not a key of the `esdf` section: a
  /// mission's explorable-space test needs the distance to occupied voxels only.
  bool unknown_is_occupied{false};
  /// Threads of the distance transforms (the field does not depend on it); a mission takes
  /// map.threads, so it is not a key of the `esdf` section.
  int threads{2};
  /// The `esdf` section's fields.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"max_distance_m", &max_distance_m, OpenClosed(0, 20),
                   "distances from obstacles are capped here, m (at most 255 voxels)"});
  }
  void Validate() const;
};

/// One thread's buffers for the one-dimensional transforms.
struct EsdfScratch {
  std::vector<float> f, d, z;
  std::vector<int> v;
  std::vector<std::uint8_t> row;   // a row's states, then its obstacle flags
  std::vector<std::uint16_t> out;  // a row's squared distances, as the field holds them
};

class Esdf {
 public:
  /// The cap, in voxels, that squared voxel distances in 16 bits allow.
  static constexpr int kMostCapVoxels = 255;
  /// `pool`: the threads of the transforms (one of its own of params.threads when null).
  /// Throws ParameterError when max_distance_m is more than kMostCapVoxels voxels.
  Esdf(const GridGeometry& geometry, const EsdfParams& params,
       std::shared_ptr<ThreadPool> pool = nullptr);
  const EsdfParams& params() const { return params_; }
  /// Recomputes the voxels within max_distance of the voxels whose obstacle status (occupied, or
  /// unknown when that counts) the frame flipped: a frame that only clears free space costs
  /// nothing. Returns the number of voxels recomputed.
  std::int64_t Update(const OccupancyMap& map, const ScanUpdate& update);
  /// The same in two steps, so that several frames share one recomputation: MarkDirty after
  /// each frame, Flush before the field is read. Returns what Flush recomputed.
  void MarkDirty(const OccupancyMap& map, const ScanUpdate& update);
  std::int64_t Flush(const OccupancyMap& map);
  bool dirty() const { return !dirty_.empty(); }
  /// Recomputes every voxel.
  void Recompute(const OccupancyMap& map);
  /// Distance at a voxel, m.
  float Distance(std::int64_t index) const { return metres_[dist_.Get(index)]; }
  /// Distance at the voxel holding p; 0 outside the grid (the outside is not free space).
  /// What the field measures distance to: occupied voxels, and unknown ones when they count.
  bool IsObstacle(VoxelState s) const {
    return s == VoxelState::kOccupied || (params_.unknown_is_occupied && s == VoxelState::kUnknown);
  }
  double DistanceAt(const Vec3& p_W) const {
    const auto i = geometry_.IndexOf(p_W);
    return i ? static_cast<double>(Distance(*i)) : 0.0;
  }
  /// Trilinear interpolation of the distance and its gradient (for optimisers).
  double Interpolate(const Vec3& p_W, Vec3* gradient_W) const;
  /// Bytes the field takes: pages only where a distance is below the cap, or an obstacle, and
  /// the table of distances.
  std::int64_t MemoryBytes() const {
    return dist_.bytes() + obstacle_.bytes() +
           static_cast<std::int64_t>(metres_.capacity() * sizeof(float));
  }

 private:
  std::int64_t ComputeBox(const OccupancyMap& map, const Index3& lo, const Index3& hi);
  // The x pass over one row of `len` voxels from grid index `row`: squared voxel distances to
  // the nearest obstacle on the row into `out` (those above `drop` as far); `left` is scratch.
  void RowSquaredDistances(const OccupancyMap& map, std::int64_t row, int len, float drop,
                           EsdfScratch& scratch, float* out);
  // Distances in m from the squared voxel distances of the grown box [glo, ...] (strides sy,
  // sz) into the field over [lo, hi].
  void WriteDistances(const Index3& lo, const Index3& hi, const Index3& glo, std::ptrdiff_t sy,
                      std::ptrdiff_t sz);
  // Runs body(scratch, begin, end) over contiguous shares of [0, len), one per thread.
  template <typename F>
  void Split(int len, F&& body);
  GridGeometry geometry_;
  EsdfParams params_;
  // Per voxel its squared distance in voxels, kCapped at and past the cap. Voxels far from every
  // obstacle hold the fill (kCapped, or 0 with unknown as obstacle) and take no memory.
  static constexpr std::uint16_t kCapped = 0xFFFF;
  VoxelPages<std::uint16_t> dist_;
  // Per squared voxel distance (kCapped the last), the distance in m: min(cap, sqrt(sq) * res)
  // in float; and the least squared distance that reads as the cap.
  std::vector<float> metres_;
  int capped_from_{0};
  VoxelPages<std::uint8_t> obstacle_;  // obstacle status the field was last computed for
  // The boxes of flipped voxels not yet recomputed, each an update's (or several overlapping
  // ones'): updates far apart (a team's UAVs across a hall) are recomputed apart, not as the box
  // round all of them. The field is the same either way: a voxel between them is within
  // max_distance of no flip.
  struct DirtyBox {
    Index3 lo, hi;
  };
  std::vector<DirtyBox> dirty_;
  // Voxels ComputeBox would transform for `b` (grown by the margin twice, clipped to the grid).
  std::int64_t WorkOf(const DirtyBox& b) const;
  // Scratch buffers reused between updates.
  std::vector<float> work_;
  std::vector<EsdfScratch> scratch_;  // one per thread
  std::shared_ptr<ThreadPool> pool_;  // copies of a field share it: one transform at a time
};

}  // namespace eaae
