#include "eaae/world/triangle_scene.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection, 5.1.5: the
// Voronoi region of p among the vertices, edges and face).
Vec3 ClosestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return a;  // degenerate: a vertex is as good as any
  return a + ab * (vb / denom) + ac * (vc / denom);
}

void ThrowOnDeviceError(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE) {
    throw ParameterError(fmt::format("Embree failed to {} (error {})", what, static_cast<int>(e)));
  }
}

}  // namespace

Aabb TriangleMesh::Bounds() const {
  Aabb b;
  if (vertices_W.empty()) return b;
  b.min_W = b.max_W = vertices_W.front();
  for (const Vec3& v : vertices_W) {
    b.min_W = b.min_W.cwiseMin(v);
    b.max_W = b.max_W.cwiseMax(v);
  }
  return b;
}

struct TriangleScene::Impl {
  RTCDevice device{nullptr};
  RTCScene scene{nullptr};
  // Double copies for the exact hit distance and the distance queries (Embree keeps floats).
  std::vector<Vec3> vertices_W;
  std::vector<Eigen::Vector3i> triangles;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

namespace {

struct DistanceQuery {
  const std::vector<Vec3>* vertices_W;
  const std::vector<Eigen::Vector3i>* triangles;
  Vec3 p_W;
  double best_m;
};

bool NearestTriangle(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<DistanceQuery*>(args->userPtr);
  const Eigen::Vector3i& t = (*q->triangles)[args->primID];
  const auto& v = *q->vertices_W;
  const double d = (ClosestOnTriangle(q->p_W, v[static_cast<size_t>(t[0])],
                                      v[static_cast<size_t>(t[1])], v[static_cast<size_t>(t[2])]) -
                    q->p_W)
                       .norm();
  if (d < q->best_m) {
    q->best_m = d;
    // Rounded up to the float the query holds, so no nearer triangle is culled.
    args->query->radius = std::nextafter(static_cast<float>(d), std::numeric_limits<float>::max());
    return true;
  }
  return false;
}

}  // namespace

TriangleScene::TriangleScene(const std::vector<TriangleMesh>& meshes)
    : impl_(std::make_unique<Impl>()) {
  size_t total = 0;
  for (const TriangleMesh& m : meshes) total += m.triangles.size();
  if (total > kMaxWorldTriangles) {
    throw ParameterError(fmt::format("the world's meshes hold {} triangles, more than {}", total,
                                     kMaxWorldTriangles));
  }
  for (const TriangleMesh& m : meshes) {
    const auto n = static_cast<int>(m.vertices_W.size());
    const int base = static_cast<int>(impl_->vertices_W.size());
    for (size_t i = 0; i < m.vertices_W.size(); ++i) {
      const Vec3& v = m.vertices_W[i];
      if (!v.allFinite() || v.cwiseAbs().maxCoeff() > 1e6) {
        throw ParameterError(fmt::format("{}: vertex {} ({}, {}, {}) is not finite or beyond 1e6 m",
                                         m.source, i, v.x(), v.y(), v.z()));
      }
      impl_->vertices_W.push_back(v);
    }
    for (size_t i = 0; i < m.triangles.size(); ++i) {
      const Eigen::Vector3i& t = m.triangles[i];
      if ((t.array() < 0).any() || (t.array() >= n).any()) {
        throw ParameterError(fmt::format("{}: triangle {} indexes vertex {} of {}", m.source, i,
                                         (t.array() < 0).any() ? t.minCoeff() : t.maxCoeff(), n));
      }
      impl_->triangles.push_back(t + Eigen::Vector3i::Constant(base));
    }
  }
  triangles_ = impl_->triangles.size();
  if (triangles_ == 0) return;
  box_.min_W = box_.max_W = impl_->vertices_W.front();
  for (const Vec3& v : impl_->vertices_W) {
    box_.min_W = box_.min_W.cwiseMin(v);
    box_.max_W = box_.max_W.cwiseMax(v);
  }
  impl_->device = rtcNewDevice(nullptr);
  if (impl_->device == nullptr) throw ParameterError("Embree could not create a device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb =
      static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                  3 * sizeof(float), impl_->vertices_W.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles_));
  ThrowOnDeviceError(impl_->device, "allocate the mesh buffers");
  for (size_t i = 0; i < impl_->vertices_W.size(); ++i) {
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(impl_->vertices_W[i][k]);
  }
  for (size_t i = 0; i < triangles_; ++i) {
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(impl_->triangles[i][k]);
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(impl_->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(impl_->scene);
  ThrowOnDeviceError(impl_->device, "build the triangle BVH");
}

TriangleScene::~TriangleScene() = default;

double TriangleScene::FirstHit(const Vec3& o, const Vec3& d, double max_range_m) const {
  if (triangles_ == 0) return kInf;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  // A little past the range: the exact distance below decides.
  rh.ray.tfar = static_cast<float>(max_range_m * (1.0 + 1e-5) + 1e-5);
  rh.ray.mask = ~0u;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return kInf;
  // The hit triangle's plane, in double: the range as exact as the primitive shapes'.
  const Eigen::Vector3i& t = impl_->triangles[rh.hit.primID];
  const Vec3& a = impl_->vertices_W[static_cast<size_t>(t[0])];
  const Vec3 n = (impl_->vertices_W[static_cast<size_t>(t[1])] - a)
                     .cross(impl_->vertices_W[static_cast<size_t>(t[2])] - a);
  const double nd = n.dot(d);
  double range = static_cast<double>(rh.ray.tfar);
  if (std::abs(nd) > 1e-12 * n.norm()) {
    const double exact = n.dot(a - o) / nd;
    // Trust it only where it agrees with Embree's float answer (grazing rays excepted).
    if (std::abs(exact - range) < 1e-3 + 1e-5 * range) range = exact;
  }
  range = std::max(range, 0.0);
  return range <= max_range_m ? range : kInf;
}

double TriangleScene::Distance(const Vec3& p, double max_m) const {
  if (triangles_ == 0) return max_m;
  const Vec3 q = (box_.min_W - p).cwiseMax(p - box_.max_W).cwiseMax(0.0);
  if (q.norm() >= max_m) return max_m;
  DistanceQuery dq{&impl_->vertices_W, &impl_->triangles, p, max_m};
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = std::nextafter(static_cast<float>(max_m), std::numeric_limits<float>::max());
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, NearestTriangle, &dq);
  return std::min(dq.best_m, max_m);
}

}  // namespace eaae
