#include "eaae/io/map_io.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "eaae/core/error.hpp"

namespace eaae::io {

namespace {

// An empty tree of the map's resolution and sensor model.
std::unique_ptr<octomap::OcTree> EmptyTree(const OccupancyMap& map) {
  auto tree = std::make_unique<octomap::OcTree>(map.geometry().resolution_m());
  const SensorModel& m = map.model();
  tree->setProbHit(m.prob_hit);
  tree->setProbMiss(m.prob_miss);
  tree->setClampingThresMin(m.clamp_min);
  tree->setClampingThresMax(m.clamp_max);
  tree->setOccupancyThres(m.occupancy_threshold);
  return tree;
}

}  // namespace

std::unique_ptr<octomap::OcTree> ToOcTree(const OccupancyMap& map) {
  const GridGeometry& g = map.geometry();
  auto tree = EmptyTree(map);
  map.ForEachKnown([&](std::int64_t i, float l) {
    const Vec3 c = g.Center(i);
    tree->setNodeValue(octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()),
                                        static_cast<float>(c.z())),
                       l, /*lazy_eval=*/true);
  });
  tree->updateInnerOccupancy();
  return tree;
}

namespace {

// The tree writeBinary stores: each known voxel at its maximum-likelihood value (the clamping
// thresholds), pruned as it grows. writeBinary converts to maximum likelihood and prunes before
// it writes, so the file is the same as from ToOcTree's tree, while equal leaves collapse as they
// come (voxels arrive once each, in grid order) instead of the whole map's leaves living at once.
std::unique_ptr<octomap::OcTree> MaxLikelihoodTree(const OccupancyMap& map) {
  const GridGeometry& g = map.geometry();
  auto tree = EmptyTree(map);
  const float occupied = tree->getClampingThresMaxLog(), free = tree->getClampingThresMinLog();
  constexpr std::int64_t kPruneEvery = std::int64_t{1} << 20;
  std::int64_t since_prune = 0;
  map.ForEachKnown([&](std::int64_t i, float l) {
    const Vec3 c = g.Center(i);
    tree->setNodeValue(octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()),
                                        static_cast<float>(c.z())),
                       map.StateOf(l) == VoxelState::kOccupied ? occupied : free,
                       /*lazy_eval=*/true);
    if (++since_prune == kPruneEvery) {
      tree->prune();
      since_prune = 0;
    }
  });
  return tree;
}

}  // namespace

void WriteBt(const OccupancyMap& map, const std::string& path) {
  const auto tree = MaxLikelihoodTree(map);
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out || !tree->writeBinary(out) || !out.flush()) {
      std::filesystem::remove(tmp);
      throw std::runtime_error(fmt::format("cannot write {}", path));
    }
  }
  std::filesystem::rename(tmp, path);
}

std::unique_ptr<octomap::OcTree> ReadBt(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  if (!tree->readBinary(in)) throw InputError(path, 0, "not an OctoMap binary (.bt) file");
  return tree;
}

}  // namespace eaae::io
