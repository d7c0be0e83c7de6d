#include "eaae/exploration/clustering.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "eaae/core/error.hpp"

namespace eaae {

void ClusteringParams::Validate() const {
  ValidateFields(*this, "exploration");
  Require(std::isfinite(max_radius_m) && max_radius_m > 0.05, "exploration.cluster_max_radius_m",
          max_radius_m, "> 0.05");
}

double ClusteringParams::CutoffFor(double hfov_rad, double range_max_m) {
  return std::tan(0.5 * hfov_rad) * range_max_m;
}

namespace {

using Axes = ClusteringScratch::Axes;

Vec3 At(const Axes& p, size_t k) { return Vec3(p.x[k], p.y[k], p.z[k]); }
double SquaredDistance(const Axes& p, size_t k, const Vec3& c) {
  const double dx = p.x[k] - c.x(), dy = p.y[k] - c.y(), dz = p.z[k] - c.z();
  return dx * dx + dy * dy + dz * dz;  // as Vec3::squaredNorm sums them
}

// Sets side[k] to 1 where point k is nearer c2 than c1, else 0; true when a side changed. The
// squared distances are summed as Vec3::squaredNorm sums them, two points at a time where SSE2
// is there (GCC vectorises the loop only from SSE4.1 on).
bool Assign(const double* __restrict x, const double* __restrict y, const double* __restrict z,
            size_t count, const Vec3& c1, const Vec3& c2, char* __restrict side) {
  const double x1 = c1.x(), y1 = c1.y(), z1 = c1.z(), x2 = c2.x(), y2 = c2.y(), z2 = c2.z();
  int changed = 0;
  size_t k = 0;
#if defined(__SSE2__)
  const __m128d vx1 = _mm_set1_pd(x1), vy1 = _mm_set1_pd(y1), vz1 = _mm_set1_pd(z1);
  const __m128d vx2 = _mm_set1_pd(x2), vy2 = _mm_set1_pd(y2), vz2 = _mm_set1_pd(z2);
  const auto squared = [](__m128d dx, __m128d dy, __m128d dz) {
    return _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
  };
  for (; k + 2 <= count; k += 2) {
    const __m128d px = _mm_loadu_pd(x + k), py = _mm_loadu_pd(y + k), pz = _mm_loadu_pd(z + k);
    const __m128d to1 = squared(_mm_sub_pd(px, vx1), _mm_sub_pd(py, vy1), _mm_sub_pd(pz, vz1));
    const __m128d to2 = squared(_mm_sub_pd(px, vx2), _mm_sub_pd(py, vy2), _mm_sub_pd(pz, vz2));
    const int nearer2 = _mm_movemask_pd(_mm_cmplt_pd(to2, to1));
    const char s0 = static_cast<char>(nearer2 & 1), s1 = static_cast<char>(nearer2 >> 1);
    changed |= (s0 ^ side[k]) | (s1 ^ side[k + 1]);
    side[k] = s0, side[k + 1] = s1;
  }
#endif
  for (; k < count; ++k) {
    const double ax = x[k] - x1, ay = y[k] - y1, az = z[k] - z1;
    const double bx = x[k] - x2, by = y[k] - y2, bz = z[k] - z2;
    const char to = bx * bx + by * by + bz * bz < ax * ax + ay * ay + az * az ? 1 : 0;
    changed |= to ^ side[k];
    side[k] = to;
  }
  return changed != 0;
}

// Centroid and radius (the farthest point's distance from it) of points [b, e).
void Describe(const Axes& p, size_t b, size_t e, Vec3* centroid, double* radius) {
  Vec3 c = Vec3::Zero();
  for (size_t k = b; k < e; ++k) c += At(p, k);
  c /= static_cast<double>(e - b);
  double r2 = 0.0;
  for (size_t k = b; k < e; ++k) r2 = std::max(r2, SquaredDistance(p, k, c));
  *centroid = c;
  *radius = std::sqrt(r2);
}

}  // namespace

std::vector<FrontierCluster> DivisiveKMeans(std::span<const Vec3> pts,
                                            std::span<const std::int64_t> voxels,
                                            const ClusteringParams& params, RandomStream& rng,
                                            ClusteringScratch* scratch) {
  params.Validate();
  if (pts.size() != voxels.size())
    throw ParameterError("clustering: points and voxels differ in number");
  std::vector<FrontierCluster> out;
  if (pts.empty()) return out;
  const size_t n = pts.size();
  ClusteringScratch own;
  ClusteringScratch& work = scratch != nullptr ? *scratch : own;
  Axes& p = work.points;
  Axes& moved = work.moved;  // the partition's scratch
  p.Resize(n);
  moved.Resize(n);
  for (size_t i = 0; i < n; ++i) {
    p.x[i] = pts[i].x(), p.y[i] = pts[i].y(), p.z[i] = pts[i].z();
    p.id[i] = static_cast<int>(i);
  }
  std::vector<std::pair<size_t, size_t>> stack{{0, n}};
  std::vector<char>& side = work.side;
  side.resize(n);
  while (!stack.empty()) {
    const auto [b, e] = stack.back();
    stack.pop_back();
    const size_t count = e - b;
    Vec3 centroid;
    double radius;
    Describe(p, b, e, &centroid, &radius);
    if (radius <= params.max_radius_m || count < 2) {
      FrontierCluster c;
      c.centroid_W = centroid;
      c.radius_m = radius;
      c.voxels.reserve(count);
      c.points_W.reserve(count);
      for (size_t k = b; k < e; ++k) {
        c.voxels.push_back(voxels[static_cast<size_t>(p.id[k])]);
        c.points_W.push_back(pts[static_cast<size_t>(p.id[k])]);
      }
      out.push_back(std::move(c));
      continue;
    }
    // 2-means seeded with a random point and the point farthest from it.
    const Vec3 a0 = At(p, b + static_cast<size_t>(rng.UniformInt(0, static_cast<int>(count) - 1)));
    Vec3 c1 = a0, c2 = a0;
    double far = -1.0;
    for (size_t k = b; k < e; ++k) {
      const double d = SquaredDistance(p, k, a0);
      if (d > far) far = d, c2 = At(p, k);
    }
    char* s = side.data() + b;
    std::fill(s, s + count, 0);
    for (int it = 0; it < params.lloyd_iterations; ++it) {
      bool changed = it == 0;
      Vec3 s1 = Vec3::Zero(), s2 = Vec3::Zero();
      size_t n2 = 0;
      // The sides first, then the sums: apart, neither loop waits on the other's branch.
      changed |= Assign(p.x.data() + b, p.y.data() + b, p.z.data() + b, count, c1, c2, s);
      for (size_t k = b; k < e; ++k) {
        if (s[k - b] != 0) {
          s2 += At(p, k), ++n2;
        } else {
          s1 += At(p, k);
        }
      }
      const size_t n1 = count - n2;
      if (n1 == 0 || n2 == 0) break;
      c1 = s1 / static_cast<double>(n1);
      c2 = s2 / static_cast<double>(n2);
      if (!changed) break;
    }
    // The two sides, each in its points' order: side 0 first.
    size_t na = 0;
    for (size_t k = 0; k < count; ++k) na += s[k] == 0 ? 1 : 0;
    if (na == 0 || na == count) {
      // Degenerate split (cannot happen for points farther apart than the cut-off): halve.
      na = count / 2;
    } else {
      size_t ia = b, ib = b + na;
      for (size_t k = b; k < e; ++k) {
        const size_t to = s[k - b] == 0 ? ia++ : ib++;
        moved.x[to] = p.x[k], moved.y[to] = p.y[k], moved.z[to] = p.z[k], moved.id[to] = p.id[k];
      }
      // (Init-captures: clang 14 cannot capture structured bindings.)
      const auto back = [lo = static_cast<long>(b), hi = static_cast<long>(e)](const auto& from,
                                                                               auto& to) {
        std::copy(from.begin() + lo, from.begin() + hi, to.begin() + lo);
      };
      back(moved.x, p.x), back(moved.y, p.y), back(moved.z, p.z), back(moved.id, p.id);
    }
    stack.emplace_back(b, b + na);
    stack.emplace_back(b + na, e);
  }
  std::sort(out.begin(), out.end(), [](const FrontierCluster& x, const FrontierCluster& y) {
    if (x.size() != y.size()) return x.size() > y.size();
    return x.voxels.front() < y.voxels.front();
  });
  return out;
}

namespace {

// Points by cells of a given size, for the question whether any lies within that size of a
// point: those are among the 27 cells round the point's own.
class PointsByCell {
 public:
  PointsByCell(const std::vector<Vec3>& points_W, double cell_m)
      : points_W_(points_W), cell_m_(cell_m) {
    for (size_t k = 0; k < points_W.size(); ++k) by_cell_[Key(CellOf(points_W[k]))].push_back(k);
  }
  bool AnyWithin(const Vec3& p_W, double radius_m) const {
    const Eigen::Vector3i c = CellOf(p_W);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = by_cell_.find(Key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == by_cell_.end()) continue;
          for (size_t k : it->second) {
            if ((points_W_[k] - p_W).norm() <= radius_m) return true;
          }
        }
      }
    }
    return false;
  }

 private:
  Eigen::Vector3i CellOf(const Vec3& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / cell_m_)),
                           static_cast<int>(std::floor(p.y() / cell_m_)),
                           static_cast<int>(std::floor(p.z() / cell_m_)));
  }
  static std::int64_t Key(const Eigen::Vector3i& c) {
    constexpr std::int64_t kSpan = 1 << 20;  // cells a side, offset to stay non-negative
    return ((static_cast<std::int64_t>(c.x()) + kSpan / 2) * kSpan +
            (static_cast<std::int64_t>(c.y()) + kSpan / 2)) *
               kSpan +
           (static_cast<std::int64_t>(c.z()) + kSpan / 2);
  }
  const std::vector<Vec3>& points_W_;
  double cell_m_;
  std::unordered_map<std::int64_t, std::vector<size_t>> by_cell_;
};

}  // namespace

IncrementalClusters::IncrementalClusters(std::function<Vec3(std::int64_t)> center)
    : center_(std::move(center)) {}

void IncrementalClusters::Update(std::span<const std::int64_t> voxels,
                                 const ClusteringParams& params, RandomStream& rng) {
  // Which voxels are frontier now, and which of them a kept cluster already holds: two bits a
  // voxel, set for this update and cleared after it (a bitset small enough to stay in cache
  // where a hash of every frontier voxel would not).
  std::int64_t top = 0;
  for (std::int64_t v : voxels) top = std::max(top, v);
  for (const FrontierCluster& c : clusters_) {
    for (std::int64_t v : c.voxels) top = std::max(top, v);
  }
  const auto words = static_cast<size_t>(top / 64 + 1);
  if (frontier_bits_.size() < words) {
    frontier_bits_.resize(words, 0);
    held_bits_.resize(words, 0);
  }
  auto bit = [](std::vector<std::uint64_t>& bits, std::int64_t v) -> std::uint64_t& {
    return bits[static_cast<size_t>(v) / 64];
  };
  auto mask = [](std::int64_t v) {
    return std::uint64_t{1} << (static_cast<std::uint64_t>(v) % 64);
  };
  auto frontier = [&](std::int64_t v) { return (bit(frontier_bits_, v) & mask(v)) != 0; };
  for (std::int64_t v : voxels) bit(frontier_bits_, v) |= mask(v);
  std::vector<bool> keep(clusters_.size(), true);
  for (size_t c = 0; c < clusters_.size(); ++c) {
    for (std::int64_t v : clusters_[c].voxels) {
      if (!frontier(v)) {
        keep[c] = false;  // a voxel stopped being frontier
      } else {
        bit(held_bits_, v) |= mask(v);
      }
    }
  }
  std::vector<Vec3> fresh_points;
  std::vector<std::int64_t> fresh;
  for (std::int64_t v : voxels) {
    if ((bit(held_bits_, v) & mask(v)) == 0) {
      fresh.push_back(v);
      fresh_points.push_back(center_(v));
    }
  }
  // New voxels near a cluster dissolve it, so that a growing frontier is clustered whole.
  {
    const PointsByCell near(fresh_points, params.max_radius_m);
    for (size_t c = 0; c < clusters_.size(); ++c) {
      if (keep[c] && near.AnyWithin(clusters_[c].centroid_W, params.max_radius_m)) keep[c] = false;
    }
  }
  std::vector<FrontierCluster> next;
  kept_ = 0;
  for (size_t c = 0; c < clusters_.size(); ++c) {
    if (keep[c]) {
      next.push_back(std::move(clusters_[c]));
      ++kept_;
      continue;
    }
    const FrontierCluster& old = clusters_[c];
    for (size_t k = 0; k < old.voxels.size(); ++k) {
      if (frontier(old.voxels[k])) {
        fresh.push_back(old.voxels[k]);
        fresh_points.push_back(old.points_W[k]);
      }
    }
  }
  for (std::int64_t v : voxels) {  // held voxels are frontier voxels: this clears every bit
    bit(frontier_bits_, v) = 0;
    bit(held_bits_, v) = 0;
  }
  reclustered_ = fresh.size();
  if (!fresh.empty()) {
    for (FrontierCluster& c : DivisiveKMeans(fresh_points, fresh, params, rng)) {
      c.id = next_id_++;
      next.push_back(std::move(c));
    }
  }
  std::stable_sort(
      next.begin(), next.end(),
      [](const FrontierCluster& a, const FrontierCluster& b) { return a.size() > b.size(); });
  clusters_ = std::move(next);
}

}  // namespace eaae
