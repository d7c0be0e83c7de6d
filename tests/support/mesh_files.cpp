#include "support/mesh_files.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace eaae::test {

TriangleMesh BoxTriangles(const Box& box) {
  TriangleMesh m;
  m.source = "box";
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  for (int k = 0; k < 8; ++k) {
    const Vec3 l(((k & 1) ? 0.5 : -0.5) * box.size_m.x(), ((k & 2) ? 0.5 : -0.5) * box.size_m.y(),
                 ((k & 4) ? 0.5 : -0.5) * box.size_m.z());
    m.vertices_W.push_back(box.center_W +
                           Vec3(c * l.x() - s * l.y(), s * l.x() + c * l.y(), l.z()));
  }
  // Corner k has bit 0 for +x, bit 1 for +y, bit 2 for +z.
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh Merged(const std::vector<TriangleMesh>& meshes) {
  TriangleMesh out;
  out.source = "merged";
  for (const TriangleMesh& m : meshes) {
    const int base = static_cast<int>(out.vertices_W.size());
    out.vertices_W.insert(out.vertices_W.end(), m.vertices_W.begin(), m.vertices_W.end());
    for (const auto& t : m.triangles) out.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
  return out;
}

TriangleMesh Moved(TriangleMesh mesh, const Mat3& R, const Vec3& t) {
  for (Vec3& v : mesh.vertices_W) v = R * v + t;
  return mesh;
}

namespace {

std::ofstream Open(const std::string& path, bool binary = false) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, binary ? std::ios::binary : std::ios::out);
  if (!out) throw std::runtime_error("cannot write " + path);
  return out;
}

Vec3 Normal(const TriangleMesh& m, const Eigen::Vector3i& t) {
  const Vec3& a = m.vertices_W[static_cast<size_t>(t[0])];
  return (m.vertices_W[static_cast<size_t>(t[1])] - a)
      .cross(m.vertices_W[static_cast<size_t>(t[2])] - a)
      .normalized();
}

}  // namespace

void WriteBinaryStl(const std::string& path, const TriangleMesh& mesh, const std::string& header) {
  std::ofstream out = Open(path, true);
  char h[80] = {};
  std::memcpy(h, header.data(), std::min<size_t>(header.size(), sizeof h));
  out.write(h, sizeof h);
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : mesh.triangles) {
    float f[12];
    const Vec3 nrm = Normal(mesh, t);
    for (int k = 0; k < 3; ++k) f[k] = static_cast<float>(nrm[k]);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k)
        f[3 + 3 * v + k] = static_cast<float>(mesh.vertices_W[static_cast<size_t>(t[v])][k]);
    out.write(reinterpret_cast<const char*>(f), sizeof f);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

void WriteAsciiStl(const std::string& path, const TriangleMesh& mesh) {
  std::ofstream out = Open(path);
  out << "solid test\n";
  for (const auto& t : mesh.triangles) {
    const Vec3 n = Normal(mesh, t);
    out << fmt::format("facet normal {} {} {}\n outer loop\n", n.x(), n.y(), n.z());
    for (int v = 0; v < 3; ++v) {
      const Vec3& p = mesh.vertices_W[static_cast<size_t>(t[v])];
      out << fmt::format("  vertex {:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
    }
    out << " endloop\nendfacet\n";
  }
  out << "endsolid test\n";
}

void WriteObj(const std::string& path, const TriangleMesh& mesh) {
  std::ofstream out = Open(path);
  out << "# eaae test\no test\n";
  for (const Vec3& p : mesh.vertices_W)
    out << fmt::format("v {:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
  for (const auto& t : mesh.triangles)
    out << fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
}

void WriteAsciiPly(const std::string& path, const TriangleMesh& mesh) {
  std::ofstream out = Open(path);
  out << fmt::format(
      "ply\nformat ascii 1.0\nelement vertex {}\nproperty double x\nproperty double y\n"
      "property double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
      mesh.vertices_W.size(), mesh.triangles.size());
  for (const Vec3& p : mesh.vertices_W)
    out << fmt::format("{:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
  for (const auto& t : mesh.triangles) out << fmt::format("3 {} {} {}\n", t[0], t[1], t[2]);
}

namespace {

template <typename T>
void Put(std::ofstream& out, T value, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  out.write(b, sizeof(T));
}

}  // namespace

void WriteBinaryPly(const std::string& path, const TriangleMesh& mesh, bool big_endian) {
  std::ofstream out = Open(path, true);
  out << fmt::format(
      "ply\nformat {} 1.0\ncomment eaae test\nelement vertex {}\nproperty float x\n"
      "property float y\nproperty float z\nproperty float nx\nelement face {}\n"
      "property list uchar int vertex_indices\nend_header\n",
      big_endian ? "binary_big_endian" : "binary_little_endian", mesh.vertices_W.size(),
      mesh.triangles.size());
  for (const Vec3& p : mesh.vertices_W) {
    for (int k = 0; k < 3; ++k) Put(out, static_cast<float>(p[k]), big_endian);
    Put(out, 0.0f, big_endian);
  }
  for (const auto& t : mesh.triangles) {
    Put(out, std::uint8_t{3}, big_endian);
    for (int k = 0; k < 3; ++k) Put(out, static_cast<std::int32_t>(t[k]), big_endian);
  }
}

void WriteCollada(const std::string& path, const TriangleMesh& mesh, double unit_m,
                  const std::string& up_axis) {
  std::string positions, indices;
  for (const Vec3& p0 : mesh.vertices_W) {
    // The file's numbers are in its units; a Y_UP file holds (x, z, -y) of the Z_UP solid.
    const Vec3 p = p0 / unit_m;
    const Vec3 q = up_axis == "Y_UP" ? Vec3(p.x(), p.z(), -p.y()) : p;
    positions += fmt::format("{:.17g} {:.17g} {:.17g} ", q.x(), q.y(), q.z());
  }
  for (const auto& t : mesh.triangles) indices += fmt::format("{} {} {} ", t[0], t[1], t[2]);
  std::ofstream out = Open(path);
  out << fmt::format(R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter="{unit}"/><up_axis>{up}</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="g-pos"><float_array id="g-pos-array" count="{nf}">{pos}</float_array>
        <technique_common><accessor source="#g-pos-array" count="{nv}" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="g-vtx"><input semantic="POSITION" source="#g-pos"/></vertices>
      <triangles count="{nt}"><input semantic="VERTEX" source="#g-vtx" offset="0"/><p>{idx}</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s" name="s">
    <node id="n" name="n"><instance_geometry url="#g"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)",
                     fmt::arg("unit", unit_m), fmt::arg("up", up_axis),
                     fmt::arg("nf", 3 * mesh.vertices_W.size()), fmt::arg("pos", positions),
                     fmt::arg("nv", mesh.vertices_W.size()), fmt::arg("nt", mesh.triangles.size()),
                     fmt::arg("idx", indices));
}

}  // namespace eaae::test
