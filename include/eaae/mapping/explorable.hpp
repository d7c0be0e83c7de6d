#pragma once
// What is left to explore, by the space the UAV could still fly into rather than by the frontier
// count. An unknown voxel is a place for the body when the sphere of the collision radius round
// its centre lies inside the bounds and holds no occupied voxel centre (unknown-or-free space).
// The unknown regions a frontier borders are the places connected (26-neighbours) to a place
// beside a frontier voxel where the body fits too (the way in); a region is explorable when the
// unknown voxels the body overlaps at its places add up to at least the body's own volume (a
// lone unseen voxel in free space is a place, but nothing to explore).
//
// Slivers of unknown space against walls, pillars and the floor, which the body cannot enter and
// no viewpoint sees, fail the test; so does the inside of an obstacle seen through a hole in its
// mapped surface (a face on a voxel boundary leaves such holes): its frontier voxels lie in the
// hole, where the body does not fit, or, when the inside is wider than the body, it is a pocket
// (a bounded unknown space that known voxels enclose, with no way in for the body through
// known free space). A room behind a gap too narrow to fly, whose frontier
// was seen through the gap, passes it (what is left there is unreachable, not explored).
#include <cstdint>
#include <span>
#include <vector>

#include "eaae/mapping/esdf.hpp"
#include "eaae/mapping/occupancy_map.hpp"

namespace eaae {

/// One unknown region beside the frontier.
struct UnknownRegion {
  std::int64_t places{0};                         ///< voxels the body's centre could take
  double volume_m3{0.0};                          ///< unknown volume the body overlaps at them
  Vec3 min_W{Vec3::Zero()}, max_W{Vec3::Zero()};  ///< box round its places' centres
};

/// What space counts as explorable.
struct ExplorableParams {
  double body_radius_m{0.25};  ///< the body's sphere: its volume is the least region's
  /// The body's centre keeps this from occupied voxel centres: at least the body's radius; the
  /// planners' radius plus margin, so that only space they would fly into counts.
  double clearance_m{0.25};
};

/// The offsets of the voxels whose centres lie within `radius_m` of a voxel's centre, on a grid
/// of `resolution_m`.
std::vector<Index3> BallOffsets(double resolution_m, double radius_m);

/// The voxels within a body's radius of a voxel the map has ever held occupied, kept as the map
/// learns, so that ExplorableSpace asks one voxel instead of the body's ball. Rays that graze a
/// surface can clear its voxels again, which would open a way into the obstacle behind it.
class OccupiedReach {
 public:
  OccupiedReach() = default;
  /// Throws ParameterError unless radius_m > 0.
  OccupiedReach(const GridGeometry& geometry, double radius_m);
  /// Voxel `index` is (or was) occupied: every voxel within the radius of it is reached, for good.
  void Add(std::int64_t index);
  /// Some voxel once occupied lies within the radius of voxel `index`.
  bool Reached(std::int64_t index) const { return reached_.Get(index) != 0; }
  double radius_m() const { return radius_m_; }
  std::int64_t size() const { return reached_.size(); }
  std::int64_t bytes() const { return reached_.bytes(); }

 private:
  GridGeometry geometry_;
  double radius_m_{0.0};
  std::vector<Index3> ball_;
  VoxelPages<std::uint8_t> reached_;
};

/// The scratch memory of ExplorableSpace's floods: a byte a voxel in pages, and lists of the
/// voxels marked; each flood leaves it clean. Kept by a caller and lent to each space over the
/// same grid, its pages are not faulted in afresh for each space. One space at a time.
struct ExplorableScratch {
  VoxelPages<std::uint8_t> mark;
  std::vector<std::int64_t> reached, covered;
};

/// Not for concurrent calls: the queries share scratch memory.
class ExplorableSpace {
 public:
  /// `esdf` must measure the distance to occupied voxels only (unknown not counted) and be
  /// current; both must outlive this. Throws ParameterError on parameters out of range.
  ExplorableSpace(const OccupancyMap& map, const Esdf& esdf, const ExplorableParams& params);
  /// Also keeps the body clear of every voxel the map once held occupied (`once_occupied`, of
  /// the body's radius over the map's grid; it must outlive this).
  ExplorableSpace(const OccupancyMap& map, const Esdf& esdf, const ExplorableParams& params,
                  const OccupiedReach* once_occupied);

  /// The body fits round the voxel's centre: inside the bounds by its radius, no occupied voxel
  /// centre within the clearance, and none once occupied within its radius.
  bool BodyFits(std::int64_t index) const;
  /// The voxel is unknown and the body fits round its centre.
  bool IsPlace(std::int64_t index) const;
  /// The unknown regions beside `frontier`, explorable or not, pockets (an obstacle's inside,
  /// kMaxPocket_m3) left out. A region's volume is counted to at least `volume_cap_m3` (the
  /// search of a region stops there, or at kMaxPocket_m3 if larger: an unexplored world's first
  /// region is all its unknown space).
  std::vector<UnknownRegion> Regions(std::span<const std::int64_t> frontier,
                                     double volume_cap_m3) const;
  /// The same, stopping once the explorable regions found add up to `total_cap_m3`.
  std::vector<UnknownRegion> Regions(std::span<const std::int64_t> frontier, double volume_cap_m3,
                                     double total_cap_m3) const;
  /// Some region beside `frontier` is explorable (stops at the first). Pockets are not told
  /// apart here (that needs each region flooded whole): a cheap test for every cluster.
  bool AnyExplorable(std::span<const std::int64_t> frontier) const;
  /// The volume of the explorable regions beside `frontier`, m^3, counted until it reaches
  /// `cap_m3` (then at least cap_m3 is returned).
  double ExplorableVolumeM3(std::span<const std::int64_t> frontier, double cap_m3) const;
  /// The volume of the explorable regions beside `frontier`, m^3. Costs a pass over their
  /// places (all of an unexplored world's unknown space).
  double UnexploredVolumeM3(std::span<const std::int64_t> frontier) const;
  /// Floods in `scratch` (which must outlive this), not in memory of the space's own.
  void LendScratch(ExplorableScratch* scratch) { lent_ = scratch; }
  /// The least volume of an explorable region: the body's, m^3.
  double min_volume_m3() const { return min_volume_m3_; }

  /// Unknown pockets up to this volume, m^3, may be the inside of an obstacle whose mapped
  /// surface has holes (faces on voxel boundaries, rays grazing them): a 4 m pillar of 0.4 m
  /// radius holds 2 m^3, a crate of 2 x 1.2 x 1.5 m 3.6 m^3. Larger unknown space is never one.
  static constexpr double kMaxPocket_m3 = 20.0;
  /// A region is an obstacle's inside when at least this share of the faces round its unknown
  /// voxels are voxels the map knows (the rest: the bounds, as the floor under a crate, and
  /// unknown voxels the body does not reach), and no way in for the body joins it to the known
  /// free space outside. An unseen room behind a slot is bounded by its unseen walls and the
  /// bounds, not by known voxels.
  static constexpr double kMinKnownShare = 0.5;

 private:
  const OccupancyMap& map_;
  const Esdf& esdf_;
  double radius_m_;
  double clearance_m_;
  double min_volume_m3_;
  // The grid coordinates a place's centre may take: radius_m from the bounds (they are walls).
  Index3 margin_lo_{Index3::Zero()}, margin_hi_{Index3::Zero()};
  std::vector<Index3> ball_;  ///< offsets of the voxels the body overlaps round a place
  /// By neighbour (Neighbours26's order), the ball's offsets outside the ball round that
  /// neighbour, in the ball's order: what a place reached from it can newly cover.
  std::vector<std::vector<Index3>> shells_;
  const OccupiedReach* once_occupied_{nullptr};
  // Scratch of Regions, a byte a voxel in pages, cleared after each call (so one caller at a
  // time): through the lists of the voxels marked while they are short, else page by page.
  // covered: the unknown voxels of the region flooded.
  mutable ExplorableScratch own_;
  ExplorableScratch* lent_{nullptr};
  ExplorableScratch& scratch() const { return lent_ != nullptr ? *lent_ : own_; }
  mutable bool reached_listed_{true}, covered_listed_{true};  ///< the lists hold every voxel
  /// Longest a list of marked voxels grows: past it marks are cleared by a pass over the pages.
  static constexpr size_t kMaxListed = size_t{1} << 18;
  // BodyFits and IsPlace of the voxel at grid coordinate c (index's).
  bool BodyFits(std::int64_t index, const Index3& c) const;
  bool IsPlace(std::int64_t index, const Index3& c) const;
  // Regions, with pockets left out when `pockets` (each region of at most kMaxPocket_m3 is
  // then flooded whole).
  std::vector<UnknownRegion> Search(std::span<const std::int64_t> frontier, double volume_cap_m3,
                                    double total_cap_m3, bool pockets) const;
  // The region just flooded is the inside of an obstacle: known voxels round it, no way in.
  bool IsPocket(const Index3& lo, const Index3& hi) const;
  // Calls f(index) for each voxel of the region just flooded (marked kCovered).
  template <typename F>
  void ForEachCovered(F&& f) const;
};

}  // namespace eaae
