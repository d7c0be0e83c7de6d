#pragma once
// The voxel lattice every map uses: voxel keys floor(x / resolution), the same as OctoMap's, so
// both backends and the ground-truth point cloud index the same cells. A grid covers the voxels
// whose centres lie inside the bounds.
#include <cstdint>
#include <optional>

#include "eaae/core/types.hpp"

namespace eaae {

using Index3 = Eigen::Vector3i;

class GridGeometry {
 public:
  GridGeometry() = default;
  /// Throws ParameterError when the bounds hold more than max_voxels voxels.
  GridGeometry(const Aabb& bounds, double resolution_m, double max_voxels = 2e9);

  double resolution_m() const { return res_; }
  const Aabb& bounds() const { return bounds_; }
  const Index3& dims() const { return dims_; }
  const Index3& key_lo() const { return key_lo_; }
  std::int64_t size() const { return size_; }

  /// Global lattice key of a point.
  Index3 KeyOf(const Vec3& p_W) const {
    const Vec3 x = p_W * inv_res_;
    return Index3(FloorToInt(x.x()), FloorToInt(x.y()), FloorToInt(x.z()));
  }
  /// Grid coordinate along one axis (0 x, 1 y, 2 z) of a point whose coordinate on that axis is
  /// x_m: the axis's entry of CoordOf.
  int AxisKey(double x_m, int axis) const { return FloorToInt(x_m * inv_res_) - key_lo_[axis]; }
  /// Grid coordinate (0-based) of a point; may lie outside the grid.
  Index3 CoordOf(const Vec3& p_W) const { return KeyOf(p_W) - key_lo_; }
  bool InGrid(const Index3& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims_.x() && c.y() < dims_.y() &&
           c.z() < dims_.z();
  }
  std::int64_t Linear(const Index3& c) const {
    return (static_cast<std::int64_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }
  Index3 Coord(std::int64_t i) const {
    const std::int64_t x = i % dims_.x(), yz = i / dims_.x();
    return Index3(static_cast<int>(x), static_cast<int>(yz % dims_.y()),
                  static_cast<int>(yz / dims_.y()));
  }
  /// Linear index of the voxel holding p, if it is in the grid.
  std::optional<std::int64_t> IndexOf(const Vec3& p_W) const {
    const Index3 c = CoordOf(p_W);
    if (!InGrid(c)) return std::nullopt;
    return Linear(c);
  }
  Vec3 Center(const Index3& c) const { return ((c + key_lo_).cast<double>().array() + 0.5) * res_; }
  Vec3 Center(std::int64_t i) const { return Center(Coord(i)); }

 private:
  double res_{0.1};
  double inv_res_{10.0};
  Aabb bounds_;
  Index3 key_lo_{Index3::Zero()};
  Index3 dims_{Index3::Zero()};
  std::int64_t size_{0};
};

}  // namespace eaae
