#include "eaae/world/world.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEnclosureThickness_m = 0.5;
constexpr double kMaxCloudCells = 1.0e9;
// A point-cloud ray leaps out of the empty cube around its cell when the cube reaches this many
// cells out (below, a leap costs more than the steps it saves).
constexpr int kLeapCells = 3;

// Distance from p to an axis-aligned box (0 inside).
double AabbDistance(const Aabb& b, const Vec3& p) {
  const Vec3 q = (b.min_W - p).cwiseMax(p - b.max_W).cwiseMax(0.0);
  return q.norm();
}

bool AabbSphere(const Aabb& b, const Vec3& p, double r) { return AabbDistance(b, p) <= r; }

}  // namespace

void WorldSpec::Validate() const {
  const Vec3 size = bounds.Size();
  for (int i = 0; i < 3; ++i) {
    Require(bounds.min_W.allFinite() && bounds.max_W.allFinite() && size[i] > 0.0,
            fmt::format("world.bounds size[{}]", i), size[i], "finite and > 0");
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    for (int k = 0; k < 3; ++k) {
      Require(std::isfinite(b.size_m[k]) && b.size_m[k] > 0.0,
              fmt::format("world.obstacles[{}].size[{}]", i, k), b.size_m[k], "> 0");
    }
    Require(b.center_W.allFinite() && std::isfinite(b.yaw_rad),
            fmt::format("world.obstacles[{}].center", i), b.center_W.norm(), "finite");
  }
  for (size_t i = 0; i < cylinders.size(); ++i) {
    const Cylinder& c = cylinders[i];
    Require(std::isfinite(c.radius_m) && c.radius_m > 0.0,
            fmt::format("world.obstacles[{}].radius", boxes.size() + i), c.radius_m, "> 0");
    Require(std::isfinite(c.height_m) && c.height_m > 0.0,
            fmt::format("world.obstacles[{}].height", boxes.size() + i), c.height_m, "> 0");
  }
  Require(std::isfinite(point_resolution_m) && point_resolution_m >= 0.01,
          "world.pointcloud.resolution", point_resolution_m, ">= 0.01");
  constexpr double kMaxZoneWind_mps = 30.0;
  for (size_t i = 0; i < wind_zones.size(); ++i) {
    const WindZone& z = wind_zones[i];
    for (int k = 0; k < 3; ++k) {
      Require(z.box.min_W.allFinite() && z.box.max_W.allFinite() && z.box.Size()[k] > 0.0,
              fmt::format("world.wind_zones[{}] size[{}]", i, k), z.box.Size()[k],
              "finite and > 0 (max above min)");
    }
    Require(z.wind_W_mps.allFinite() && z.wind_W_mps.norm() <= kMaxZoneWind_mps,
            fmt::format("world.wind_zones[{}].wind", i), z.wind_W_mps.norm(), "<= 30 m/s");
  }
  Require(start_p_W.allFinite() && std::isfinite(start_yaw_rad), "world.start.position",
          start_p_W.norm(), "finite");
  if (!bounds.Contains(start_p_W)) {
    throw ParameterError(fmt::format("world.start.position ({}, {}, {}) is outside the bounds",
                                     start_p_W.x(), start_p_W.y(), start_p_W.z()));
  }
  for (size_t i = 0; i < starts.size(); ++i) {
    const StartPose& s = starts[i];
    Require(s.p_W.allFinite() && std::isfinite(s.yaw_rad),
            fmt::format("world.starts[{}].position", i), s.p_W.norm(), "finite");
    if (!bounds.Contains(s.p_W)) {
      throw ParameterError(
          fmt::format("world.starts[{}].position ({}, {}, {}) is outside the bounds", i, s.p_W.x(),
                      s.p_W.y(), s.p_W.z()));
    }
  }
}

// ---------------------------------------------------------------------------------------------
VoxelSet::VoxelSet(const std::vector<Vec3>& points_W, double resolution_m) : res_(resolution_m) {
  if (points_W.empty()) return;
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (const Vec3& p : points_W) {
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6) {
      throw ParameterError(fmt::format(
          "point cloud point ({}, {}, {}) is not finite or beyond 1e6 m", p.x(), p.y(), p.z()));
    }
    const Eigen::Vector3i k = KeyOf(p);
    lo = lo.cwiseMin(k);
    hi = hi.cwiseMax(k);
  }
  lo_ = lo;
  dims_ = hi - lo + Eigen::Vector3i::Ones();
  const double cells = static_cast<double>(dims_.x()) * dims_.y() * dims_.z();
  if (cells > kMaxCloudCells) {
    throw ParameterError(fmt::format("point cloud spans {:.3g} voxels at {} m, more than {:.0e}",
                                     cells, res_, kMaxCloudCells));
  }
  proximity_.assign(static_cast<size_t>(cells), kMaxProximity);
  for (const Vec3& p : points_W) {
    auto& c = proximity_[Index(KeyOf(p) - lo_)];
    count_ += c != 0 ? 1 : 0;
    c = 0;
  }
  // The chessboard distance transform: two raster passes of the 26-neighbourhood with unit
  // weights are exact for this metric (Rosenfeld and Pfaltz, 1966). The forward pass takes the
  // 13 neighbours before a cell in x-fastest order, the backward pass the 13 after it.
  const Eigen::Vector3i n = dims_;
  std::vector<Eigen::Vector3i> before;  // the 13 neighbours before a cell, as offsets
  for (int dz = -1; dz <= 0; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dz < 0 || dy < 0 || (dy == 0 && dx < 0)) before.emplace_back(dx, dy, dz);
      }
    }
  }
  auto pass = [&](int sign) {
    std::ptrdiff_t offset[13];
    for (size_t k = 0; k < before.size(); ++k) {
      const Eigen::Vector3i o = sign * before[k];
      offset[k] = (static_cast<std::ptrdiff_t>(o.z()) * n.y() + o.y()) * n.x() + o.x();
    }
    for (int zi = 0; zi < n.z(); ++zi) {
      const int z = sign > 0 ? zi : n.z() - 1 - zi;
      for (int yi = 0; yi < n.y(); ++yi) {
        const int y = sign > 0 ? yi : n.y() - 1 - yi;
        for (int xi = 0; xi < n.x(); ++xi) {
          const int x = sign > 0 ? xi : n.x() - 1 - xi;
          const size_t at = Index({x, y, z});
          if (proximity_[at] == 0) continue;
          int best = proximity_[at];
          // Away from the lattice's faces every neighbour exists: no bounds tests.
          const bool inside =
              x > 0 && y > 0 && z > 0 && x + 1 < n.x() && y + 1 < n.y() && z + 1 < n.z();
          for (size_t k = 0; k < before.size(); ++k) {
            if (!inside) {
              const Eigen::Vector3i q = Eigen::Vector3i(x, y, z) + sign * before[k];
              if ((q.array() < 0).any() || (q.array() >= n.array()).any()) continue;
            }
            best = std::min(
                best,
                proximity_[static_cast<size_t>(static_cast<std::ptrdiff_t>(at) + offset[k])] + 1);
          }
          proximity_[at] = static_cast<std::uint8_t>(std::min(best, kMaxProximity));
        }
      }
    }
  };
  pass(1);
  pass(-1);
  box_.min_W = lo_.cast<double>() * res_;
  box_.max_W = (lo_ + dims_).cast<double>() * res_;
}

Eigen::Vector3i VoxelSet::KeyOf(const Vec3& p_W) const {
  Eigen::Vector3i k;
  for (int i = 0; i < 3; ++i) k[i] = FloorToInt(p_W[i] / res_);
  return k;
}

int VoxelSet::Proximity(const Eigen::Vector3i& key) const {
  const Eigen::Vector3i k = key - lo_;
  if ((k.array() < 0).any() || (k.array() >= dims_.array()).any()) return kMaxProximity;
  return proximity_[Index(k)];
}

bool VoxelSet::Occupied(const Eigen::Vector3i& key) const { return Proximity(key) == 0; }

std::optional<double> VoxelSet::Raycast(const Vec3& o, const Vec3& d, double max_range) const {
  const double t = FirstHit(o, d, max_range);
  if (t < kInf) return t;
  return std::nullopt;
}

double VoxelSet::FirstHit(const Vec3& o, const Vec3& d, double max_range) const {
  if (count_ == 0) return kInf;
  // Clip the ray to the grid's box.
  double t0 = 0.0, t1 = max_range;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < box_.min_W[i] || o[i] > box_.max_W[i]) return kInf;
      continue;
    }
    double ta = (box_.min_W[i] - o[i]) / d[i], tb = (box_.max_W[i] - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  // Multiplications by the inverses: a division per face costs as much as the rest of a step.
  const Vec3 inv_d = d.cwiseInverse();
  const double inv_res = 1.0 / res_;
  int step[3];
  const std::ptrdiff_t stride[3] = {1, dims_.x(),
                                    static_cast<std::ptrdiff_t>(dims_.x()) * dims_.y()};
  for (int i = 0; i < 3; ++i) step[i] = std::abs(d[i]) < 1e-12 ? 0 : (d[i] > 0 ? 1 : -1);
  // The cell on the lattice's box where the ray enters (rounding may put the entry point a hair
  // outside).
  Eigen::Vector3i key =
      (KeyOf(o + d * t0) - lo_).cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  double t = t0;
  for (;;) {
    // Amanatides-Woo traversal from the cell `key`, entered at t.
    double t_max[3], t_delta[3];
    for (int i = 0; i < 3; ++i) {
      if (step[i] == 0) {
        t_max[i] = t_delta[i] = kInf;
        continue;
      }
      const int face = lo_[i] + key[i] + (step[i] > 0 ? 1 : 0);
      t_max[i] = (face * res_ - o[i]) * inv_d[i];
      t_delta[i] = step[i] * res_ * inv_d[i];
    }
    std::ptrdiff_t idx = static_cast<std::ptrdiff_t>(Index(key));
    for (;;) {
      const int c = proximity_[static_cast<size_t>(idx)];
      if (c == 0) return t;
      if (c >= kLeapCells) break;
      int axis = t_max[1] < t_max[0] ? 1 : 0;
      axis = t_max[2] < t_max[axis] ? 2 : axis;
      t = t_max[axis];
      if (t > t1) return kInf;
      key[axis] += step[axis];
      if (key[axis] < 0 || key[axis] >= dims_[axis]) return kInf;
      idx += step[axis] * stride[axis];
      t_max[axis] += t_delta[axis];
    }
    // Every cell within c - 1 of `key` is empty: leave that cube through its first face on the
    // ray, into the cell beyond it.
    const int c = proximity_[static_cast<size_t>(idx)];
    double t_exit = kInf;
    int axis = 0;
    for (int i = 0; i < 3; ++i) {
      if (step[i] == 0) continue;
      const int face = lo_[i] + key[i] + (step[i] > 0 ? c : 1 - c);
      const double ti = (face * res_ - o[i]) * inv_d[i];
      if (ti < t_exit) t_exit = ti, axis = i;
    }
    if (t_exit > t1) return kInf;
    for (int i = 0; i < 3; ++i) {
      // Inside the cube on the other axes (the clamp absorbs rounding), so truncation is floor.
      const int at = static_cast<int>((o[i] + d[i] * t_exit) * inv_res - box_.min_W[i] * inv_res);
      key[i] =
          i == axis ? key[i] + step[i] * c : std::clamp(at, key[i] - (c - 1), key[i] + (c - 1));
      if (key[i] < 0 || key[i] >= dims_[i]) return kInf;
    }
    t = t_exit;
  }
}

double VoxelSet::Distance(const Vec3& p, double max_m) const {
  if (count_ == 0 || AabbDistance(box_, p) >= max_m) return max_m;
  const Eigen::Vector3i lo = KeyOf(p - Vec3::Constant(max_m));
  const Eigen::Vector3i hi = KeyOf(p + Vec3::Constant(max_m));
  double best = max_m;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i k(x, y, z);
        if (!Occupied(k)) continue;
        Aabb cell{k.cast<double>() * res_, (k + Eigen::Vector3i::Ones()).cast<double>() * res_};
        best = std::min(best, AabbDistance(cell, p));
      }
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
World::World(WorldSpec spec) : spec_(std::move(spec)) {
  spec_.Validate();
  auto add_box = [&](const Box& b) {
    OrientedBox ob;
    ob.center_W = b.center_W;
    ob.half_m = 0.5 * b.size_m;
    ob.c = std::cos(b.yaw_rad);
    ob.s = std::sin(b.yaw_rad);
    const double ex = std::abs(ob.c) * ob.half_m.x() + std::abs(ob.s) * ob.half_m.y();
    const double ey = std::abs(ob.s) * ob.half_m.x() + std::abs(ob.c) * ob.half_m.y();
    ob.aabb.min_W = b.center_W - Vec3(ex, ey, ob.half_m.z());
    ob.aabb.max_W = b.center_W + Vec3(ex, ey, ob.half_m.z());
    boxes_.push_back(ob);
  };
  for (const Box& b : spec_.boxes) add_box(b);
  user_boxes_ = boxes_.size();
  if (spec_.enclosed) {
    // Slabs just outside the bounds, so every voxel inside stays observable free space.
    const double T = kEnclosureThickness_m;
    const Vec3 lo = spec_.bounds.min_W - Vec3::Constant(T),
               hi = spec_.bounds.max_W + Vec3::Constant(T);
    const Vec3 c = 0.5 * (lo + hi), s = hi - lo;
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        Box b;
        b.size_m = s;
        b.size_m[axis] = T;
        b.center_W = c;
        b.center_W[axis] =
            side == 0 ? spec_.bounds.min_W[axis] - 0.5 * T : spec_.bounds.max_W[axis] + 0.5 * T;
        add_box(b);
      }
    }
  }
  cylinders_ = spec_.cylinders;
  for (const Cylinder& c : cylinders_) {
    const Vec3 e(c.radius_m, c.radius_m, 0.5 * c.height_m);
    cylinder_aabbs_.push_back(Aabb{c.center_W - e, c.center_W + e});
  }
  cloud_ = VoxelSet(spec_.points_W, spec_.point_resolution_m);
  triangles_ = std::make_shared<const TriangleScene>(spec_.meshes);
  const auto check_clear = [this](const Vec3& p_W, const std::string& what) {
    const double d = Distance(p_W, spec_.start_clearance_m);
    if (d < spec_.start_clearance_m) {
      throw ParameterError(
          fmt::format("{} ({}, {}, {}) is {:.3f} m from an obstacle, closer than {} m", what,
                      p_W.x(), p_W.y(), p_W.z(), d, spec_.start_clearance_m));
    }
  };
  check_clear(spec_.start_p_W, "world.start.position");
  for (size_t i = 0; i < spec_.starts.size(); ++i) {
    check_clear(spec_.starts[i].p_W, fmt::format("world.starts[{}].position", i));
  }
}

size_t World::ObstacleCount() const {
  return spec_.boxes.size() + spec_.cylinders.size() + (cloud_.empty() ? 0 : 1) +
         spec_.meshes.size();
}

double World::RayBox(const OrientedBox& b, const Vec3& o, const Vec3& d, double max) {
  const Vec3 r = o - b.center_W;
  const Vec3 lo(b.c * r.x() + b.s * r.y(), -b.s * r.x() + b.c * r.y(), r.z());
  const Vec3 ld(b.c * d.x() + b.s * d.y(), -b.s * d.x() + b.c * d.y(), d.z());
  double t0 = 0.0, t1 = max;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < 1e-15) {
      if (std::abs(lo[i]) > b.half_m[i]) return kInf;
      continue;
    }
    const double inv = 1.0 / ld[i];
    double ta = (-b.half_m[i] - lo[i]) * inv, tb = (b.half_m[i] - lo[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0;
}

double World::RayCylinder(const Cylinder& c, const Vec3& o, const Vec3& d, double max) {
  const Vec3 r = o - c.center_W;
  const double h = 0.5 * c.height_m, rr = c.radius_m * c.radius_m;
  const double radial0 = r.x() * r.x() + r.y() * r.y() - rr;
  if (radial0 <= 0.0 && std::abs(r.z()) <= h) return 0.0;
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2.0 * (r.x() * d.x() + r.y() * d.y());
    const double disc = b * b - 4.0 * a * radial0;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / (2.0 * a);
      if (t >= 0.0 && std::abs(r.z() + t * d.z()) <= h) best = t;
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (double zc : {-h, h}) {
      const double t = (zc - r.z()) / d.z();
      if (t < 0.0 || t >= best) continue;
      const double x = r.x() + t * d.x(), y = r.y() + t * d.y();
      if (x * x + y * y <= rr) best = t;
    }
  }
  return best <= max ? best : kInf;
}

double World::BoxDistance(const OrientedBox& b, const Vec3& p) {
  const Vec3 r = p - b.center_W;
  const Vec3 l(std::abs(b.c * r.x() + b.s * r.y()), std::abs(-b.s * r.x() + b.c * r.y()),
               std::abs(r.z()));
  return (l - b.half_m).cwiseMax(0.0).norm();
}

double World::CylinderDistance(const Cylinder& c, const Vec3& p) {
  const Vec3 r = p - c.center_W;
  const double dr = std::max(0.0, std::hypot(r.x(), r.y()) - c.radius_m);
  const double dz = std::max(0.0, std::abs(r.z()) - 0.5 * c.height_m);
  return std::hypot(dr, dz);
}

double World::EnclosureHit(const Vec3& o, const Vec3& d, double max) const {
  const Aabb& b = spec_.bounds;
  double t_exit = max;
  // A wall whose gap is past t_exit * d (with a margin over the product's and the quotient's
  // rounding) cannot lower t_exit: its division is skipped, the result unchanged.
  constexpr double kSafe = 1.0 + 1e-9;
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 1e-15) {
      const double gap = b.max_W[i] - o[i];
      if (gap <= kSafe * t_exit * d[i]) t_exit = std::min(t_exit, gap / d[i]);
    }
    if (d[i] < -1e-15) {
      const double gap = b.min_W[i] - o[i];
      if (gap >= kSafe * t_exit * d[i]) t_exit = std::min(t_exit, gap / d[i]);
    }
  }
  return t_exit < max ? std::max(0.0, t_exit) : kInf;
}

std::optional<double> World::Raycast(const Vec3& o, const Vec3& d, double max_range) const {
  double best = kInf;
  for (const auto& b : boxes_) best = std::min(best, RayBox(b, o, d, std::min(max_range, best)));
  for (const auto& c : cylinders_) {
    best = std::min(best, RayCylinder(c, o, d, std::min(max_range, best)));
  }
  best = std::min(best, cloud_.FirstHit(o, d, std::min(max_range, best)));
  best = std::min(best, triangles_->FirstHit(o, d, std::min(max_range, best)));
  if (best <= max_range) return best;
  return std::nullopt;
}

double World::Distance(const Vec3& p, double max_m) const {
  double best = max_m;
  for (const auto& b : boxes_) {
    if (AabbDistance(b.aabb, p) < best) best = std::min(best, BoxDistance(b, p));
  }
  for (size_t i = 0; i < cylinders_.size(); ++i) {
    if (AabbDistance(cylinder_aabbs_[i], p) < best)
      best = std::min(best, CylinderDistance(cylinders_[i], p));
  }
  best = std::min(best, cloud_.Distance(p, best));
  return std::min(best, triangles_->Distance(p, best));
}

World::Local World::Near(const Vec3& p, double radius) const {
  Local l;
  l.world_ = this;
  l.enclosure_ = spec_.enclosed && spec_.bounds.Contains(p);
  const size_t n = l.enclosure_ ? user_boxes_ : boxes_.size();
  for (size_t i = 0; i < n; ++i) {
    if (AabbSphere(boxes_[i].aabb, p, radius)) l.boxes_.push_back(static_cast<int>(i));
  }
  for (size_t i = 0; i < cylinders_.size(); ++i) {
    if (AabbSphere(cylinder_aabbs_[i], p, radius)) l.cylinders_.push_back(static_cast<int>(i));
  }
  return l;
}

World::Local World::InFrustum(const Vec3& p, const Mat3& R, double hfov, double vfov,
                              double range) const {
  // Outward normals of the four side planes through the apex (a little wider than the view).
  const double h = 0.5 * hfov + 0.02, v = 0.5 * vfov + 0.02;
  const Vec3 x = R.col(0), y = R.col(1), z = R.col(2);
  const Vec3 normals[4] = {
      (-std::sin(h) * x + std::cos(h) * y), (-std::sin(h) * x - std::cos(h) * y),
      (-std::sin(v) * x + std::cos(v) * z), (-std::sin(v) * x - std::cos(v) * z)};
  auto outside = [&](const Aabb& b) {
    for (const Vec3& n : normals) {
      // The box corner farthest against the normal: if even it is outside, the whole box is.
      Vec3 q;
      for (int i = 0; i < 3; ++i) q[i] = n[i] > 0.0 ? b.min_W[i] : b.max_W[i];
      if (n.dot(q - p) > 0.0) return true;
    }
    return false;
  };
  Local l;
  l.world_ = this;
  l.enclosure_ = spec_.enclosed && spec_.bounds.Contains(p);
  const size_t n = l.enclosure_ ? user_boxes_ : boxes_.size();
  for (size_t i = 0; i < n; ++i) {
    if (AabbSphere(boxes_[i].aabb, p, range) && !outside(boxes_[i].aabb))
      l.boxes_.push_back(static_cast<int>(i));
  }
  for (size_t i = 0; i < cylinders_.size(); ++i) {
    if (AabbSphere(cylinder_aabbs_[i], p, range) && !outside(cylinder_aabbs_[i])) {
      l.cylinders_.push_back(static_cast<int>(i));
    }
  }
  return l;
}

void World::Local::CullToImage(const Vec3& p_WC, const Mat3& R_WC, double focal_px, int width,
                               int height) {
  // A box in front of the camera projects inside the bounding rectangle of its corners'
  // projections (the projection of a convex set is the hull of its vertices'); a pixel's
  // centre ray can hit it only there. A box reaching behind the camera may cover any pixel.
  auto rect = [&](const Aabb& b) {
    const PixelRect all{0, width - 1, 0, height - 1};
    double u_min = kInf, u_max = -kInf, v_min = kInf, v_max = -kInf;
    for (int k = 0; k < 8; ++k) {
      const Vec3 q((k & 1) ? b.max_W.x() : b.min_W.x(), (k & 2) ? b.max_W.y() : b.min_W.y(),
                   (k & 4) ? b.max_W.z() : b.min_W.z());
      const Vec3 q_C = R_WC.transpose() * (q - p_WC);
      if (q_C.x() < 1e-3) return all;
      const double u = 0.5 * width - focal_px * q_C.y() / q_C.x() - 0.5;
      const double v = 0.5 * height - focal_px * q_C.z() / q_C.x() - 0.5;
      u_min = std::min(u_min, u), u_max = std::max(u_max, u);
      v_min = std::min(v_min, v), v_max = std::max(v_max, v);
    }
    // A pixel of margin against rounding.
    auto lo = [](double x, int n) {
      return static_cast<int>(std::clamp(std::floor(x) - 1.0, -1.0, static_cast<double>(n)));
    };
    auto hi = [](double x, int n) {
      return static_cast<int>(std::clamp(std::ceil(x) + 1.0, -1.0, static_cast<double>(n)));
    };
    return PixelRect{lo(u_min, width), hi(u_max, width), lo(v_min, height), hi(v_max, height)};
  };
  box_rects_.clear();
  cylinder_rects_.clear();
  for (int i : boxes_) box_rects_.push_back(rect(world_->boxes_[static_cast<size_t>(i)].aabb));
  for (int i : cylinders_)
    cylinder_rects_.push_back(rect(world_->cylinder_aabbs_[static_cast<size_t>(i)]));
  row_items_.clear();
  row_begin_.assign(static_cast<size_t>(height) + 1, 0);
  for (int v = 0; v < height; ++v) {
    row_begin_[static_cast<size_t>(v)] = static_cast<int>(row_items_.size());
    for (size_t k = 0; k < boxes_.size(); ++k) {
      const PixelRect& r = box_rects_[k];
      if (r.u0 <= r.u1 && v >= r.v0 && v <= r.v1) row_items_.push_back({r.u0, r.u1, boxes_[k]});
    }
    for (size_t k = 0; k < cylinders_.size(); ++k) {
      const PixelRect& r = cylinder_rects_[k];
      if (r.u0 <= r.u1 && v >= r.v0 && v <= r.v1) {
        row_items_.push_back({r.u0, r.u1, -1 - cylinders_[k]});
      }
    }
  }
  row_begin_[static_cast<size_t>(height)] = static_cast<int>(row_items_.size());
}

double World::Local::RaycastPixel(const Vec3& o, const Vec3& d, double max_range, int u,
                                  int v) const {
  if (box_rects_.size() != boxes_.size() || cylinder_rects_.size() != cylinders_.size() || v < 0 ||
      static_cast<size_t>(v) + 1 >= row_begin_.size()) {
    return Raycast(o, d, max_range).value_or(kInf);
  }
  // Misses are +inf (a std::optional<double> return costs a store-forwarding stall per call).
  double best = enclosure_ ? world_->EnclosureHit(o, d, max_range) : kInf;
  // The nearest hit is the least over the obstacles, whatever order they are tried in.
  const int end = row_begin_[static_cast<size_t>(v) + 1];
  for (int k = row_begin_[static_cast<size_t>(v)]; k < end; ++k) {
    const RowItem& it = row_items_[static_cast<size_t>(k)];
    if (u < it.u0 || u > it.u1) continue;
    const double limit = std::min(max_range, best);
    best = std::min(best, it.index >= 0
                              ? RayBox(world_->boxes_[static_cast<size_t>(it.index)], o, d, limit)
                              : RayCylinder(world_->cylinders_[static_cast<size_t>(-1 - it.index)],
                                            o, d, limit));
  }
  best = std::min(best, world_->cloud_.FirstHit(o, d, std::min(max_range, best)));
  best = std::min(best, world_->triangles_->FirstHit(o, d, std::min(max_range, best)));
  return best <= max_range ? best : kInf;
}

std::optional<double> World::Local::Raycast(const Vec3& o, const Vec3& d, double max_range) const {
  double best = enclosure_ ? world_->EnclosureHit(o, d, max_range) : kInf;
  for (int i : boxes_) {
    best = std::min(
        best, RayBox(world_->boxes_[static_cast<size_t>(i)], o, d, std::min(max_range, best)));
  }
  for (int i : cylinders_) {
    best = std::min(best, RayCylinder(world_->cylinders_[static_cast<size_t>(i)], o, d,
                                      std::min(max_range, best)));
  }
  best = std::min(best, world_->cloud_.FirstHit(o, d, std::min(max_range, best)));
  best = std::min(best, world_->triangles_->FirstHit(o, d, std::min(max_range, best)));
  if (best <= max_range) return best;
  return std::nullopt;
}

}  // namespace eaae
