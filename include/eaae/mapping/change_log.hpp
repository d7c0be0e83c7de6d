#pragma once
// Where a map changed, and when: a stamp on each coarse block of the grid, raised by every
// update's touched box. Caches of what is computed from the map near a place (a cluster's
// viewpoints) ask whether anything in a box changed after they were made.
#include <cstdint>
#include <vector>

#include "eaae/mapping/grid.hpp"
#include "eaae/mapping/occupancy_map.hpp"

namespace eaae {

class MapChangeLog {
 public:
  /// Blocks of block_voxels^3 voxels of the grid (at least 1).
  explicit MapChangeLog(const GridGeometry& grid, int block_voxels = 8);
  /// One update (a frame, a marked or cleared ball): every block its touched box meets changed.
  void Note(const ScanUpdate& update);
  /// Every block changed (a map changed by other means).
  void NoteEverywhere();
  /// The stamp of the latest update: what a cache made now records.
  std::uint32_t now() const { return now_; }
  /// Whether a voxel inside the world box [lo_W, hi_W] may have changed after `stamp`.
  bool ChangedSince(const Vec3& lo_W, const Vec3& hi_W, std::uint32_t stamp) const;

 private:
  Index3 BlockOf(const Index3& voxel) const;
  GridGeometry grid_;
  int block_;
  Index3 blocks_;
  std::vector<std::uint32_t> stamp_;  // per block: the update that last touched it
  std::uint32_t now_{0};
};

}  // namespace eaae
