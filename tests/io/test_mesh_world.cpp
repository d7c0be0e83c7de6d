// Worlds of triangle meshes: the same boxes given as primitives and as mesh files give the same
// depth frames and the same map; each format reads back the same solid; bad files are refused
// with the file named.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <chrono>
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
  test::WriteBinaryPly((dir / "d_le.ply").string(), box, false);
  test::WriteBinaryPly((dir / "d_be.ply").string(), box, true);
  test::WriteCollada((dir / "e.dae").string(), box, 1.0, "Z_UP");
  test::WriteCollada((dir / "f.dae").string(), box, 0.01, "Z_UP");  // centimetres
  test::WriteCollada((dir / "g.dae").string(), box, 1.0, "Y_UP");
  const Aabb want = box.Bounds();
  for (const char* name :
       {"a.stl", "b.stl", "c.obj", "d.ply", "d_le.ply", "d_be.ply", "e.dae", "f.dae", "g.dae"}) {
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

// The unit cube's ray lengths from its centre along each axis: 0.5 if every face is there.
void ExpectUnitCube(const TriangleMesh& mesh, size_t triangles) {
  EXPECT_EQ(mesh.triangles.size(), triangles);
  const TriangleScene scene({mesh});
  for (int k = 0; k < 3; ++k) {
    for (const double sign : {-1.0, 1.0}) {
      EXPECT_NEAR(scene.FirstHit(Vec3::Zero(), sign * Vec3::Unit(k), 5.0), 0.5, 1e-12)
          << "axis " << k << " sign " << sign;
    }
  }
}

// Corner k of the unit cube (bit 0 for +x, 1 for +y, 2 for +z) as OBJ vertex k + 1.
const char* const kObjCubeVertices =
    "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv -0.5 0.5 -0.5\nv 0.5 0.5 -0.5\n"
    "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv -0.5 0.5 0.5\nv +0.5 0.5 0.5 1.0\n";

TEST(MeshReaders, ObjPolygonsNegativeIndicesAndIgnoredStatements) {
  const std::string obj = std::string("# a cube of quads\nmtllib cube.mtl\no cube\n") +
                          kObjCubeVertices +
                          "vt 0 0\nvn 0 0 1\ng side\nusemtl grey\ns off\n"
                          "f 1/1 3/1 4/1 2/1\n"          // -z
                          "f 5//1 6//1 8//1 7//1\n"      // +z
                          "f 1/1/1 2/1/1 6/1/1 5/1/1\n"  // -y
                          "\tf -6 -2 -1 -5  \r\n"        // +y, counted back from vertex 8
                          "f -8 -4 -2 -6\n"              // -x
                          "f 2 4 8 6\n"                  // +x
                          "l 1 2\np 3\n";
  ExpectUnitCube(io::ParseMesh(obj, io::MeshFormat::kObj, "cube.obj"), 12);
  // A pentagon is a fan of three.
  EXPECT_EQ(io::ParseMesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 2 0\nv 0 1 0\nf 1 2 3 4 5\n",
                          io::MeshFormat::kObj, "p.obj")
                .triangles.size(),
            3u);
}

TEST(MeshReaders, PlyExtraPropertiesElementsAndPolygons) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment a cube of quads\nobj_info test\nelement vertex 8\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "property list uchar float extra\nelement face 6\nproperty uchar flags\n"
      "property list uchar uint vertex_index\nelement edge 1\nproperty int vertex1\n"
      "property int vertex2\nend_header\n"
      "-0.5 -0.5 -0.5 0 0\n0.5 -0.5 -0.5 0 1 7.5\n-0.5 0.5 -0.5 0 0\n0.5 0.5 -0.5 0 0\n"
      "-0.5 -0.5 0.5 0 0\n0.5 -0.5 0.5 0 0\n-0.5 0.5 0.5 0 0\n0.5 0.5 0.5 255 2 1 2\n"
      "0 4 0 2 3 1\n0 4 4 5 7 6\n0 4 0 1 5 4\n0 4 2 6 7 3\n0 4 0 4 6 2\n0 4 1 3 7 5\n0 1\n";
  ExpectUnitCube(io::ParseMesh(ply, io::MeshFormat::kPly, "cube.ply"), 12);
}

TEST(MeshReaders, HeadersClaimingMoreThanTheFileHoldsAreRefusedNamingFileAndLine) {
  auto error = [](const std::string& bytes, io::MeshFormat format, const std::string& file) {
    try {
      (void)io::ParseMesh(bytes, format, file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  const std::string head = "ply\nformat ascii 1.0\n";
  std::string e = error(head +
                            "element vertex 4000000000\nproperty float x\nproperty float y\n"
                            "property float z\nend_header\n0 0 0\n",
                        io::MeshFormat::kPly, "big.ply");
  EXPECT_NE(e.find("big.ply:3: element 'vertex' claims 4000000000 items"), std::string::npos) << e;
  // Binary: the face list's count needs a byte a face, and 2^32-1 faces do not fit.
  e = error(
      "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
      "element face 4294967295\nproperty list uchar int vertex_indices\nend_header\n\x03",
      io::MeshFormat::kPly, "faces.ply");
  EXPECT_NE(e.find("faces.ply:5: element 'face' claims"), std::string::npos) << e;
  // A face longer than the file, and indices past the vertices.
  e = error(
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty double x\nproperty double "
      "y\nproperty double z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n" +
          std::string(24, '\0') + std::string("\xff\xff\xff\xff", 4),
      io::MeshFormat::kPly, "long.ply");
  EXPECT_NE(e.find("long.ply: face 0 lists 4294967295 vertices"), std::string::npos) << e;
  e = error(head +
                "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
            io::MeshFormat::kPly, "index.ply");
  EXPECT_NE(e.find("index.ply:13: face 0 indexes vertex 3 of 3"), std::string::npos) << e;
  // Cut short, and a header that does not end.
  e = error(head +
                "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                "0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
            io::MeshFormat::kPly, "cut.ply");
  EXPECT_NE(e.find("cut.ply:13: ends before a face's vertex index"), std::string::npos) << e;
  e = error(head + "element vertex 3\n", io::MeshFormat::kPly, "open.ply");
  EXPECT_NE(e.find("open.ply:3: ends before 'end_header'"), std::string::npos) << e;
  // A binary STL whose count is not its size, an ascii one cut inside a facet.
  e = error(std::string(80, 'x') + std::string("\x10\x00\x00\x00", 4) + std::string(100, '\0'),
            io::MeshFormat::kStl, "cut.stl");
  EXPECT_NE(e.find("cut.stl: a binary STL whose header counts 16 triangles"), std::string::npos)
      << e;
  e = error("solid s\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n",
            io::MeshFormat::kStl, "cut_ascii.stl");
  EXPECT_NE(e.find("cut_ascii.stl:5: ends inside a facet"), std::string::npos) << e;
  e = error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", io::MeshFormat::kObj, "back.obj");
  EXPECT_NE(e.find("back.obj:4: face indexes vertex -4 of 3"), std::string::npos) << e;
  e = error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", io::MeshFormat::kObj, "two.obj");
  EXPECT_NE(e.find("two.obj:4: a face of 2 vertices"), std::string::npos) << e;
}

TEST(MeshReaders, AsciiStlOfSeveralSolidsAndParseMeshAsLoadMesh) {
  const fs::path dir = FreshDir("mesh_solids");
  const TriangleMesh a = test::BoxTriangles(RoomBoxes()[0]), b = test::BoxTriangles(RoomBoxes()[1]);
  test::WriteAsciiStl((dir / "a.stl").string(), a);
  test::WriteAsciiStl((dir / "b.stl").string(), b);
  std::ifstream ia(dir / "a.stl"), ib(dir / "b.stl");
  const std::string text_a(std::istreambuf_iterator<char>(ia), {});
  const std::string both = text_a + std::string(std::istreambuf_iterator<char>(ib), {});
  const TriangleMesh m = io::ParseMesh(both, io::MeshFormat::kStl, "both.stl");
  EXPECT_EQ(m.triangles.size(), 24u);
  EXPECT_EQ(m.vertices_W.size(), 16u);  // identical corners are one vertex
  const TriangleMesh loaded = io::LoadMesh((dir / "a.stl").string());
  const TriangleMesh parsed = io::ParseMesh(text_a, io::MeshFormat::kStl, (dir / "a.stl").string());
  EXPECT_EQ(loaded.vertices_W, parsed.vertices_W);
  EXPECT_EQ(loaded.triangles, parsed.triangles);
}

// The fuzzers' findings, kept in fuzz/regressions/: each refused with the file named, within a
// bounded time, whatever the library underneath would have done.
TEST(MeshBounds, FuzzFindingsAreRefusedNamingTheFileInBoundedTime) {
  using Clock = std::chrono::steady_clock;
  const io::ImporterLimits limits{3.0, 256ull << 20};
  const fs::path regressions = fs::path(EAAE_SOURCE_DIR) / "fuzz" / "regressions";
  struct Case {
    const char* file;
    double within_s;
  };
  for (const Case& c : {Case{"mesh_dae/collada_grows_past_9GB.dae", limits.deadline_s + 2.0},
                        Case{"mesh_ply/ply_hangs.ply", 1.0}, Case{"mesh_stl/stl_leaks.stl", 1.0}}) {
    const std::string path = (regressions / c.file).string();
    const Clock::time_point t0 = Clock::now();
    try {
      (void)io::LoadMesh(path, limits);
      ADD_FAILURE() << c.file << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), c.within_s) << c.file;
  }
}

TEST(MeshBounds, TheColladaImporterIsStoppedAtItsDeadlineAndItsMemory) {
  using Clock = std::chrono::steady_clock;
  const std::string path =
      (fs::path(EAAE_SOURCE_DIR) / "fuzz/regressions/mesh_dae/collada_grows_past_9GB.dae").string();
  auto refusal = [&](const io::ImporterLimits& limits, double* seconds) {
    const Clock::time_point t0 = Clock::now();
    std::string e = "(read)";
    try {
      (void)io::LoadMesh(path, limits);
    } catch (const InputError& error) {
      e = error.what();
    }
    *seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return e;
  };
  double s = 0.0;
  std::string e = refusal({0.5, 8ull << 30}, &s);
  EXPECT_NE(e.find("took longer than 0.5 s"), std::string::npos) << e;
  EXPECT_LT(s, 2.0);
  e = refusal({30.0, 64ull << 20}, &s);
  EXPECT_NE(e.find("64 MB"), std::string::npos) << e;
  EXPECT_LT(s, 30.0);
  // A good file still reads through the child, as in this process.
  const fs::path dir = FreshDir("mesh_child");
  test::WriteCollada((dir / "box.dae").string(), test::BoxTriangles(RoomBoxes()[1]), 0.01, "Y_UP");
  const TriangleMesh child = io::LoadMesh((dir / "box.dae").string());
  const TriangleMesh here = io::detail::ImportWithAssimp((dir / "box.dae").string());
  EXPECT_EQ(child.vertices_W, here.vertices_W);
  EXPECT_EQ(child.triangles, here.triangles);
}

}  // namespace
}  // namespace eaae
