#include "eaae/mapping/frontiers.hpp"

#include "key_set.hpp"

namespace eaae {
namespace {
const Index3 kNeighbours[6] = {Index3(1, 0, 0),  Index3(-1, 0, 0), Index3(0, 1, 0),
                               Index3(0, -1, 0), Index3(0, 0, 1),  Index3(0, 0, -1)};
}

FrontierSet::FrontierSet(const GridGeometry& geometry) : geometry_(geometry) {}

bool FrontierSet::IsFrontier(const OccupancyMap& map, std::int64_t index) {
  if (map.State(index) != VoxelState::kFree) return false;
  const GridGeometry& g = map.geometry();
  const Index3 c = g.Coord(index);
  for (const Index3& d : kNeighbours) {
    const Index3 n = c + d;
    if (g.InGrid(n) && map.State(g.Linear(n)) == VoxelState::kUnknown) return true;
  }
  return false;
}

void FrontierSet::Set(std::int64_t index, bool frontier) {
  const std::int32_t s = slot_.Find(index);
  if (frontier == (s >= 0)) return;
  if (frontier) {
    slot_.Set(index, static_cast<std::int32_t>(voxels_.size()));
    voxels_.push_back(index);
  } else {
    const std::int64_t last = voxels_.back();
    voxels_[static_cast<size_t>(s)] = last;
    slot_.Set(last, s);
    voxels_.pop_back();
    slot_.Erase(index);
  }
}

void FrontierSet::Update(const OccupancyMap& map, std::span<const std::int64_t> changed) {
  // A voxel's frontier status depends only on itself and its 6 neighbours. The map does not
  // change during the update, so a voxel asked again would get the same answer and its Set would
  // change nothing: each is evaluated once, at its first asking (the list's order is kept).
  thread_local KeySet64 asked;
  asked.Reset(7 * changed.size());
  for (std::int64_t i : changed) {
    if (asked.Insert(static_cast<std::uint64_t>(i))) Set(i, IsFrontier(map, i));
    const Index3 c = geometry_.Coord(i);
    for (const Index3& d : kNeighbours) {
      const Index3 n = c + d;
      if (!geometry_.InGrid(n)) continue;
      const std::int64_t j = geometry_.Linear(n);
      if (asked.Insert(static_cast<std::uint64_t>(j))) Set(j, IsFrontier(map, j));
    }
  }
}

void FrontierSet::Recompute(const OccupancyMap& map) {
  slot_.Clear();
  voxels_.clear();
  map.ForEachKnown([&](std::int64_t i, float) {
    if (IsFrontier(map, i)) Set(i, true);
  });
}

}  // namespace eaae
