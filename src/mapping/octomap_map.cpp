#include "octomap_map.hpp"

#include <fmt/format.h>
#include <cmath>
#include <limits>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {
constexpr int kTreeMaxVal = 32768;  // OctoMap's key offset (16-bit keys)
}

OctomapMap::OctomapMap(const GridGeometry& geometry, const SensorModel& model)
    : OccupancyMap(geometry, model), tree_(geometry.resolution_m()) {
  const Index3 hi = geometry.key_lo() + geometry.dims();
  if (geometry.key_lo().minCoeff() <= -kTreeMaxVal || hi.maxCoeff() >= kTreeMaxVal) {
    throw ParameterError(fmt::format("world bounds exceed OctoMap's key range at {} m voxels",
                                     geometry.resolution_m()));
  }
  tree_.setProbHit(model.prob_hit);
  tree_.setProbMiss(model.prob_miss);
  tree_.setClampingThresMin(model.clamp_min);
  tree_.setClampingThresMax(model.clamp_max);
  tree_.setOccupancyThres(model.occupancy_threshold);
}

octomap::OcTreeKey OctomapMap::KeyOfIndex(std::int64_t index) const {
  const Index3 k = geometry_.Coord(index) + geometry_.key_lo();
  return octomap::OcTreeKey(static_cast<octomap::key_type>(k.x() + kTreeMaxVal),
                            static_cast<octomap::key_type>(k.y() + kTreeMaxVal),
                            static_cast<octomap::key_type>(k.z() + kTreeMaxVal));
}

bool OctomapMap::IndexOfKey(const octomap::OcTreeKey& key, std::int64_t* index) const {
  const Index3 c =
      Index3(key[0] - kTreeMaxVal, key[1] - kTreeMaxVal, key[2] - kTreeMaxVal) - geometry_.key_lo();
  if (!geometry_.InGrid(c)) return false;
  *index = geometry_.Linear(c);
  return true;
}

float OctomapMap::LogOdds(std::int64_t index) const {
  const octomap::OcTreeNode* n = tree_.search(KeyOfIndex(index));
  return n == nullptr ? std::numeric_limits<float>::quiet_NaN() : n->getLogOdds();
}

void OctomapMap::SetLogOdds(std::int64_t index, float log_odds) {
  if (log_odds != log_odds) {
    tree_.deleteNode(KeyOfIndex(index));
  } else {
    tree_.setNodeValue(KeyOfIndex(index), log_odds);
  }
}

void OctomapMap::Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                           std::span<const Vec3> free_ends_W, ScanUpdate* update) {
  // OctoMap's insertPointCloud (discretised), with the max-range rays kept free-only and keys
  // kept in bounds.
  Discretize(hits_W, free_ends_W);
  octomap::KeySet free_cells, occupied_cells;
  const octomap::point3d origin(static_cast<float>(origin_W.x()), static_cast<float>(origin_W.y()),
                                static_cast<float>(origin_W.z()));
  std::int64_t index = 0;
  auto add_ray = [&](const Vec3& end_W) {
    const octomap::point3d end(static_cast<float>(end_W.x()), static_cast<float>(end_W.y()),
                               static_cast<float>(end_W.z()));
    if (!tree_.computeRayKeys(origin, end, ray_)) return;
    for (const auto& k : ray_) {
      if (IndexOfKey(k, &index)) free_cells.insert(k);
    }
  };
  for (const Vec3& p : hit_centers_) {
    octomap::OcTreeKey k;
    const octomap::point3d end(static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z()));
    if (tree_.coordToKeyChecked(end, k) && IndexOfKey(k, &index)) occupied_cells.insert(k);
    add_ray(p);
  }
  for (const Vec3& p : free_centers_) add_ray(p);
  for (const auto& k : occupied_cells) free_cells.erase(k);

  if (update != nullptr) {
    update->touched_min = geometry_.dims();
    update->touched_max = Index3::Constant(-1);
  }
  auto apply = [&](const octomap::OcTreeKey& k, bool hit) {
    IndexOfKey(k, &index);
    const VoxelState before = State(index);
    tree_.updateNode(k, hit);
    if (update == nullptr) return;
    ++update->updated_voxels;
    if (State(index) != before) update->changed.push_back(index);
    if (before == VoxelState::kUnknown) ++update->newly_known;
    const Index3 c = geometry_.Coord(index);
    update->touched_min = update->touched_min.cwiseMin(c);
    update->touched_max = update->touched_max.cwiseMax(c);
  };
  last_.hit.clear();
  last_.miss.clear();
  for (const auto& k : free_cells) {
    apply(k, false);
    last_.miss.push_back(index);
  }
  for (const auto& k : occupied_cells) {
    apply(k, true);
    last_.hit.push_back(index);
  }
}

void OctomapMap::ForEachKnown(const std::function<void(std::int64_t, float)>& f) const {
  const double res = geometry_.resolution_m();
  for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
    const float l = it->getLogOdds();
    const double size = it.getSize();
    if (size <= res * 1.5) {
      std::int64_t index = 0;
      if (IndexOfKey(it.getKey(), &index)) f(index, l);
      continue;
    }
    // A pruned leaf stands for a cube of voxels with one value.
    const Vec3 c(it.getX(), it.getY(), it.getZ());
    const Vec3 half = Vec3::Constant(0.5 * size - 0.5 * res);
    const Index3 lo = geometry_.CoordOf(c - half), hi = geometry_.CoordOf(c + half);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Index3 v(x, y, z);
          if (geometry_.InGrid(v)) f(geometry_.Linear(v), l);
        }
      }
    }
  }
}

}  // namespace eaae
