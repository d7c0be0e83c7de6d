#pragma once
// Triangle mesh files and the rigid placement that puts a mesh in the world frame. STL (ascii
// and binary), OBJ and PLY (ascii, binary little and big endian) are read by eaae's own readers;
// COLLADA goes through assimp in a child process bounded in memory and time, so that no file
// can hang the caller or exhaust its memory.
#include <cstdint>
#include <string>
#include <string_view>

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

/// The largest mesh file read (its bytes are held while it is parsed).
inline constexpr std::uint64_t kMaxMeshFileBytes = 2'000'000'000;
/// The most vertices one mesh may hold: three per triangle of the world's most.
inline constexpr std::size_t kMaxMeshVertices = 3 * kMaxWorldTriangles;

/// Bounds on the COLLADA importer (assimp, in a child process): past either it is stopped and
/// the file refused.
struct ImporterLimits {
  double deadline_s{20.0};                 ///< wall time, s
  std::uint64_t memory_bytes{2ull << 30};  ///< address space beyond the caller's, bytes
};

/// Reads every triangle of a mesh file, in the file's own frame and units (COLLADA's <unit> is
/// applied and its up axis turned to +z; node transforms are applied). InputError naming the file
/// (and the line, where one applies) for a file that cannot be read, is malformed or truncated,
/// claims more elements than it can hold, holds no triangle, more than kMaxWorldTriangles
/// triangles or kMaxMeshVertices vertices, or a vertex that is not finite, and for a COLLADA file
/// whose import passes `limits`. Time and memory are bounded by the file's size (and `limits`).
TriangleMesh LoadMesh(const std::string& path, const ImporterLimits& limits = {});

/// The formats eaae reads itself.
enum class MeshFormat { kStl, kObj, kPly };

/// Parses a whole STL, OBJ or PLY file's bytes, as LoadMesh does the file; `file` names it in
/// messages.
TriangleMesh ParseMesh(std::string_view bytes, MeshFormat format, const std::string& file);

/// The mesh moved into the world frame.
TriangleMesh Placed(TriangleMesh mesh, const MeshPlacement& placement);

namespace detail {
/// assimp in this process, unbounded, as LoadMesh read every format before: the importer
/// child's work, and the benchmark's reference.
TriangleMesh ImportWithAssimp(const std::string& path);
}  // namespace detail

}  // namespace eaae::io
