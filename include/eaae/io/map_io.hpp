#pragma once
// OctoMap binary (.bt) files from either map backend.
#include <octomap/OcTree.h>
#include <memory>
#include <string>

#include "eaae/mapping/occupancy_map.hpp"

namespace eaae::io {

/// Builds an OcTree holding the map's known voxels with their log-odds.
std::unique_ptr<octomap::OcTree> ToOcTree(const OccupancyMap& map);
/// Writes the map as a .bt file (OctoMap's binary: each known voxel occupied or free, pruned)
/// atomically (temporary file, then rename), building the tree pruned as it grows. Throws
/// std::runtime_error when the file cannot be written.
void WriteBt(const OccupancyMap& map, const std::string& path);
/// Reads a .bt file with liboctomap; InputError when it is not one.
std::unique_ptr<octomap::OcTree> ReadBt(const std::string& path);

}  // namespace eaae::io
