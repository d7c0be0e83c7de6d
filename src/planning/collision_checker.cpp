#include "eaae/planning/collision_checker.hpp"

#include <algorithm>
#include <cmath>

namespace eaae {

MapCollisionChecker::MapCollisionChecker(const OccupancyMap& map, const Esdf& esdf, double radius_m,
                                         double margin_m, ClearanceSource source,
                                         std::optional<double> known_growth_m,
                                         bool ray_confirmed_only)
    : map_(map),
      esdf_(esdf),
      radius_(radius_m),
      clearance_(radius_m + margin_m),
      known_radius_(radius_m + known_growth_m.value_or(0.5 * margin_m)),
      source_(source),
      ray_confirmed_only_(ray_confirmed_only) {
  if (source_ != ClearanceSource::kMap) return;
  // The ESDF writes min(cap, sqrt(sq) * res) in float for the least squared voxel distance sq
  // to an obstacle; that is monotone in sq, so the value is under the clearance exactly when an
  // obstacle lies within the largest sq whose value is.
  const auto res = static_cast<float>(map_.geometry().resolution_m());
  const auto cap = static_cast<float>(esdf_.params().max_distance_m);
  if (!(static_cast<double>(cap) >= clearance_)) {
    never_clear_ = true;
    return;
  }
  auto under = [&](int sq) {
    const float v = std::min(cap, std::sqrt(static_cast<float>(sq)) * res);
    return static_cast<double>(v) < clearance_;
  };
  int sq_max = 0;
  while (under(sq_max + 1)) ++sq_max;
  near_reach_ = static_cast<int>(std::floor(std::sqrt(static_cast<double>(sq_max))));
  while ((near_reach_ + 1) * (near_reach_ + 1) <= sq_max) ++near_reach_;
  const int r = near_reach_;
  for (int z = -r; z <= r; ++z) {
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) {
        if (x * x + y * y + z * z <= sq_max) near_offsets_.emplace_back(x, y, z);
      }
    }
  }
  std::stable_sort(
      near_offsets_.begin(), near_offsets_.end(),
      [](const Index3& a, const Index3& b) { return a.squaredNorm() < b.squaredNorm(); });
  const Index3& dims = map_.geometry().dims();
  for (const Index3& o : near_offsets_) {
    near_steps_.push_back(o.x() + static_cast<std::int64_t>(dims.x()) *
                                      (o.y() + static_cast<std::int64_t>(dims.y()) * o.z()));
  }
}

bool MapCollisionChecker::ClearOfObstacles(const Vec3& p) const {
  if (source_ == ClearanceSource::kEsdf) return esdf_.DistanceAt(p) >= clearance_;
  if (never_clear_) return false;
  const GridGeometry& g = map_.geometry();
  const Index3 c = g.CoordOf(p);
  if (!g.InGrid(c)) return false;  // the ESDF reads 0 outside the grid
  auto obstacle = [&](std::int64_t i) { return esdf_.IsObstacle(map_.State(i)); };
  const std::int64_t i0 = g.Linear(c);
  const bool inside =
      (c.array() - near_reach_ >= 0).all() && (c.array() + near_reach_ < g.dims().array()).all();
  if (inside) {
    for (std::int64_t step : near_steps_) {
      if (obstacle(i0 + step)) return false;
    }
    return true;
  }
  // Near the grid's faces: the field holds only obstacles inside the grid.
  for (const Index3& o : near_offsets_) {
    const Index3 q = c + o;
    if (g.InGrid(q) && obstacle(g.Linear(q))) return false;
  }
  return true;
}

bool MapCollisionChecker::InsideBounds(const Vec3& p) const {
  const Aabb& b = map_.geometry().bounds();
  // The bounds may be walls the map cannot hold (an enclosure lies just outside them).
  for (int i = 0; i < 3; ++i) {
    if (p[i] < b.min_W[i] + clearance_ || p[i] > b.max_W[i] - clearance_) return false;
  }
  return true;
}

namespace {

// Grid coordinates along each axis of a point's coordinate, and of it plus and minus an offset,
// as CoordOf gives them for the point moved along that axis.
struct AxisKeys {
  Index3 at, plus, minus;
  AxisKeys(const GridGeometry& g, const Vec3& p, double offset_m) {
    for (int a = 0; a < 3; ++a) {
      at[a] = g.AxisKey(p[a], a);
      plus[a] = g.AxisKey(p[a] + offset_m, a);
      minus[a] = g.AxisKey(p[a] - offset_m, a);
    }
  }
};

// The voxel at grid coordinate c, unknown outside the grid.
[[gnu::always_inline]] inline VoxelState StateOf(const GridGeometry& g, const Index3& c,
                                                 OccupancyMap::StateCursor* at) {
  return g.InGrid(c) ? (*at)(g.Linear(c)) : VoxelState::kUnknown;
}

// The six probes of a point along the axes: plus then minus x (the point's row), y, z.
template <typename Visit>
bool AllAxisProbes(const AxisKeys& k, Visit&& visit) {
  const Index3& c = k.at;
  return visit(Index3(k.plus.x(), c.y(), c.z())) && visit(Index3(k.minus.x(), c.y(), c.z())) &&
         visit(Index3(c.x(), k.plus.y(), c.z())) && visit(Index3(c.x(), k.minus.y(), c.z())) &&
         visit(Index3(c.x(), c.y(), k.plus.z())) && visit(Index3(c.x(), c.y(), k.minus.z()));
}

}  // namespace

bool MapCollisionChecker::KnownFreeAround(const Vec3& p, OccupancyMap::StateCursor* at) const {
  // The centre, then 14 points on the known-free sphere: the axes and the diagonals, these
  // taken row by row (the two x of a row share a page).
  const GridGeometry& g = map_.geometry();
  const AxisKeys axes(g, p, known_radius_);
  const auto free = [&](const Index3& c) { return StateOf(g, c, at) == VoxelState::kFree; };
  if (!free(axes.at) || !AllAxisProbes(axes, free)) return false;
  const AxisKeys diag(g, p, known_radius_ / std::sqrt(3.0));
  for (int y : {diag.plus.y(), diag.minus.y()}) {
    for (int z : {diag.plus.z(), diag.minus.z()}) {
      if (!free(Index3(diag.plus.x(), y, z)) || !free(Index3(diag.minus.x(), y, z))) return false;
    }
  }
  return true;
}

double MapCollisionChecker::UnknownShare(const Vec3& p, OccupancyMap::StateCursor* at) const {
  const GridGeometry& g = map_.geometry();
  int unknown = 0;
  AllAxisProbes(AxisKeys(g, p, 2.0 * radius_), [&](const Index3& c) {
    unknown += StateOf(g, c, at) == VoxelState::kUnknown ? 1 : 0;
    return true;
  });
  return static_cast<double>(unknown) / 6;
}

bool MapCollisionChecker::IsLikelyFree(const Vec3& p) const {
  OccupancyMap::StateCursor at(map_);
  return InsideBounds(p) && ClearOfObstacles(p) && KnownFreeAround(p, &at);
}

bool MapCollisionChecker::IsFree(const Vec3& p) const {
  if (!IsLikelyFree(p)) return false;
  // Every voxel the known-free sphere touches: the probes alone pass between the voxels of a
  // thin unseen obstacle (a goal 0.23 m from an unseen tree of radius 0.23 m passed them).
  const GridGeometry& g = map_.geometry();
  const double res = g.resolution_m();
  const double r2 = known_radius_ * known_radius_;
  const Index3 lo = g.CoordOf(p - Vec3::Constant(known_radius_));
  const Index3 hi = g.CoordOf(p + Vec3::Constant(known_radius_));
  const Vec3 origin = g.key_lo().cast<double>() * res;  // corner of coordinate (0, 0, 0)
  // Distance along one axis from p to the slab of a voxel (0 inside it).
  auto gap = [&](int axis, int c) {
    const double lo = origin[axis] + c * res;
    return std::max({0.0, lo - p[axis], p[axis] - (lo + res)});
  };
  for (int z = lo.z(); z <= hi.z(); ++z) {
    const double gz = gap(2, z);
    for (int y = lo.y(); y <= hi.y(); ++y) {
      const double gy = gap(1, y);
      // No voxel of the row can be nearer than its y and z gaps (sums of squares only grow).
      if (gy * gy + gz * gz > r2) continue;
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const double gx = gap(0, x);
        // Summed as the norm of the offset vector sums it, x first.
        if ((gx * gx + gy * gy) + gz * gz > r2) continue;
        const Index3 c(x, y, z);
        if (!g.InGrid(c)) return false;
        if (!KnownFree(g.Linear(c))) return false;
      }
    }
  }
  return true;
}

void MapCollisionChecker::NotKnownFreeNear(const Vec3& p, double radius_m,
                                           std::vector<Vec3>* centres) const {
  const GridGeometry& g = map_.geometry();
  const Index3 lo = g.CoordOf(p - Vec3::Constant(radius_m));
  const Index3 hi = g.CoordOf(p + Vec3::Constant(radius_m));
  const double r2 = radius_m * radius_m;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Index3 c(x, y, z);
        const Vec3 centre = g.Center(c);
        if ((centre - p).squaredNorm() > r2) continue;
        if (!g.InGrid(c) || !KnownFree(g.Linear(c))) centres->push_back(centre);
      }
    }
  }
}

double MapCollisionChecker::UnknownShare(const Vec3& p) const {
  OccupancyMap::StateCursor at(map_);
  return UnknownShare(p, &at);
}

SearchSample MapCollisionChecker::Sample(const Vec3& p) const {
  SearchSample s;
  if (!InsideBounds(p)) return s;
  // With the ESDF as the source, the clearance test reads the value Clearance returns.
  const bool from_esdf = source_ == ClearanceSource::kEsdf;
  const double d = from_esdf ? esdf_.DistanceAt(p) : 0.0;
  if (from_esdf ? !(d >= clearance_) : !ClearOfObstacles(p)) return s;
  OccupancyMap::StateCursor at(map_);
  if (!KnownFreeAround(p, &at)) return s;
  s.likely_free = true;
  s.clearance_m = from_esdf ? d : esdf_.DistanceAt(p);
  s.unknown_share = UnknownShare(p, &at);
  return s;
}

}  // namespace eaae
