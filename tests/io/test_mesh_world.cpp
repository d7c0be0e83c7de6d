// Worlds of triangle meshes: the same boxes given as primitives and as mesh files give the same
// depth frames and the same map; each format reads back the same solid; bad files are refused
// with the file named.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/io/mesh_io.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/occupancy_map.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "support/mesh_files.hpp"
#include "support/room_scenes.hpp"

namespace eaae {
namespace {

namespace fs = std::filesystem;

using test::FreshDir;
using test::kRoomHeader;
using test::RoomBoxes;
using test::WriteText;

// The boxes as one binary STL in a frame M, with the transform that puts them back.
WorldSpec StlWorld(const fs::path& dir, const std::string& stl_header) {
  std::vector<TriangleMesh> parts;
  for (const Box& b : RoomBoxes()) parts.push_back(test::BoxTriangles(b));
  const Mat3 R_WM = io::RotationFromRpy(0.2, -0.1, 0.7);
  const Vec3 p_WM(1.0, -0.5, 0.2);
  test::WriteBinaryStl((dir / "boxes.stl").string(),
                       test::Moved(test::Merged(parts), R_WM.transpose(), -R_WM.transpose() * p_WM),
                       stl_header);
  std::string transform;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const double v = r < 3 ? (c < 3 ? R_WM(r, c) : p_WM[r]) : (c == 3 ? 1.0 : 0.0);
      transform += fmt::format("{}{:.17g}", transform.empty() ? "" : ", ", v);
    }
  const std::string yaml =
      std::string(kRoomHeader) + "meshes:\n  - {file: boxes.stl, transform: [" + transform + "]}\n";
  WriteText(dir / "world.yaml", yaml);
  return io::LoadWorldSpec((dir / "world.yaml").string());
}

std::vector<Quat> Attitudes() {
  std::vector<Quat> q;
  for (int k = 0; k < 8; ++k) {
    q.push_back(Quat(Eigen::AngleAxisd(2.0 * M_PI * k / 8.0, Vec3::UnitZ())) *
                Quat(Eigen::AngleAxisd(0.15 * std::sin(k), Vec3::UnitY())));
  }
  return q;
}

TEST(MeshWorld, BinaryStlWithATransformGivesTheBoxesDepthFrames) {
  const fs::path dir = FreshDir("mesh_frames");
  const World boxes(test::RoomWithPrimitiveBoxes());
  // A binary STL whose header begins with "solid", as some exporters write, is still binary.
  const World mesh(StlWorld(dir, "solid exported by a CAD tool"));
  EXPECT_EQ(mesh.TriangleCount(), 36u);
  const DepthCamera cam{CameraParams{}};
  const std::vector<Vec3> poses = {Vec3(0.7, 0.6, 1.0), Vec3(3.2, 2.0, 1.4), Vec3(5.3, 0.7, 0.5),
                                   Vec3(2.9, 3.6, 2.1)};
  int hits = 0;
  for (const Vec3& p : poses) {
    for (const Quat& q : Attitudes()) {
      const std::vector<float> a = cam.RenderDepth(boxes, p, q), b = cam.RenderDepth(mesh, p, q);
      ASSERT_EQ(a.size(), b.size());
      for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(std::isnan(a[i]), std::isnan(b[i])) << "pixel " << i << " at " << p.transpose();
        if (std::isnan(a[i])) continue;
        ASSERT_NEAR(a[i], b[i], 1e-3) << "pixel " << i << " at " << p.transpose();
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, 100000);  // most pixels see a box or the enclosure
  // The distance the collision checks use, against the boxes' exact one (outside them: a
  // mesh is its surface).
  RandomStream rng(5, "points");
  int outside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p(rng.Uniform(0, 6), rng.Uniform(0, 4), rng.Uniform(0, 2.5));
    const double want = boxes.Distance(p, 1.0);
    if (want == 0.0) continue;
    ++outside;
    ASSERT_NEAR(want, mesh.Distance(p, 1.0), 1e-6) << p.transpose();
  }
  EXPECT_GT(outside, 1500);
}

TEST(MeshWorld, BinaryStlWorldGivesTheBoxesMapAfterAScan) {
  const fs::path dir = FreshDir("mesh_map");
  const World boxes(test::RoomWithPrimitiveBoxes()), mesh(StlWorld(dir, "eaae"));
  const std::vector<Vec3> poses = {Vec3(0.7, 0.6, 1.0), Vec3(3.2, 2.0, 1.4), Vec3(5.3, 0.7, 0.5)};
  const test::MapDifference d = test::CompareMaps(*test::ScanMap(boxes, poses, Attitudes()),
                                                  *test::ScanMap(mesh, poses, Attitudes()));
  EXPECT_GT(d.known, 50000);
  EXPECT_EQ(d.differ, 0);
}

TEST(MeshWorld, EveryFormatReadsBackTheSameSolid) {
  const fs::path dir = FreshDir("mesh_formats");
  const TriangleMesh box = test::BoxTriangles(RoomBoxes()[1]);
  test::WriteAsciiStl((dir / "a.stl").string(), box);
  test::WriteBinaryStl((dir / "b.stl").string(), box);
  test::WriteObj((dir / "c.obj").string(), box);
  test::WriteAsciiPly((dir / "d.ply").string(), box);
  test::WriteCollada((dir / "e.dae").string(), box, 1.0, "Z_UP");
  test::WriteCollada((dir / "f.dae").string(), box, 0.01, "Z_UP");  // centimetres
  test::WriteCollada((dir / "g.dae").string(), box, 1.0, "Y_UP");
  const Aabb want = box.Bounds();
  for (const char* name : {"a.stl", "b.stl", "c.obj", "d.ply", "e.dae", "f.dae", "g.dae"}) {
    const TriangleMesh m = io::LoadMesh((dir / name).string());
    EXPECT_EQ(m.triangles.size(), 12u) << name;
    const Aabb got = m.Bounds();
    EXPECT_LT((got.min_W - want.min_W).norm(), 1e-5) << name << " " << got.min_W.transpose();
    EXPECT_LT((got.max_W - want.max_W).norm(), 1e-5) << name << " " << got.max_W.transpose();
  }
}

TEST(MeshWorld, PoseAndScalePlaceTheMesh) {
  const fs::path dir = FreshDir("mesh_pose");
  // A unit cube about the origin, scaled to 0.5 m and set on a pillar's place.
  test::WriteObj((dir / "cube.obj").string(),
                 test::BoxTriangles(Box{Vec3::Zero(), Vec3::Ones(), 0.0}));
  WriteText(dir / "w.yaml",
            std::string(kRoomHeader) +
                "meshes:\n  - file: cube.obj\n    scale: 0.5\n    pose: {position: [3, "
                "2, 1], rpy: [0, 0, 0.7853981633974483]}\n");
  const World w(io::LoadWorldSpec((dir / "w.yaml").string()));
  EXPECT_NEAR(w.Distance(Vec3(3, 2, 1.5), 1.0), 0.25, 1e-12);
  // The corner of the turned square lies on the x axis through its centre.
  EXPECT_NEAR(*w.Raycast(Vec3(2, 2, 1), Vec3::UnitX(), 5.0), 1.0 - 0.25 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(*w.Raycast(Vec3(3, 2, 0.5), Vec3::UnitZ(), 5.0), 0.25, 1e-9);
}

TEST(MeshWorld, BadMeshesAreRefusedNamingTheFile) {
  const fs::path dir = FreshDir("mesh_bad");
  const TriangleMesh box = test::BoxTriangles(RoomBoxes()[0]);
  auto world_with = [&](const std::string& entry) {
    WriteText(dir / "w.yaml", std::string(kRoomHeader) + "meshes:\n  - " + entry + "\n");
    return test::LoadError(dir / "w.yaml");
  };
  // Truncated binary STL (its count says 12, half the bytes are there).
  test::WriteBinaryStl((dir / "full.stl").string(), box);
  {
    std::ifstream in(dir / "full.stl", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir / "cut.stl", std::ios::binary) << bytes.substr(0, 84 + 6 * 50 + 17);
  }
  std::string e = world_with("{file: cut.stl}");
  EXPECT_NE(e.find("cut.stl"), std::string::npos) << e;
  EXPECT_NE(e.find("w.yaml:5"), std::string::npos) << e;
  // A header that claims 50 million triangles, in a file of that size (sparse: nothing written).
  {
    std::ofstream out(dir / "huge.stl", std::ios::binary);
    char h[84] = {};
    const std::uint32_t n = 50'000'000;
    std::memcpy(h + 80, &n, 4);
    out.write(h, 84);
  }
  fs::resize_file(dir / "huge.stl", 84 + 50ull * 50'000'000ull);
  e = world_with("{file: huge.stl}");
  EXPECT_NE(e.find("50000000 triangles"), std::string::npos) << e;
  // Malformed OBJ, NaN vertices, an empty file, a missing file, an unknown format.
  WriteText(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  EXPECT_NE(world_with("{file: bad.obj}").find("bad.obj"), std::string::npos);
  WriteText(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  e = world_with("{file: nan.obj}");
  EXPECT_NE(e.find("nan.obj"), std::string::npos) << e;
  WriteText(dir / "empty.ply", "");
  EXPECT_NE(world_with("{file: empty.ply}").find("empty.ply"), std::string::npos);
  e = world_with("{file: missing.stl}");
  EXPECT_NE(e.find("missing.stl: no such mesh file"), std::string::npos) << e;
  WriteText(dir / "x.3ds", "");
  EXPECT_NE(world_with("{file: x.3ds}").find("not supported"), std::string::npos);
  // Placements that are not rigid, or twice given.
  test::WriteObj((dir / "ok.obj").string(), box);
  e = world_with("{file: ok.obj, transform: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}");
  EXPECT_NE(e.find("not rigid"), std::string::npos) << e;
  e = world_with("{file: ok.obj, transform: [1,0,0,0, 0,1,0,0, 0,0,-1,0, 0,0,0,1]}");
  EXPECT_NE(e.find("not rigid"), std::string::npos) << e;
  e = world_with("{file: ok.obj, transform: [1,0,0], pose: {position: [0, 0, 0]}}");
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
  e = world_with("{file: ok.obj, scale: -1}");
  EXPECT_NE(e.find("scale"), std::string::npos) << e;
  // A mesh 0.15 m from the start.
  e = world_with("{file: ok.obj, pose: {position: [-0.78, -0.47, 0.39]}}");
  EXPECT_NE(e.find("world.start.position"), std::string::npos) << e;
}

}  // namespace
}  // namespace eaae
