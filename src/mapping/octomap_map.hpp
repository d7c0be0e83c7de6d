#pragma once
// liboctomap backend: an octomap::OcTree with the same sensor model, updated with OctoMap's own
// ray keys and node updates, restricted to the voxels inside the bounds.
#include <octomap/OcTree.h>

#include "eaae/mapping/occupancy_map.hpp"

namespace eaae {

class OctomapMap final : public OccupancyMap {
 public:
  OctomapMap(const GridGeometry& geometry, const SensorModel& model);
  std::string backend_name() const override { return "octomap"; }
  std::unique_ptr<OccupancyMap> Clone() const override {
    return std::unique_ptr<OctomapMap>(new OctomapMap(*this));
  }
  float LogOdds(std::int64_t index) const override;
  void Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                 std::span<const Vec3> free_ends_W, ScanUpdate* update) override;
  void ForEachKnown(const std::function<void(std::int64_t, float)>& f) const override;
  void SetLogOdds(std::int64_t index, float log_odds) override;
  void LastFrameUpdate(VoxelUpdate* out) const override { *out = last_; }
  std::int64_t MemoryBytes() const override {
    return static_cast<std::int64_t>(tree_.memoryUsage());
  }
  const octomap::OcTree& tree() const { return tree_; }

 private:
  OctomapMap(const OctomapMap&) = default;
  octomap::OcTreeKey KeyOfIndex(std::int64_t index) const;
  bool IndexOfKey(const octomap::OcTreeKey& key, std::int64_t* index) const;
  octomap::OcTree tree_;
  octomap::KeyRay ray_;
  VoxelUpdate last_;
};

}  // namespace eaae
