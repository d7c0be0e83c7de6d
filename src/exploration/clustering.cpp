#include "eaae/exploration/clustering.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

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

void Describe(const std::vector<Vec3>& pts, const std::vector<int>& idx, Vec3* centroid,
              double* radius) {
  Vec3 c = Vec3::Zero();
  for (int i : idx) c += pts[static_cast<size_t>(i)];
  c /= static_cast<double>(idx.size());
  double r2 = 0.0;
  for (int i : idx) r2 = std::max(r2, (pts[static_cast<size_t>(i)] - c).squaredNorm());
  *centroid = c;
  *radius = std::sqrt(r2);
}

}  // namespace

std::vector<FrontierCluster> DivisiveKMeans(const std::vector<Vec3>& pts,
                                            const std::vector<std::int64_t>& voxels,
                                            const ClusteringParams& params, RandomStream& rng) {
  params.Validate();
  if (pts.size() != voxels.size())
    throw ParameterError("clustering: points and voxels differ in number");
  std::vector<FrontierCluster> out;
  if (pts.empty()) return out;
  std::vector<std::vector<int>> stack(1);
  stack[0].resize(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) stack[0][i] = static_cast<int>(i);
  std::vector<char> side;
  while (!stack.empty()) {
    std::vector<int> set = std::move(stack.back());
    stack.pop_back();
    Vec3 centroid;
    double radius;
    Describe(pts, set, &centroid, &radius);
    if (radius <= params.max_radius_m || set.size() < 2) {
      FrontierCluster c;
      c.centroid_W = centroid;
      c.radius_m = radius;
      for (int i : set) {
        c.voxels.push_back(voxels[static_cast<size_t>(i)]);
        c.points_W.push_back(pts[static_cast<size_t>(i)]);
      }
      out.push_back(std::move(c));
      continue;
    }
    // 2-means seeded with a random point and the point farthest from it.
    const Vec3 a0 = pts[static_cast<size_t>(
        set[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(set.size()) - 1))])];
    Vec3 c1 = a0, c2 = a0;
    double far = -1.0;
    for (int i : set) {
      const double d = (pts[static_cast<size_t>(i)] - a0).squaredNorm();
      if (d > far) far = d, c2 = pts[static_cast<size_t>(i)];
    }
    side.assign(set.size(), 0);
    for (int it = 0; it < params.lloyd_iterations; ++it) {
      bool changed = it == 0;
      Vec3 s1 = Vec3::Zero(), s2 = Vec3::Zero();
      size_t n2 = 0;
      // The sides first, then the sums: apart, neither loop waits on the other's branch (one
      // loop doing both took half as long again).
      for (size_t k = 0; k < set.size(); ++k) {
        const Vec3& p = pts[static_cast<size_t>(set[k])];
        const char s = (p - c2).squaredNorm() < (p - c1).squaredNorm() ? 1 : 0;
        changed |= s != side[k];
        side[k] = s;
      }
      for (size_t k = 0; k < set.size(); ++k) {
        const Vec3& p = pts[static_cast<size_t>(set[k])];
        if (side[k] != 0) {
          s2 += p, ++n2;
        } else {
          s1 += p;
        }
      }
      const size_t n1 = set.size() - n2;
      if (n1 == 0 || n2 == 0) break;
      c1 = s1 / static_cast<double>(n1);
      c2 = s2 / static_cast<double>(n2);
      if (!changed) break;
    }
    std::vector<int> a, b;
    for (size_t k = 0; k < set.size(); ++k) (side[k] == 0 ? a : b).push_back(set[k]);
    if (a.empty() || b.empty()) {
      // Degenerate split (cannot happen for points farther apart than the cut-off): halve.
      a.assign(set.begin(), set.begin() + static_cast<long>(set.size() / 2));
      b.assign(set.begin() + static_cast<long>(set.size() / 2), set.end());
    }
    stack.push_back(std::move(a));
    stack.push_back(std::move(b));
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
