#include "eaae/mapping/change_log.hpp"

#include <algorithm>

namespace eaae {

MapChangeLog::MapChangeLog(const GridGeometry& grid, int block_voxels)
    : grid_(grid), block_(std::max(1, block_voxels)) {
  blocks_ = (grid_.dims().array() + block_ - 1) / block_;
  blocks_ = blocks_.cwiseMax(1);
  stamp_.assign(static_cast<size_t>(blocks_.cast<std::int64_t>().prod()), 0);
}

Index3 MapChangeLog::BlockOf(const Index3& voxel) const {
  const Index3 last = grid_.dims() - Index3::Ones();
  return voxel.cwiseMax(Index3::Zero()).cwiseMin(last) / block_;
}

void MapChangeLog::Note(const ScanUpdate& u) {
  if (!u.Touched()) return;
  ++now_;
  const Index3 lo = BlockOf(u.touched_min), hi = BlockOf(u.touched_max);
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        stamp_[static_cast<size_t>(x + static_cast<std::int64_t>(blocks_.x()) *
                                           (y + static_cast<std::int64_t>(blocks_.y()) * z))] =
            now_;
      }
    }
  }
}

void MapChangeLog::NoteEverywhere() {
  ++now_;
  std::fill(stamp_.begin(), stamp_.end(), now_);
}

bool MapChangeLog::ChangedSince(const Vec3& lo_W, const Vec3& hi_W, std::uint32_t stamp) const {
  const Index3 lo = BlockOf(grid_.CoordOf(lo_W)), hi = BlockOf(grid_.CoordOf(hi_W));
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        if (stamp_[static_cast<size_t>(x + static_cast<std::int64_t>(blocks_.x()) *
                                               (y + static_cast<std::int64_t>(blocks_.y()) * z))] >
            stamp) {
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace eaae
