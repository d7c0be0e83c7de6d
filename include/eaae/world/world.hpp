#pragma once
// Ground-truth worlds: the volume to explore and the obstacles in it (boxes, vertical cylinders,
// an enclosure, a voxelised point cloud, triangle meshes). Obstacles may reach past the bounds and
// still count. All queries are const and thread-safe.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eaae/core/types.hpp"
#include "eaae/world/triangle_scene.hpp"

namespace eaae {

/// Box with a yaw about +z around its centre.
struct Box {
  Vec3 center_W{Vec3::Zero()};
  Vec3 size_m{Vec3::Ones()};
  double yaw_rad{0.0};
};

/// Cylinder with a vertical axis; center_W is the middle of the axis.
struct Cylinder {
  Vec3 center_W{Vec3::Zero()};
  double radius_m{0.5};
  double height_m{1.0};
};

/// Where and facing which way a UAV starts (and, with the battery, its home), W frame.
struct StartPose {
  Vec3 p_W{Vec3::Zero()};
  double yaw_rad{0.0};
};

/// Everything that defines a world, as read from a world file or built in.
struct WorldSpec {
  std::string name{"world"};
  Aabb bounds;
  bool enclosed{false};  ///< walls, floor and ceiling on the bounds (outside them)
  Vec3 start_p_W{0.0, 0.0, 1.0};
  double start_yaw_rad{0.0};
  /// A team's starts, UAV 1 first (empty: the team's starts are offsets from the start); a
  /// lone UAV starts at start_p_W.
  std::vector<StartPose> starts;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Vec3> points_W;        ///< each marks its voxel occupied
  double point_resolution_m{0.1};    ///< voxel size of the point cloud
  std::vector<TriangleMesh> meshes;  ///< in the world frame; may reach past the bounds
  double start_clearance_m{0.3};     ///< the start must be this far from any obstacle
  /// Boxes of their own steady wind or of still air, for a plant with wind (first containing
  /// zone wins).
  std::vector<WindZone> wind_zones;
  /// Throws ParameterError naming the offending value (bounds, sizes, start placement).
  void Validate() const;
};

/// Occupied voxels of a point cloud on the global lattice floor(x / resolution).
///
/// Rays are cast through the lattice with empty-space skipping: each cell holds its Chebyshev
/// distance (in cells, capped) to the nearest occupied cell, so a ray in open space leaps out of
/// the cube of cells known to be empty instead of stepping through them one by one (proximity
/// clouds, Cohen and Sheffer, The Visual Computer 1994, with the chessboard metric).
class VoxelSet {
 public:
  VoxelSet() = default;
  VoxelSet(const std::vector<Vec3>& points_W, double resolution_m);
  bool empty() const { return count_ == 0; }
  size_t count() const { return count_; }
  double resolution_m() const { return res_; }
  bool Occupied(const Eigen::Vector3i& key) const;
  Eigen::Vector3i KeyOf(const Vec3& p_W) const;
  const Aabb& box() const { return box_; }
  /// First voxel hit along the ray within max_range_m; distance to its entry face.
  std::optional<double> Raycast(const Vec3& origin_W, const Vec3& dir_W, double max_range_m) const;
  /// The same, +infinity for no hit (cheaper in loops than an optional).
  double FirstHit(const Vec3& origin_W, const Vec3& dir_W, double max_range_m) const;
  /// Distance to the nearest occupied voxel (box distance), capped at max_m.
  double Distance(const Vec3& p_W, double max_m) const;
  /// Chebyshev distance in cells from the cell `key` to the nearest occupied cell: 0 for an
  /// occupied cell, at most kMaxProximity (also for cells off the lattice's box).
  int Proximity(const Eigen::Vector3i& key) const;
  static constexpr int kMaxProximity = 255;

 private:
  size_t Index(const Eigen::Vector3i& k) const {
    return (static_cast<size_t>(k.z()) * dims_.y() + k.y()) * dims_.x() + k.x();
  }
  double res_{0.1};
  Eigen::Vector3i lo_{Eigen::Vector3i::Zero()};
  Eigen::Vector3i dims_{Eigen::Vector3i::Zero()};
  std::vector<std::uint8_t> proximity_;  ///< per cell, x fastest; see Proximity
  size_t count_{0};
  Aabb box_;
};

class World {
 public:
  /// Validates the spec (ParameterError) and prepares the obstacles.
  explicit World(WorldSpec spec);

  const std::string& name() const { return spec_.name; }
  const Aabb& bounds() const { return spec_.bounds; }
  const WorldSpec& spec() const { return spec_; }
  Vec3 start_p_W() const { return spec_.start_p_W; }
  double start_yaw_rad() const { return spec_.start_yaw_rad; }
  const std::vector<StartPose>& starts() const { return spec_.starts; }
  const std::vector<WindZone>& wind_zones() const { return spec_.wind_zones; }
  size_t ObstacleCount() const;
  /// Triangles in all the meshes.
  size_t TriangleCount() const { return triangles_->triangles(); }

  /// Distance along the unit direction to the first obstacle surface, if within max_range_m.
  std::optional<double> Raycast(const Vec3& origin_W, const Vec3& dir_W, double max_range_m) const;
  /// Distance from p to the nearest obstacle surface (0 inside a box, cylinder, enclosure wall or
  /// cloud voxel; a mesh is its surface), capped at max_m.
  double Distance(const Vec3& p_W, double max_m) const;
  /// True when a sphere of the radius at p touches an obstacle.
  bool InCollision(const Vec3& p_W, double radius_m) const {
    return Distance(p_W, radius_m) < radius_m;
  }

  /// A view of the obstacles that can matter within radius of a point: cheaper ray casts for a
  /// whole sensor frame. Valid while the world lives.
  class Local {
   public:
    std::optional<double> Raycast(const Vec3& origin_W, const Vec3& dir_W,
                                  double max_range_m) const;
    /// For a pinhole camera at p_WC with axes R_WC (x along the optical axis, y left, z up) and
    /// the given focal length in pixels: the pixel rectangle each obstacle's box can appear in,
    /// so that RaycastPixel tests a pixel's ray only against obstacles that can cover it.
    void CullToImage(const Vec3& p_WC, const Mat3& R_WC, double focal_px, int width, int height);
    /// Raycast of the ray through the centre of pixel (u, v) of the image given to CullToImage
    /// (the same result, fewer tests), m; +infinity for no hit within max_range_m.
    double RaycastPixel(const Vec3& origin_W, const Vec3& dir_W, double max_range_m, int u,
                        int v) const;

   private:
    friend class World;
    struct PixelRect {
      int u0, u1, v0, v1;  // inclusive; empty when u0 > u1
      bool Contains(int u, int v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
    };
    const World* world_{nullptr};
    bool enclosure_{
        false};  // the ray starts inside an enclosure: its exit from the bounds is a hit
    std::vector<int> boxes_;
    std::vector<int> cylinders_;
    std::vector<PixelRect> box_rects_, cylinder_rects_;  // set by CullToImage
    // Per image row (set by CullToImage): the obstacles whose rectangle spans it, boxes first,
    // each with its column range; row v's run is row_items_[row_begin_[v] .. row_begin_[v+1]).
    struct RowItem {
      int u0, u1;
      int index;  // into world boxes_ when >= 0, else cylinder -1 - index
    };
    std::vector<RowItem> row_items_;
    std::vector<int> row_begin_;
  };
  Local Near(const Vec3& p_W, double radius_m) const;
  /// Only the obstacles that can intersect a view frustum: apex at p, axis the first column of
  /// R_WC, the given full angles, out to range_m.
  Local InFrustum(const Vec3& p_W, const Mat3& R_WC, double hfov_rad, double vfov_rad,
                  double range_m) const;

 private:
  struct OrientedBox {
    Vec3 center_W;
    Vec3 half_m;
    double c, s;  // cos and sin of yaw
    Aabb aabb;
  };
  // Ray tests: distance to the first hit within max, +infinity for none.
  static double RayBox(const OrientedBox& b, const Vec3& o, const Vec3& d, double max);
  static double RayCylinder(const Cylinder& c, const Vec3& o, const Vec3& d, double max);
  static double BoxDistance(const OrientedBox& b, const Vec3& p);
  static double CylinderDistance(const Cylinder& c, const Vec3& p);

  WorldSpec spec_;
  // Inside the bounds the enclosure's nearest hit is where the ray leaves the bounds box: one
  // slab test instead of six box tests per ray.
  double EnclosureHit(const Vec3& o, const Vec3& d, double max) const;
  std::vector<OrientedBox> boxes_;  // user boxes, then the enclosure's six slabs
  size_t user_boxes_{0};
  std::vector<Cylinder> cylinders_;
  std::vector<Aabb> cylinder_aabbs_;
  VoxelSet cloud_;
  std::shared_ptr<const TriangleScene> triangles_;  // shared by copies: it is immutable
};

}  // namespace eaae
