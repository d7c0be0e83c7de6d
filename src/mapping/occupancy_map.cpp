#include "eaae/mapping/occupancy_map.hpp"
#include <algorithm>

#include "eaae/core/parallel.hpp"

#include <cmath>
#include <limits>

#include "box_stamps.hpp"
#include "eaae/core/error.hpp"
#include "key_set.hpp"
#include "native_map.hpp"
#include "octomap_map.hpp"

namespace eaae {

void SensorModel::Validate() const {
  Require(prob_hit > 0.5 && prob_hit < 1.0, "map.prob_hit", prob_hit, "in (0.5, 1)");
  Require(prob_miss > 0.0 && prob_miss < 0.5, "map.prob_miss", prob_miss, "in (0, 0.5)");
  Require(clamp_min > 0.0 && clamp_min < 0.5, "map.clamp_min", clamp_min, "in (0, 0.5)");
  Require(clamp_max > 0.5 && clamp_max < 1.0, "map.clamp_max", clamp_max, "in (0.5, 1)");
  Require(occupancy_threshold > clamp_min && occupancy_threshold < clamp_max,
          "map.occupancy_threshold", occupancy_threshold, "between the clamping thresholds");
}

void MapParams::Validate() const {
  ValidateFields(*this, "map");
  sensor_model.Validate();
}

double ProbabilityToLogOdds(double p) { return std::log(p / (1.0 - p)); }

double EntropyBits(float log_odds) {
  if (log_odds != log_odds) return 1.0;
  const double p = 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds)));
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

OccupancyMap::OccupancyMap(const GridGeometry& geometry, const SensorModel& model)
    : geometry_(geometry),
      model_(model),
      end_keys_(std::make_unique<KeySet64>()),
      end_stamp_(std::make_unique<BoxStamps>()) {
  model_.Validate();
  hit_log_ = static_cast<float>(ProbabilityToLogOdds(model_.prob_hit));
  miss_log_ = static_cast<float>(ProbabilityToLogOdds(model_.prob_miss));
  clamp_min_log_ = static_cast<float>(ProbabilityToLogOdds(model_.clamp_min));
  clamp_max_log_ = static_cast<float>(ProbabilityToLogOdds(model_.clamp_max));
  occupied_log_ = static_cast<float>(ProbabilityToLogOdds(model_.occupancy_threshold));
}

OccupancyMap::OccupancyMap(const OccupancyMap& other)
    : geometry_(other.geometry_),
      model_(other.model_),
      hit_log_(other.hit_log_),
      miss_log_(other.miss_log_),
      clamp_min_log_(other.clamp_min_log_),
      clamp_max_log_(other.clamp_max_log_),
      occupied_log_(other.occupied_log_),
      end_keys_(std::make_unique<KeySet64>()),
      end_stamp_(std::make_unique<BoxStamps>()) {}

OccupancyMap::~OccupancyMap() = default;

void OccupancyMap::Discretize(std::span<const Vec3> hits_W, std::span<const Vec3> free_ends_W,
                              ThreadPool* pool) {
  // End voxels inside the grid are merged with a byte stamp per voxel of their box; the few
  // outside it (an enclosure's walls lie just past the bounds) with a hash set.
  if (++end_frame_ == 0) {
    end_stamp_->Clear();
    end_frame_ = 1;
  }
  end_keys_->Reset(256);
  hit_centers_.clear();
  free_centers_.clear();
  const double res = geometry_.resolution_m();
  const double inv = 1.0 / res;
  const Index3& lo = geometry_.key_lo();
  const size_t n_hits = hits_W.size(), n = n_hits + free_ends_W.size();
  end_codes_.resize(n);
  // Each share's box of the end voxels (all of them, branch-free; clipped to the grid after).
  const size_t shares =
      pool != nullptr && pool->threads() > 1 && n > 0 ? static_cast<size_t>(pool->threads()) : 1;
  share_box_.assign(2 * shares, Index3::Zero());
  auto code = [&](size_t share, size_t begin, size_t end) {
    int x0 = std::numeric_limits<int>::max(), y0 = x0, z0 = x0;
    int x1 = std::numeric_limits<int>::min(), y1 = x1, z1 = x1;
    const int dx = geometry_.dims().x(), dy = geometry_.dims().y(), dz = geometry_.dims().z();
    const int lx = lo.x(), ly = lo.y(), lz = lo.z();
    // Plain ints: Index3 temporaries went through the stack, a 32-bit store read back 64 bits
    // wide, which the store buffer cannot forward.
    for (size_t i = begin; i < end; ++i) {
      const Vec3& p = i < n_hits ? hits_W[i] : free_ends_W[i - n_hits];
      // floor(x / res) as OctoMap computes it: a multiply by the inverse resolution.
      const int kx = FloorToInt(p.x() * inv), ky = FloorToInt(p.y() * inv),
                kz = FloorToInt(p.z() * inv);
      EndKey& e = end_codes_[i];
      e.key.x() = kx, e.key.y() = ky, e.key.z() = kz;
      e.in_grid = static_cast<unsigned>(kx - lx) < static_cast<unsigned>(dx) &&
                  static_cast<unsigned>(ky - ly) < static_cast<unsigned>(dy) &&
                  static_cast<unsigned>(kz - lz) < static_cast<unsigned>(dz);
      x0 = std::min(x0, kx), y0 = std::min(y0, ky), z0 = std::min(z0, kz);
      x1 = std::max(x1, kx), y1 = std::max(y1, ky), z1 = std::max(z1, kz);
    }
    share_box_[2 * share] = Index3(x0, y0, z0);
    share_box_[2 * share + 1] = Index3(x1, y1, z1);
  };
  if (shares > 1) {
    const size_t per = (n + shares - 1) / shares;
    pool->ParallelFor(static_cast<int>(shares), [&](int k) {
      const size_t begin = std::min(n, static_cast<size_t>(k) * per);
      code(static_cast<size_t>(k), begin, std::min(n, begin + per));
    });
  } else {
    code(0, 0, n);
  }
  Index3 box_lo = Index3::Constant(std::numeric_limits<int>::max());
  Index3 box_hi = Index3::Constant(std::numeric_limits<int>::min());
  for (size_t k = 0; k < shares; ++k) {
    box_lo = box_lo.cwiseMin(share_box_[2 * k]);
    box_hi = box_hi.cwiseMax(share_box_[2 * k + 1]);
  }
  if ((box_hi.array() >= box_lo.array()).all()) {  // keys, not the extremes of no keys at all
    box_lo = (box_lo - lo).cwiseMax(Index3::Zero());
    box_hi = (box_hi - lo).cwiseMin(geometry_.dims() - Index3::Ones());
    if ((box_hi.array() >= box_lo.array()).all()) end_stamp_->Cover(box_lo, box_hi);
  }
  size_t outside = 0;
  const BoxStamps::View stamps = end_stamp_->view();
  const std::uint8_t mark = end_frame_;
  // Written through local pointers: a stamp's byte store may alias the vectors' own pointers,
  // which the compiler would otherwise reload at every end.
  hit_centers_.resize(n_hits);
  free_centers_.resize(n - n_hits);
  Vec3* hit_out = hit_centers_.data();
  Vec3* free_out = free_centers_.data();
  const int lx = lo.x(), ly = lo.y(), lz = lo.z();
  for (size_t i = 0; i < n; ++i) {
    const EndKey& e = end_codes_[i];
    const int kx = e.key.x(), ky = e.key.y(), kz = e.key.z();
    bool fresh;
    if (e.in_grid) {
      std::uint8_t& b = stamps.stamps[stamps.Index(kx - lx, ky - ly, kz - lz)];
      fresh = b != mark;
      b = mark;
    } else {
      if (++outside > 128) end_keys_->Reserve(2 * outside);
      fresh = end_keys_->Insert(PackKey(kx, ky, kz));
    }
    if (fresh) {
      const Vec3 centre((kx + 0.5) * res, (ky + 0.5) * res, (kz + 0.5) * res);
      *(i < n_hits ? hit_out++ : free_out++) = centre;
    }
  }
  hit_centers_.resize(static_cast<size_t>(hit_out - hit_centers_.data()));
  free_centers_.resize(static_cast<size_t>(free_out - free_centers_.data()));
}

void OccupancyMap::SetInBall(const Vec3& center, double radius, VoxelState from, float log_odds,
                             ScanUpdate* update) {
  const Index3 lo = geometry_.CoordOf(center - Vec3::Constant(radius));
  const Index3 hi = geometry_.CoordOf(center + Vec3::Constant(radius));
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Index3 c(x, y, z);
        if (!geometry_.InGrid(c) || (geometry_.Center(c) - center).norm() > radius) continue;
        const std::int64_t i = geometry_.Linear(c);
        if (State(i) != from) continue;
        SetLogOdds(i, log_odds);
        if (update != nullptr) {
          update->changed.push_back(i);
          if (from == VoxelState::kUnknown) ++update->newly_known;
          // The box starts empty (min 0, max -1): the first voxel is all of it.
          const bool first = !update->Touched();
          update->touched_min = first ? c : Index3(update->touched_min.cwiseMin(c));
          update->touched_max = first ? c : Index3(update->touched_max.cwiseMax(c));
        }
      }
    }
  }
}

void OccupancyMap::MarkFree(const Vec3& center, double radius, ScanUpdate* update) {
  SetInBall(center, radius, VoxelState::kUnknown, assumed_free_log(), update);
}

void OccupancyMap::ClearOccupied(const Vec3& center, double radius, ScanUpdate* update) {
  SetInBall(center, radius, VoxelState::kOccupied, miss_log_, update);
}

void OccupancyMap::Apply(const VoxelUpdate& voxels, ScanUpdate* update) {
  // Misses first, then hits, as Integrate applies a frame.
  const auto apply = [&](std::span<const std::int64_t> list, float delta) {
    for (std::int64_t i : list) {
      if (i < 0 || i >= geometry_.size()) continue;
      const float before = LogOdds(i);
      const float after =
          std::clamp((before != before ? 0.0f : before) + delta, clamp_min_log_, clamp_max_log_);
      SetLogOdds(i, after);
      if (update == nullptr) continue;
      ++update->updated_voxels;
      if (StateOf(after) != StateOf(before)) update->changed.push_back(i);
      if (before != before) ++update->newly_known;
      const Index3 c = geometry_.Coord(i);
      const bool first = !update->Touched();
      update->touched_min = first ? c : Index3(update->touched_min.cwiseMin(c));
      update->touched_max = first ? c : Index3(update->touched_max.cwiseMax(c));
    }
  };
  apply(voxels.miss, miss_log_);
  apply(voxels.hit, hit_log_);
}

MapCounts OccupancyMap::Counts() const {
  MapCounts c;
  ForEachKnown([&](std::int64_t, float l) { (l >= occupied_log_ ? c.occupied : c.free)++; });
  c.unknown = geometry_.size() - c.free - c.occupied;
  return c;
}

double ExploredFraction(const OccupancyMap& map) { return map.Counts().known_fraction(); }

double EntropyBitsPerCell(const OccupancyMap& map) {
  double sum = 0.0;
  std::int64_t known = 0;
  map.ForEachKnown([&](std::int64_t, float l) {
    sum += EntropyBits(l);
    ++known;
  });
  const std::int64_t n = map.geometry().size();
  return n > 0 ? (sum + static_cast<double>(n - known)) / static_cast<double>(n) : 0.0;
}

std::unique_ptr<OccupancyMap> MakeOccupancyMap(const MapParams& params, const Aabb& bounds,
                                               std::shared_ptr<ThreadPool> pool) {
  params.Validate();
  const GridGeometry g(bounds, params.resolution_m, params.max_voxels);
  if (params.backend == MapBackend::kOctomap)
    return std::make_unique<OctomapMap>(g, params.sensor_model);
  return std::make_unique<NativeMap>(g, params.sensor_model, params.threads, std::move(pool));
}

}  // namespace eaae
