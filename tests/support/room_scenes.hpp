#pragma once
// The room the mesh and SDF tests build three ways (primitive boxes, meshes, SDF models): its
// boxes, its world-file header, and scans of it to compare.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "eaae/mapping/occupancy_map.hpp"
#include "eaae/world/world.hpp"

namespace eaae::test {

/// Three boxes, one yawed, with faces off the 0.1 m lattice (no ray ends on a voxel boundary).
const std::vector<Box>& RoomBoxes();
/// The world-file lines before the obstacles: a 6 x 4 x 2.5 m enclosed room and its start.
extern const char* const kRoomHeader;
/// The room with RoomBoxes as primitive boxes.
WorldSpec RoomWithPrimitiveBoxes();
/// A fresh, empty directory under the temporary directory.
std::filesystem::path FreshDir(const std::string& name);
/// Writes the text, making the directories on the way.
void WriteText(const std::filesystem::path& path, const std::string& text);
/// The message of the InputError loading the world file gives, empty when it loads.
std::string LoadError(const std::filesystem::path& world_file);
/// An empty map of the world's bounds after one depth frame at each pose and attitude.
std::unique_ptr<OccupancyMap> ScanMap(const World& world, const std::vector<Vec3>& poses,
                                      const std::vector<Quat>& attitudes);
/// Voxels whose state differs between two maps of the same grid, and the voxels known in `a`.
struct MapDifference {
  std::int64_t differ{0};
  std::int64_t known{0};
};
MapDifference CompareMaps(const OccupancyMap& a, const OccupancyMap& b);

}  // namespace eaae::test
