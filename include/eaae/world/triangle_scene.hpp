#pragma once
// Triangle meshes in the world frame and exact ray and distance queries against them, on an
// Intel Embree BVH. All queries are const and thread-safe.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "eaae/core/types.hpp"

namespace eaae {

/// One mesh, already in the world frame (scaled and posed by whoever read it).
struct TriangleMesh {
  std::string source;                      ///< where it came from, for messages (file[, element])
  std::vector<Vec3> vertices_W;            ///< m
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices_W
  /// The box around every vertex (empty box for no vertex).
  Aabb Bounds() const;
};

/// The most triangles a world may hold in all its meshes: past it the BVH alone would take
/// gigabytes.
inline constexpr std::size_t kMaxWorldTriangles = 20'000'000;

/// The meshes of a world as one scene. Ranges are to the first surface along a ray; distances
/// are to the nearest surface point, so a point inside a closed mesh is as far from it as from
/// its nearest face (a flown path reaches the interior only through a face).
class TriangleScene {
 public:
  /// Throws ParameterError naming the mesh (its `source`) for a non-finite vertex, an index out
  /// of range, or more than kMaxWorldTriangles triangles in all. Degenerate triangles are kept
  /// (they are never hit).
  explicit TriangleScene(const std::vector<TriangleMesh>& meshes);
  ~TriangleScene();
  TriangleScene(const TriangleScene&) = delete;
  TriangleScene& operator=(const TriangleScene&) = delete;

  std::size_t triangles() const { return triangles_; }
  bool empty() const { return triangles_ == 0; }
  const Aabb& box() const { return box_; }
  /// Distance along the unit direction to the first triangle within max_range_m, m; +infinity
  /// for none.
  double FirstHit(const Vec3& origin_W, const Vec3& dir_W, double max_range_m) const;
  /// Distance to the nearest triangle point, capped at max_m.
  double Distance(const Vec3& p_W, double max_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t triangles_{0};
  Aabb box_;
};

}  // namespace eaae
