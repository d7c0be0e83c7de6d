#pragma once
// Frontier voxels: free, with at least one unknown 6-neighbour inside the grid (a neighbour
// outside the bounds never counts as unknown). Maintained incrementally from ScanUpdate.
#include <span>
#include <vector>

#include "eaae/mapping/occupancy_map.hpp"
#include "eaae/mapping/voxel_slots.hpp"

namespace eaae {

class FrontierSet {
 public:
  explicit FrontierSet(const GridGeometry& geometry);
  /// Re-evaluates the changed voxels and their neighbours.
  void Update(const OccupancyMap& map, std::span<const std::int64_t> changed);
  /// Full recomputation over the grid.
  void Recompute(const OccupancyMap& map);
  bool Contains(std::int64_t index) const { return slot_.Find(index) >= 0; }
  size_t size() const { return voxels_.size(); }
  std::int64_t MemoryBytes() const {
    return slot_.bytes() + static_cast<std::int64_t>(voxels_.capacity() * sizeof(std::int64_t));
  }
  /// Frontier voxel indices, in no particular order.
  const std::vector<std::int64_t>& voxels() const { return voxels_; }
  /// True when the voxel is a frontier voxel of `map` (the definition, evaluated afresh).
  static bool IsFrontier(const OccupancyMap& map, std::int64_t index);

 private:
  void Set(std::int64_t index, bool frontier);
  GridGeometry geometry_;
  VoxelSlots slot_;  // each frontier voxel's position in voxels_
  std::vector<std::int64_t> voxels_;
};

}  // namespace eaae
