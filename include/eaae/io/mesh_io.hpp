#pragma once
// Triangle mesh files (STL ascii and binary, OBJ, PLY, COLLADA) through assimp, and the rigid
// placement that puts a mesh in the world frame.
#include <string>

#include "eaae/core/types.hpp"
#include "eaae/world/triangle_scene.hpp"

namespace eaae::io {

/// A mesh's frame M in the world frame W: p_W = R_WM (scale .* p_M) + p_WM.
struct MeshPlacement {
  Vec3 scale{Vec3::Ones()};  ///< per axis, > 0
  Mat3 R_WM{Mat3::Identity()};
  Vec3 p_WM{Vec3::Zero()};
};

/// R = Rz(yaw) Ry(pitch) Rx(roll), as SDF and URDF poses give it.
Mat3 RotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad);

/// Reads every triangle of a mesh file, in the file's own frame and units (COLLADA's <unit> is
/// applied and its up axis turned to +z; node transforms are applied). InputError naming the file
/// for a file that cannot be read, is malformed or truncated, holds no triangle, more than
/// kMaxWorldTriangles triangles, or a vertex that is not finite.
TriangleMesh LoadMesh(const std::string& path);

/// The mesh moved into the world frame.
TriangleMesh Placed(TriangleMesh mesh, const MeshPlacement& placement);

}  // namespace eaae::io
