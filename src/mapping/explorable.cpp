#include "eaae/mapping/explorable.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint8_t kReached = 1;  // a place already in a region
constexpr std::uint8_t kCovered = 2;  // an unknown voxel counted in the region being flooded
constexpr std::uint8_t kOnWay = 4;    // a known free voxel on a way into a pocket

const Index3 kFaces[6] = {Index3(1, 0, 0),  Index3(-1, 0, 0), Index3(0, 1, 0),
                          Index3(0, -1, 0), Index3(0, 0, 1),  Index3(0, 0, -1)};

// The 26 neighbours' coordinate offsets.
const std::vector<Index3>& Neighbours26() {
  static const std::vector<Index3> kOffsets = [] {
    std::vector<Index3> out;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
          if (x != 0 || y != 0 || z != 0) out.emplace_back(x, y, z);
    return out;
  }();
  return kOffsets;
}

}  // namespace

ExplorableSpace::ExplorableSpace(const OccupancyMap& map, const Esdf& esdf,
                                 const ExplorableParams& params)
    : map_(map),
      esdf_(esdf),
      radius_m_(params.body_radius_m),
      clearance_m_(params.clearance_m),
      min_volume_m3_(4.0 / 3.0 * M_PI * std::pow(radius_m_, 3)) {
  Require(radius_m_ > 0.0, "body_radius_m", radius_m_, "> 0");
  Require(clearance_m_ >= radius_m_, "clearance_m", clearance_m_, ">= body_radius_m");
  Require(clearance_m_ <= esdf.params().max_distance_m, "clearance_m", clearance_m_,
          "<= esdf.max_distance_m (farther distances are not measured)");
  Require(!esdf.params().unknown_is_occupied, "esdf.unknown_is_occupied", 1.0,
          "false for the explorable-space test (it measures the distance to occupied voxels)");
  const GridGeometry& g = map_.geometry();
  const Aabb& b = g.bounds();
  for (int a = 0; a < 3; ++a) {
    const int n = g.dims()[a];
    int lo = 0, hi = n - 1;
    while (lo < n && g.Center(Index3::Constant(lo))[a] - b.min_W[a] < radius_m_) ++lo;
    while (hi >= 0 && b.max_W[a] - g.Center(Index3::Constant(hi))[a] < radius_m_) --hi;
    margin_lo_[a] = lo;
    margin_hi_[a] = hi;
  }
  ball_ = BallOffsets(g.resolution_m(), radius_m_);
  // shells_[k]: the offsets b of the ball with b + o_k outside it, o_k the k-th neighbour offset.
  for (const Index3& o : Neighbours26()) {
    std::vector<Index3>& shell = shells_.emplace_back();
    for (const Index3& b : ball_) {
      if (std::find(ball_.begin(), ball_.end(), Index3(b + o)) == ball_.end()) shell.push_back(b);
    }
  }
}

ExplorableSpace::ExplorableSpace(const OccupancyMap& map, const Esdf& esdf,
                                 const ExplorableParams& params, const OccupiedReach* once_occupied)
    : ExplorableSpace(map, esdf, params) {
  Require(once_occupied != nullptr && once_occupied->size() == map.geometry().size(),
          "once_occupied.size()",
          once_occupied != nullptr ? static_cast<double>(once_occupied->size()) : 0.0,
          "one value per voxel of the map");
  Require(once_occupied->radius_m() == radius_m_, "once_occupied.radius_m()",
          once_occupied->radius_m(), "the body's radius");
  once_occupied_ = once_occupied;
}

std::vector<Index3> BallOffsets(double resolution_m, double radius_m) {
  std::vector<Index3> ball;
  const int reach = static_cast<int>(std::floor(radius_m / resolution_m));
  for (int z = -reach; z <= reach; ++z)
    for (int y = -reach; y <= reach; ++y)
      for (int x = -reach; x <= reach; ++x)
        if (resolution_m * std::sqrt(static_cast<double>(x * x + y * y + z * z)) <= radius_m)
          ball.emplace_back(x, y, z);
  return ball;
}

OccupiedReach::OccupiedReach(const GridGeometry& geometry, double radius_m)
    : geometry_(geometry), radius_m_(radius_m) {
  Require(radius_m > 0.0, "radius_m", radius_m, "> 0");
  ball_ = BallOffsets(geometry.resolution_m(), radius_m);
  reached_ = VoxelPages<std::uint8_t>(geometry.size(), 0);
}

void OccupiedReach::Add(std::int64_t index) {
  // The ball is symmetric: the voxels whose balls hold `index` are those of its own ball.
  const Index3 c = geometry_.Coord(index);
  for (const Index3& b : ball_) {
    const Index3 v = c + b;
    if (geometry_.InGrid(v)) reached_.Ref(geometry_.Linear(v)) = 1;
  }
}

bool ExplorableSpace::BodyFits(std::int64_t index) const {
  return BodyFits(index, map_.geometry().Coord(index));
}

bool ExplorableSpace::BodyFits(std::int64_t index, const Index3& c) const {
  if (!(c.array() >= margin_lo_.array()).all() || !(c.array() <= margin_hi_.array()).all()) {
    return false;
  }
  if (esdf_.Distance(index) < clearance_m_) return false;
  return once_occupied_ == nullptr || !once_occupied_->Reached(index);
}

bool ExplorableSpace::IsPlace(std::int64_t index) const {
  return IsPlace(index, map_.geometry().Coord(index));
}

bool ExplorableSpace::IsPlace(std::int64_t index, const Index3& c) const {
  return map_.State(index) == VoxelState::kUnknown && BodyFits(index, c);
}

std::vector<UnknownRegion> ExplorableSpace::Regions(std::span<const std::int64_t> frontier,
                                                    double volume_cap_m3) const {
  return Regions(frontier, volume_cap_m3, std::numeric_limits<double>::infinity());
}

std::vector<UnknownRegion> ExplorableSpace::Regions(std::span<const std::int64_t> frontier,
                                                    double volume_cap_m3,
                                                    double total_cap_m3) const {
  return Search(frontier, volume_cap_m3, total_cap_m3, /*pockets=*/true);
}

std::vector<UnknownRegion> ExplorableSpace::Search(std::span<const std::int64_t> frontier,
                                                   double volume_cap_m3, double total_cap_m3,
                                                   bool pockets) const {
  double total_m3 = 0.0;  // of the explorable regions found
  const GridGeometry& g = map_.geometry();
  const double voxel_m3 = std::pow(g.resolution_m(), 3);
  // A region small enough to be a pocket is flooded whole before it is judged.
  const double flood_cap_m3 = pockets ? std::max(volume_cap_m3, kMaxPocket_m3) : volume_cap_m3;
  ExplorableScratch& work = scratch();
  if (work.mark.size() != g.size()) work.mark = VoxelPages<std::uint8_t>(g.size(), 0);
  VoxelPages<std::uint8_t>& mark = work.mark;
  std::vector<std::int64_t>& reached = work.reached;
  // A place, its coordinate, and the neighbour it came from.
  struct Open {
    std::int64_t index;
    Index3 c;
    int via;
  };
  std::vector<Open> open;
  std::vector<std::int64_t>& covered = work.covered;
  std::vector<UnknownRegion> out;
  reached.clear();
  reached_listed_ = true;
  auto reach = [&](std::int64_t j) {
    mark.Ref(j) |= kReached;
    if (!reached_listed_) return;
    if (reached.size() < kMaxListed) {
      reached.push_back(j);
    } else {
      reached_listed_ = false;
      reached.clear();
    }
  };
  bool done = false;
  for (std::int64_t f : frontier) {
    if (done) break;
    const Index3 cf = g.Coord(f);
    if (!BodyFits(f, cf)) continue;  // not a way in: the body cannot be there
    for (const Index3& o : Neighbours26()) {
      const Index3 q = cf + o;
      if (!g.InGrid(q)) continue;
      const std::int64_t seed = g.Linear(q);
      if ((mark.Get(seed) & kReached) != 0 || !IsPlace(seed, q)) continue;
      // A new region: flood its places, counting the unknown voxels the body overlaps.
      UnknownRegion r;
      r.min_W = Vec3::Constant(std::numeric_limits<double>::infinity());
      r.max_W = -r.min_W;
      Index3 lo = q, hi = lo;
      reach(seed);
      open.assign(1, Open{seed, q, -1});
      covered.clear();
      covered_listed_ = true;
      while (!open.empty() && r.volume_m3 < flood_cap_m3) {
        const Open place = open.back();
        open.pop_back();
        ++r.places;
        const Index3& c = place.c;
        const int via = place.via;
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
        // Reached from a neighbour: the part of its ball shared with this one is covered.
        for (const Index3& b : via < 0 ? ball_ : shells_[static_cast<size_t>(via)]) {
          const Index3 v = c + b;
          if (!g.InGrid(v)) continue;
          const std::int64_t j = g.Linear(v);
          if ((mark.Get(j) & kCovered) != 0 || map_.State(j) != VoxelState::kUnknown) continue;
          mark.Ref(j) |= kCovered;
          if (covered_listed_) {
            if (covered.size() < kMaxListed) {
              covered.push_back(j);
            } else {
              covered_listed_ = false;
              covered.clear();
            }
          }
          r.volume_m3 += voxel_m3;
        }
        const std::vector<Index3>& around = Neighbours26();
        for (size_t k = 0; k < around.size(); ++k) {
          const Index3 v = c + around[k];
          if (!g.InGrid(v)) continue;
          const std::int64_t j = g.Linear(v);
          if ((mark.Get(j) & kReached) != 0 || !IsPlace(j, v)) continue;
          reach(j);
          open.push_back(Open{j, v, static_cast<int>(k)});
        }
      }
      r.min_W = g.Center(lo);
      r.max_W = g.Center(hi);
      const bool whole = open.empty();
      const bool pocket = pockets && whole && r.volume_m3 >= min_volume_m3_ && IsPocket(lo, hi);
      if (covered_listed_) {
        for (std::int64_t j : covered) mark.Ref(j) &= ~kCovered;
      } else {
        mark.ForEachPageMutable([](std::int64_t, std::uint8_t* m, int count) {
          for (int k = 0; k < count; ++k) m[k] &= ~kCovered;
        });
      }
      if (pocket) continue;  // its places stay reached: not seeded again
      out.push_back(r);
      if (r.volume_m3 >= min_volume_m3_) total_m3 += r.volume_m3;
      // A region cut short holds the rest; past the total cap, more is not asked for.
      if (r.volume_m3 >= volume_cap_m3 || total_m3 >= total_cap_m3) {
        done = true;
        break;
      }
    }
  }
  if (reached_listed_) {
    for (std::int64_t j : reached) mark.Ref(j) = 0;
  } else {
    mark.Clear();
  }
  return out;
}

template <typename F>
void ExplorableSpace::ForEachCovered(F&& f) const {
  if (covered_listed_) {
    for (std::int64_t i : scratch().covered) f(i);
    return;
  }
  scratch().mark.ForEachPage([&](std::int64_t first, const std::uint8_t* m, int count) {
    for (int k = 0; k < count; ++k) {
      if ((m[k] & kCovered) != 0) f(first + k);
    }
  });
}

// The region just flooded (its unknown voxels in the scratch's covered, marked kCovered; its
// places' grid box lo-hi) is a pocket when at least kMinKnownShare of the faces round its unknown
// voxels are voxels the map knows (the rest: unknown voxels the body does not reach, and the
// bounds), and no known free voxel beside them where the body fits joins, through known free voxels
// where it fits, the space outside its box grown by the body's radius and a voxel (beyond which the
// body is clear of the region).
bool ExplorableSpace::IsPocket(const Index3& lo, const Index3& hi) const {
  const GridGeometry& g = map_.geometry();
  VoxelPages<std::uint8_t>& mark = scratch().mark;
  double known = 0.0, faces = 0.0;
  std::vector<std::int64_t> way, open;
  ForEachCovered([&](std::int64_t i) {
    const Index3 c = g.Coord(i);
    for (const Index3& o : kFaces) {
      const Index3 v = c + o;
      if (!g.InGrid(v)) {
        faces += 1.0;
        continue;
      }
      const std::int64_t j = g.Linear(v);
      const std::uint8_t m = mark.Get(j);
      if ((m & kCovered) != 0) continue;
      faces += 1.0;
      if (map_.State(j) == VoxelState::kUnknown) continue;
      known += 1.0;
      if ((m & kOnWay) == 0 && map_.State(j) == VoxelState::kFree && BodyFits(j, v)) {
        mark.Ref(j) |= kOnWay;
        way.push_back(j);
      }
    }
  });
  bool sealed = known >= kMinKnownShare * faces;
  const int grow = static_cast<int>(std::ceil(radius_m_ / g.resolution_m())) + 1;
  const Index3 way_lo = lo - Index3::Constant(grow), way_hi = hi + Index3::Constant(grow);
  open = way;
  while (sealed && !open.empty()) {
    const Index3 c = g.Coord(open.back());
    open.pop_back();
    for (const Index3& o : Neighbours26()) {
      const Index3 v = c + o;
      if (!g.InGrid(v)) continue;
      const std::int64_t j = g.Linear(v);
      if ((mark.Get(j) & kOnWay) != 0 || map_.State(j) != VoxelState::kFree || !BodyFits(j, v)) {
        continue;
      }
      if ((v.array() <= way_lo.array()).any() || (v.array() >= way_hi.array()).any()) {
        sealed = false;
        break;
      }
      mark.Ref(j) |= kOnWay;
      way.push_back(j);
      open.push_back(j);
    }
  }
  for (std::int64_t j : way) mark.Ref(j) &= ~kOnWay;
  return sealed;
}

bool ExplorableSpace::AnyExplorable(std::span<const std::int64_t> frontier) const {
  for (const UnknownRegion& r : Search(frontier, min_volume_m3_, kInf, /*pockets=*/false)) {
    if (r.volume_m3 >= min_volume_m3_) return true;
  }
  return false;
}

double ExplorableSpace::ExplorableVolumeM3(std::span<const std::int64_t> frontier,
                                           double cap_m3) const {
  // A region is counted whole up to the least explorable volume at least.
  const double region_cap_m3 = std::max(cap_m3, min_volume_m3_);
  double sum = 0.0;
  for (const UnknownRegion& r : Regions(frontier, region_cap_m3, cap_m3)) {
    if (r.volume_m3 >= min_volume_m3_) sum += r.volume_m3;
  }
  return sum;
}

double ExplorableSpace::UnexploredVolumeM3(std::span<const std::int64_t> frontier) const {
  double sum = 0.0;
  for (const UnknownRegion& r : Regions(frontier, std::numeric_limits<double>::infinity())) {
    if (r.volume_m3 >= min_volume_m3_) sum += r.volume_m3;
  }
  return sum;
}

}  // namespace eaae
