// Reading a large mesh (a wavy 500 x 500 grid, 500k triangles) with eaae's own readers against
// assimp in this process, for each format; and COLLADA through the bounded importer child
// against assimp in this process (what the child costs).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "eaae/io/mesh_io.hpp"

namespace eaae {
namespace {

namespace fs = std::filesystem;

constexpr int kCells = 500;              // a side; 2 triangles a cell
constexpr int kDaeCells = 100;           // COLLADA is slower to read: a smaller grid
constexpr double kWaveAmplitudeM = 0.2;  // so that no two rows lie in one plane
constexpr double kCellM = 0.01;

TriangleMesh Grid(int cells) {
  TriangleMesh m;
  for (int i = 0; i <= cells; ++i) {
    for (int j = 0; j <= cells; ++j) {
      m.vertices_W.emplace_back(kCellM * i, kCellM * j,
                                kWaveAmplitudeM * std::sin(0.1 * i) * std::cos(0.1 * j));
    }
  }
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const int a = i * (cells + 1) + j, b = a + 1, c = a + cells + 1, d = c + 1;
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c);
    }
  }
  return m;
}

const Vec3& V(const TriangleMesh& m, const Eigen::Vector3i& t, int k) {
  return m.vertices_W[static_cast<size_t>(t[k])];
}

void WriteFiles(const fs::path& dir) {
  const TriangleMesh m = Grid(kCells);
  {
    std::ofstream out(dir / "grid.stl", std::ios::binary);
    char header[80] = "eaae bench";
    out.write(header, sizeof header);
    const auto n = static_cast<std::uint32_t>(m.triangles.size());
    out.write(reinterpret_cast<const char*>(&n), sizeof n);
    for (const auto& t : m.triangles) {
      float f[12] = {0, 0, 1};
      for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k) f[3 + 3 * v + k] = static_cast<float>(V(m, t, v)[k]);
      out.write(reinterpret_cast<const char*>(f), sizeof f);
      const std::uint16_t attribute = 0;
      out.write(reinterpret_cast<const char*>(&attribute), sizeof attribute);
    }
  }
  {
    std::ofstream out(dir / "grid_ascii.stl");
    out << "solid grid\n";
    for (const auto& t : m.triangles) {
      out << "facet normal 0 0 1\n outer loop\n";
      for (int v = 0; v < 3; ++v) {
        const Vec3& p = V(m, t, v);
        out << fmt::format("  vertex {:.7g} {:.7g} {:.7g}\n", p.x(), p.y(), p.z());
      }
      out << " endloop\nendfacet\n";
    }
    out << "endsolid grid\n";
  }
  {
    std::ofstream out(dir / "grid.obj");
    for (const Vec3& p : m.vertices_W)
      out << fmt::format("v {:.9g} {:.9g} {:.9g}\n", p.x(), p.y(), p.z());
    for (const auto& t : m.triangles)
      out << fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  const std::string ply_head = fmt::format(
      "element vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\n"
      "property list uchar int vertex_indices\nend_header\n",
      m.vertices_W.size(), m.triangles.size());
  {
    std::ofstream out(dir / "grid_ascii.ply");
    out << "ply\nformat ascii 1.0\n" << ply_head;
    for (const Vec3& p : m.vertices_W)
      out << fmt::format("{:.9g} {:.9g} {:.9g}\n", p.x(), p.y(), p.z());
    for (const auto& t : m.triangles) out << fmt::format("3 {} {} {}\n", t[0], t[1], t[2]);
  }
  {
    std::ofstream out(dir / "grid.ply", std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\n" << ply_head;
    for (const Vec3& p : m.vertices_W) {
      for (int k = 0; k < 3; ++k) {
        const auto f = static_cast<float>(p[k]);
        out.write(reinterpret_cast<const char*>(&f), sizeof f);
      }
    }
    for (const auto& t : m.triangles) {
      const std::uint8_t three = 3;
      out.write(reinterpret_cast<const char*>(&three), 1);
      out.write(reinterpret_cast<const char*>(t.data()), 3 * sizeof(int));
    }
  }
  {
    const TriangleMesh d = Grid(kDaeCells);
    std::string positions, indices;
    for (const Vec3& p : d.vertices_W)
      positions += fmt::format("{:.9g} {:.9g} {:.9g} ", p.x(), p.y(), p.z());
    for (const auto& t : d.triangles) indices += fmt::format("{} {} {} ", t[0], t[1], t[2]);
    std::ofstream(dir / "grid.dae") << fmt::format(
        R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="m" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="{}">{}</float_array><technique_common>
      <accessor source="#pa" count="{}" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor>
    </technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="{}"><input semantic="VERTEX" source="#v" offset="0"/><p>{}</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node>
  </visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)",
        3 * d.vertices_W.size(), positions, d.vertices_W.size(), d.triangles.size(), indices);
  }
}

const fs::path& Files() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "eaae-bench-meshes-v1";
    if (!fs::exists(d / "grid.dae")) {
      fs::create_directories(d);
      WriteFiles(d);
    }
    return d;
  }();
  return dir;
}

const char* const kFiles[] = {"grid.stl",       "grid_ascii.stl", "grid.obj",
                              "grid_ascii.ply", "grid.ply",       "grid.dae"};

// state.range(0): the file; state.range(1): 0 eaae's LoadMesh, 1 assimp in this process.
void BM_MeshRead(benchmark::State& state) {
  const std::string path = (Files() / kFiles[state.range(0)]).string();
  const bool assimp = state.range(1) == 1;
  state.SetLabel(fmt::format("{} {}", kFiles[state.range(0)], assimp ? "assimp" : "eaae"));
  std::size_t triangles = 0;
  for (auto _ : state) {
    const TriangleMesh m = assimp ? io::detail::ImportWithAssimp(path) : io::LoadMesh(path);
    triangles = m.triangles.size();
    benchmark::DoNotOptimize(m.vertices_W.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(fs::file_size(path)));
}
BENCHMARK(BM_MeshRead)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace eaae
