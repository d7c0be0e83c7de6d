#pragma once
// World files (SPEC YAML), PCD point clouds and the built-in worlds.
#include <optional>
#include <string>
#include <vector>

#include "eaae/world/world.hpp"

namespace eaae::io {

/// Reads a PCD file (v0.7, DATA ascii or binary; fields x y z of type F 4 or 8, other fields
/// skipped; NaN points dropped). InputError naming the file and line on any defect.
std::vector<Vec3> LoadPcd(const std::string& path);
std::vector<Vec3> ParsePcd(const std::string& bytes, const std::string& name);

/// Parses a world file's text; `name` for messages, `base_dir` resolves the files it names
/// (pointcloud.file, meshes[].file, sdf.file).
/// Validates everything (including start placement and the voxel budget) and throws
/// InputError naming the file and line.
WorldSpec ParseWorldYaml(const std::string& text, const std::string& name,
                         const std::string& base_dir, double map_resolution_m, double max_voxels);

struct BuiltinWorld {
  const char* name;
  const char* yaml;
};
const std::vector<BuiltinWorld>& BuiltinWorlds();

/// How a start is found for an SDF world that names none: the lattice point of most clearance
/// (clearances past `enough_m` count as equal) at `height_m` above the bounds' floor, nearest
/// their middle.
struct StartSearch {
  double step_m{0.25};     ///< lattice spacing
  double enough_m{1.5};    ///< clearance past which points count as equal
  double height_m{1.0};    ///< above the bounds' floor (at most half their height)
  double max_points{2e5};  ///< past this many points the spacing grows: the search stays bounded
};

/// A built-in name, a world file (YAML), or a Gazebo SDF world (.world or .sdf: bounds from its
/// collision geometry, planes aside; the start `start` or, without one, the one `search` finds).
/// `start` replaces a YAML world's own. InputError naming the file for any defect, a start too
/// near an obstacle included.
WorldSpec LoadWorldSpec(const std::string& name_or_path, double map_resolution_m = 0.1,
                        double max_voxels = 2e9,
                        const std::optional<StartPose>& start = std::nullopt,
                        const StartSearch& search = {});

}  // namespace eaae::io
