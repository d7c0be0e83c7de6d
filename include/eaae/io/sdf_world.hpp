#pragma once
// Gazebo SDF worlds (read with libsdformat): the collision geometry of their static models as
// world obstacles.
#include <string>
#include <vector>

#include "eaae/world/world.hpp"

namespace eaae::io {

/// What an SDF world holds, in the world frame.
struct SdfObstacles {
  std::vector<Box> boxes;           ///< boxes turned about +z only
  std::vector<Cylinder> cylinders;  ///< upright cylinders
  /// Everything else as triangles: boxes and cylinders turned off upright, spheres, capsules,
  /// meshes (each file read once per use), planes (as a square of the plane's size).
  std::vector<TriangleMesh> meshes;
  /// The box around every collision but the planes; empty (min = max) when there is none.
  Aabb bounds;
  int planes{0};
  int skipped_dynamic_models{0};  ///< models that are not static: not obstacles
};

/// Where `model://NAME` is looked for, in order: `models/` beside the world file, then every
/// directory of SDF_PATH, GAZEBO_MODEL_PATH and GZ_SIM_RESOURCE_PATH. The stock models
/// `ground_plane` and `sun` are known without any of them.
std::vector<std::string> ModelSearchPaths(const std::string& world_file);

/// Reads the first <world> of an SDF file: static models (nested ones included) and their
/// links' collisions, poses composed, <include>s resolved. InputError naming the file (and the
/// line, or the model and collision) for a file libsdformat refuses, an include that cannot be
/// resolved (the URI and the paths searched), a loop of includes, a mesh that cannot be read, or
/// a geometry type that is not supported (heightmap, ellipsoid, polyline).
SdfObstacles LoadSdfWorld(const std::string& path);

/// Tessellation of the curved shapes, segments around a full turn.
inline constexpr int kSdfSegments = 48;

}  // namespace eaae::io
