#include "eaae/mapping/occupancy_map.hpp"

#include "eaae/core/parallel.hpp"

#include <cmath>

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
    : geometry_(geometry), model_(model), end_keys_(std::make_unique<KeySet64>()) {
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
      end_keys_(std::make_unique<KeySet64>()) {}

OccupancyMap::~OccupancyMap() = default;

void OccupancyMap::Discretize(std::span<const Vec3> hits_W, std::span<const Vec3> free_ends_W,
                              ThreadPool* pool) {
  // End voxels inside the grid are merged with a byte stamp per voxel; the few outside it (an
  // enclosure's walls lie just past the bounds) with a hash set.
  if (end_stamp_.empty()) end_stamp_.assign(static_cast<size_t>(geometry_.size()), 0);
  if (++end_frame_ == 0) {
    std::fill(end_stamp_.begin(), end_stamp_.end(), std::uint8_t{0});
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
  auto code = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const Vec3& p = i < n_hits ? hits_W[i] : free_ends_W[i - n_hits];
      // floor(x / res) as OctoMap computes it: a multiply by the inverse resolution.
      const Index3 k(static_cast<int>(std::floor(p.x() * inv)),
                     static_cast<int>(std::floor(p.y() * inv)),
                     static_cast<int>(std::floor(p.z() * inv)));
      const Index3 c = k - lo;
      end_codes_[i] = EndKey{k, geometry_.InGrid(c) ? geometry_.Linear(c) : -1};
    }
  };
  if (pool != nullptr && pool->threads() > 1 && n > 0) {
    const auto shares = static_cast<size_t>(pool->threads());
    const size_t per = (n + shares - 1) / shares;
    pool->ParallelFor(static_cast<int>(shares), [&](int k) {
      const size_t begin = std::min(n, static_cast<size_t>(k) * per);
      code(begin, std::min(n, begin + per));
    });
  } else {
    code(0, n);
  }
  size_t outside = 0;
  for (size_t i = 0; i < n; ++i) {
    const EndKey& e = end_codes_[i];
    bool fresh;
    if (e.index >= 0) {
      std::uint8_t& s = end_stamp_[static_cast<size_t>(e.index)];
      fresh = s != end_frame_;
      s = end_frame_;
    } else {
      if (++outside > 128) end_keys_->Reserve(2 * outside);
      fresh = end_keys_->Insert(PackKey(e.key.x(), e.key.y(), e.key.z()));
    }
    if (fresh) {
      (i < n_hits ? hit_centers_ : free_centers_)
          .push_back((e.key.cast<double>().array() + 0.5) * res);
    }
  }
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
