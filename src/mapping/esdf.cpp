#include "eaae/mapping/esdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {
constexpr float kFar = 1e20f;
}

void EsdfParams::Validate() const {
  ValidateFields(*this, "esdf");
  Require(threads >= 1 && threads <= 64, "esdf.threads", threads, "in [1, 64]");
}

Esdf::Esdf(const GridGeometry& geometry, const EsdfParams& params, std::shared_ptr<ThreadPool> pool)
    : geometry_(geometry), params_(params), pool_(std::move(pool)) {
  params_.Validate();
  const double cap_voxels = params_.max_distance_m / geometry_.resolution_m();
  Require(cap_voxels <= kMostCapVoxels, "esdf.max_distance_m", params_.max_distance_m,
          "at most " + std::to_string(kMostCapVoxels) + " voxels of the map");
  if (!pool_) pool_ = std::make_shared<ThreadPool>(params_.threads);
  scratch_.resize(static_cast<size_t>(pool_->threads()));
  const float res = static_cast<float>(geometry_.resolution_m());
  const float cap = static_cast<float>(params_.max_distance_m);
  metres_.assign(size_t{kCapped} + 1, cap);
  capped_from_ = kCapped;
  for (int sq = kCapped - 1; sq >= 0; --sq) {
    metres_[static_cast<size_t>(sq)] = std::min(cap, std::sqrt(static_cast<float>(sq)) * res);
    if (metres_[static_cast<size_t>(sq)] == cap) capped_from_ = sq;
  }
  dist_ = VoxelPages<std::uint16_t>(geometry.size(), params_.unknown_is_occupied ? 0 : kCapped);
  obstacle_ = VoxelPages<std::uint8_t>(geometry.size(), params_.unknown_is_occupied ? 1 : 0);
}

std::int64_t Esdf::Update(const OccupancyMap& map, const ScanUpdate& update) {
  MarkDirty(map, update);
  return Flush(map);
}

void Esdf::MarkDirty(const OccupancyMap& map, const ScanUpdate& update) {
  DirtyBox box{Index3::Constant(1 << 30), Index3::Constant(-1)};
  for (std::int64_t i : update.changed) {
    const std::uint8_t now = IsObstacle(map.State(i)) ? 1 : 0;
    if (now == obstacle_.Get(i)) continue;
    const Index3 c = geometry_.Coord(i);
    box.lo = box.lo.cwiseMin(c);
    box.hi = box.hi.cwiseMax(c);
  }
  if ((box.hi.array() < box.lo.array()).any()) return;
  // Joined with any box it overlaps when one transform of both costs no more than two.
  for (bool joined = true; joined;) {
    joined = false;
    for (size_t k = 0; k < dirty_.size(); ++k) {
      const DirtyBox both{box.lo.cwiseMin(dirty_[k].lo), box.hi.cwiseMax(dirty_[k].hi)};
      if (WorkOf(both) > WorkOf(box) + WorkOf(dirty_[k])) continue;
      box = both;
      dirty_.erase(dirty_.begin() + static_cast<std::ptrdiff_t>(k));
      joined = true;
      break;
    }
  }
  dirty_.push_back(box);
}

std::int64_t Esdf::WorkOf(const DirtyBox& b) const {
  const int margin =
      2 * static_cast<int>(std::ceil(params_.max_distance_m / geometry_.resolution_m()));
  const Index3 lo = (b.lo.array() - margin).max(0).matrix();
  const Index3 hi = (b.hi.array() + margin).min(geometry_.dims().array() - 1).matrix();
  return static_cast<std::int64_t>(hi.x() - lo.x() + 1) * (hi.y() - lo.y() + 1) *
         (hi.z() - lo.z() + 1);
}

std::int64_t Esdf::Flush(const OccupancyMap& map) {
  const int margin = static_cast<int>(std::ceil(params_.max_distance_m / geometry_.resolution_m()));
  std::int64_t recomputed = 0;
  for (const DirtyBox& b : dirty_) {
    const Index3 lo = (b.lo.array() - margin).max(0).matrix();
    const Index3 hi = (b.hi.array() + margin).min(geometry_.dims().array() - 1).matrix();
    recomputed += ComputeBox(map, lo, hi);
  }
  dirty_.clear();
  return recomputed;
}

void Esdf::Recompute(const OccupancyMap& map) {
  ComputeBox(map, Index3::Zero(), geometry_.dims() - Index3::Ones());
}

namespace {

// Felzenszwalb-Huttenlocher lower envelope of parabolas over one line of squared distances,
// in place: len values `stride` apart. Values above `drop` become far: a squared distance only
// grows in later passes, and one past the cap is written as the cap whatever it grows to; so the
// field is unchanged, and lines far from every obstacle are skipped by the next pass.
void Transform1D(int len, float* data, std::ptrdiff_t stride, float drop, EsdfScratch& s) {
  float* f = s.f.data();
  float* d = s.d.data();
  float* zs = s.z.data();
  int* v = s.v.data();
  bool any = false;
  for (int q = 0; q < len; ++q) {
    f[q] = data[q * stride];
    any = any || f[q] < kFar;
  }
  if (!any) return;  // no obstacle on the line: it stays far
  int k = 0;
  v[0] = 0;
  zs[0] = -kFar;
  zs[1] = kFar;
  for (int q = 1; q < len; ++q) {
    if (f[q] >= kFar) continue;
    while (true) {
      const int p = v[k];
      if (f[p] >= kFar) {  // the envelope so far holds only 'no obstacle'
        v[k] = q;
        zs[k] = -kFar;
        zs[k + 1] = kFar;
        break;
      }
      const float sq = ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) /
                       (2.0f * static_cast<float>(q - p));
      if (sq <= zs[k] && k > 0) {
        --k;
        continue;
      }
      ++k;
      v[k] = q;
      zs[k] = sq;
      zs[k + 1] = kFar;
      break;
    }
  }
  k = 0;
  for (int q = 0; q < len; ++q) {
    while (zs[k + 1] < static_cast<float>(q)) ++k;
    const int p = v[k];
    const float sq = f[p] >= kFar ? kFar : static_cast<float>((q - p) * (q - p)) + f[p];
    d[q] = sq > drop ? kFar : sq;
  }
  for (int q = 0; q < len; ++q) data[q * stride] = d[q];
}

}  // namespace

template <typename F>
void Esdf::Split(int len, F&& body) {
  const int shares = std::min(pool_->threads(), len);
  pool_->ParallelFor(shares, [&](int k) {
    body(scratch_[static_cast<size_t>(k)], len * k / shares, len * (k + 1) / shares);
  });
}

// Along x the input is binary (obstacle or not), so the transform is the squared distance to the
// nearest obstacle on the row: two sweeps, read straight from the map, the values the envelope
// would give.
void Esdf::RowSquaredDistances(const OccupancyMap& map, std::int64_t row, int len, float drop,
                               EsdfScratch& sc, float* out) {
  constexpr int kNone = 1 << 28;
  int* left = sc.v.data();
  std::uint8_t* flags = sc.row.data();
  map.ReadStates(row, len, flags);
  int last = -kNone;
  for (int x = 0; x < len; ++x) {
    const bool obstacle = IsObstacle(static_cast<VoxelState>(flags[x]));
    flags[x] = obstacle ? 1 : 0;
    last = obstacle ? x : last;
    left[x] = x - last;  // distance to the nearest obstacle at or before x
  }
  obstacle_.Write(row, len, flags);
  if (last < 0) {  // no obstacle on the row: it stays far
    std::fill(out, out + len, kFar);
    return;
  }
  int next = kNone + len;
  for (int x = len - 1; x >= 0; --x) {
    next = left[x] == 0 ? x : next;
    const int dist = std::min(left[x], next - x);
    const float sq = static_cast<float>(dist) * static_cast<float>(dist);
    out[x] = sq > drop ? kFar : sq;
  }
}

void Esdf::WriteDistances(const Index3& lo, const Index3& hi, const Index3& glo, std::ptrdiff_t sy,
                          std::ptrdiff_t sz) {
  const float* work = work_.data();
  const auto capped_from = static_cast<float>(capped_from_);
  Split(hi.z() - lo.z() + 1, [&](EsdfScratch& sc, int k0, int k1) {
    const int len = hi.x() - lo.x() + 1;
    std::uint16_t* out = sc.out.data();
    for (int z = lo.z() + k0; z < lo.z() + k1; ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const float* in = work + (z - glo.z()) * sz + (y - glo.y()) * sy + (lo.x() - glo.x());
        // The squared distances are integers below `drop` (or far), so below 2^16.
        for (int x = 0; x < len; ++x) {
          const float sq = in[x];
          out[x] = sq >= capped_from ? kCapped : static_cast<std::uint16_t>(sq);
        }
        dist_.Write(geometry_.Linear(Index3(lo.x(), y, z)), len, out);
      }
    }
  });
}

std::int64_t Esdf::ComputeBox(const OccupancyMap& map, const Index3& lo, const Index3& hi) {
  // Exact inside [lo, hi] up to max_distance: obstacles within max_distance of the box lie in
  // the box grown by the same margin, so the transform runs over that larger box.
  const int margin = static_cast<int>(std::ceil(params_.max_distance_m / geometry_.resolution_m()));
  const Index3 glo = (lo.array() - margin).max(0).matrix();
  const Index3 ghi = (hi.array() + margin).min(geometry_.dims().array() - 1).matrix();
  const Index3 n = ghi - glo + Index3::Ones();
  const size_t total = static_cast<size_t>(n.x()) * n.y() * n.z();
  work_.resize(total);
  const std::ptrdiff_t sy = n.x(), sz = static_cast<std::ptrdiff_t>(n.x()) * n.y();
  float* work = work_.data();
  const int longest = n.maxCoeff();
  for (EsdfScratch& sc : scratch_) {
    sc.f.resize(static_cast<size_t>(longest));
    sc.d.resize(static_cast<size_t>(longest));
    sc.z.resize(static_cast<size_t>(longest) + 1);
    sc.v.resize(static_cast<size_t>(longest));
    sc.row.resize(static_cast<size_t>(longest));
    sc.out.resize(static_cast<size_t>(longest));
  }
  const float res = static_cast<float>(geometry_.resolution_m());
  const float cap = static_cast<float>(params_.max_distance_m);
  // Squared voxel distances whose written value is surely the cap: sqrt(sq) * res >= cap in
  // float, with room to spare against rounding.
  const float drop = (cap / res) * (cap / res) * 1.001f + 1.0f;
  // One-dimensional squared distance transform along each axis in turn, each pass split into
  // contiguous shares of one axis, one per thread and its scratch.
  Split(n.z(), [&](EsdfScratch& sc, int z0, int z1) {
    for (int z = z0; z < z1; ++z) {
      for (int y = 0; y < n.y(); ++y) {
        RowSquaredDistances(map, geometry_.Linear(glo + Index3(0, y, z)), n.x(), drop, sc,
                            work + z * sz + y * sy);
      }
      for (int x = 0; x < n.x(); ++x) Transform1D(n.y(), work + z * sz + x, sy, drop, sc);
    }
  });
  Split(n.y(), [&](EsdfScratch& sc, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < n.x(); ++x) Transform1D(n.z(), work + y * sy + x, sz, drop, sc);
    }
  });
  WriteDistances(lo, hi, glo, sy, sz);
  return static_cast<std::int64_t>(hi.x() - lo.x() + 1) * (hi.y() - lo.y() + 1) *
         (hi.z() - lo.z() + 1);
}

double Esdf::Interpolate(const Vec3& p_W, Vec3* gradient_W) const {
  const double res = geometry_.resolution_m();
  // Coordinates relative to voxel centres.
  const Vec3 u = p_W / res - geometry_.key_lo().cast<double>() - Vec3::Constant(0.5);
  const Index3 c0 = u.array().floor().cast<int>();
  const Vec3 t = u - c0.cast<double>();
  double v[2][2][2];
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const Index3 c = (c0 + Index3(dx, dy, dz))
                             .cwiseMax(Index3::Zero())
                             .cwiseMin(geometry_.dims() - Index3::Ones());
        v[dz][dy][dx] = Distance(geometry_.Linear(c));
      }
    }
  }
  auto lerp = [](double a, double b, double s) { return a + (b - a) * s; };
  const double x00 = lerp(v[0][0][0], v[0][0][1], t.x()), x10 = lerp(v[0][1][0], v[0][1][1], t.x());
  const double x01 = lerp(v[1][0][0], v[1][0][1], t.x()), x11 = lerp(v[1][1][0], v[1][1][1], t.x());
  const double y0 = lerp(x00, x10, t.y()), y1 = lerp(x01, x11, t.y());
  const double d = lerp(y0, y1, t.z());
  if (gradient_W != nullptr) {
    const double gz = (y1 - y0) / res;
    const double gy = (lerp(x10, x11, t.z()) - lerp(x00, x01, t.z())) / res;
    const double gx0 = lerp(lerp(v[0][0][1] - v[0][0][0], v[0][1][1] - v[0][1][0], t.y()),
                            lerp(v[1][0][1] - v[1][0][0], v[1][1][1] - v[1][1][0], t.y()), t.z());
    *gradient_W = Vec3(gx0 / res, gy, gz);
  }
  if (!geometry_.InGrid(geometry_.CoordOf(p_W))) return 0.0;
  return d;
}

}  // namespace eaae
