#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "eaae/core/error.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "support/scene_files.hpp"

namespace eaae {
namespace {

std::string Binary(const std::vector<float>& xyz) {
  std::string s = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
                  std::to_string(xyz.size() / 3) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                  std::to_string(xyz.size() / 3) + "\nDATA binary\n";
  const size_t off = s.size();
  s.resize(off + xyz.size() * 4);
  std::memcpy(s.data() + off, xyz.data(), xyz.size() * 4);
  return s;
}

TEST(Pcd, AsciiAndBinaryGiveTheSamePoints) {
  const std::string ascii =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
      "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3 0\n4 5 6 0\nnan nan "
      "nan 0\n";
  const auto a = io::ParsePcd(ascii, "a.pcd");
  ASSERT_EQ(a.size(), 2u);  // the NaN point is dropped
  EXPECT_EQ(a[1], Vec3(4, 5, 6));
  const auto b = io::ParsePcd(Binary({1, 2, 3, 4, 5, 6}), "b.pcd");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], Vec3(1, 2, 3));
}

TEST(Pcd, DefectsNameTheLine) {
  auto line_of = [](const std::string& text) {
    try {
      io::ParsePcd(text, "x.pcd");
    } catch (const InputError& e) {
      return e.line();
    }
    return -1;
  };
  const std::string head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS "
      "2\n";
  EXPECT_EQ(line_of(head + "DATA ascii\n1 2 3\n"), 10);         // truncated
  EXPECT_EQ(line_of(head + "DATA ascii\n1 2 3\n1 x 3\n"), 11);  // not a number
  EXPECT_EQ(line_of(head + "DATA binary_compressed\n"), 9);
  EXPECT_EQ(line_of("hello\n"), 1);
  std::string bin = Binary({1, 2, 3, 4, 5, 6});
  bin.resize(bin.size() - 5);
  EXPECT_GT(line_of(bin), 0);  // truncated binary
}

TEST(WorldYaml, BuiltinsLoadAndMatchThePaper) {
  const WorldSpec simple = io::LoadWorldSpec("simple");
  EXPECT_EQ(simple.bounds.Size(), Vec3(20, 20, 2.5));
  EXPECT_TRUE(simple.enclosed);
  EXPECT_TRUE(simple.boxes.empty() && simple.cylinders.empty());
  const WorldSpec pillars = io::LoadWorldSpec("pillars");
  EXPECT_EQ(pillars.bounds.Size(), Vec3(22, 22, 2.5));
  EXPECT_EQ(pillars.boxes.size(), 16u);
  EXPECT_EQ(pillars.cylinders.size(), 4u);
  EXPECT_EQ(pillars.start_p_W, Vec3(0, 0, 1));
}

// A point-cloud world the test makes itself: four pillars sampled on their mantles, written as
// ascii and as binary PCD. Both read back as the same points, and rays through the cloud hit
// where the sampled cylinders are, to within the cloud's voxel.
TEST(WorldYaml, PointCloudSceneMatchesThePillarsItWasSampledFrom) {
  const std::vector<test::SampledPillar> pillars = {
      {Vec3(3, 0, 0), 0.4}, {Vec3(-3, 1, 0), 0.4}, {Vec3(0, -3.5, 0), 0.3}, {Vec3(1, 3, 0), 0.5}};
  constexpr double kSpacing_m = 0.03;
  const std::vector<Vec3> points = test::SamplePillars(pillars, kSpacing_m);
  size_t expected = 0;
  for (const auto& p : pillars) expected += test::PointsPerPillar(p, kSpacing_m);
  ASSERT_EQ(points.size(), expected);

  const std::string dir = ::testing::TempDir() + "/pcd_scene";
  std::filesystem::create_directories(dir);
  std::vector<WorldSpec> specs;
  for (const auto& [encoding, name] : {std::pair{test::PcdEncoding::kAscii, "ascii"},
                                       std::pair{test::PcdEncoding::kBinary, "binary"}}) {
    test::WritePcd(dir + "/" + name + ".pcd", points, encoding);
    std::ofstream(dir + "/" + name + ".yaml")
        << "name: pcd_" << name << "\nbounds: {min: [-5, -5, 0], max: [5, 5, 2]}\n"
        << "start: {position: [0, 0, 1], yaw: 0}\npointcloud: {file: " << name << ".pcd}\n";
    specs.push_back(io::LoadWorldSpec(dir + "/" + name + ".yaml"));
    ASSERT_EQ(specs.back().points_W.size(), expected) << name;
  }
  for (size_t i = 0; i < points.size(); ++i) {
    // Both hold the float32 values written (ascii parsed as double from 9 digits: within 1e-6).
    ASSERT_LT((specs[0].points_W[i] - specs[1].points_W[i]).norm(), 1e-6) << i;
    ASSERT_LT((specs[1].points_W[i] - points[i]).norm(), 1e-6) << i;
  }

  WorldSpec primitives = specs[0];
  primitives.points_W.clear();
  for (const auto& p : pillars)
    primitives.cylinders.push_back({Vec3(p.axis_W.x(), p.axis_W.y(), 1.0), p.radius_m, 3.0});
  const World cloud(specs[1]), exact(primitives);
  // A ray enters the cloud no later than it meets the cylinder (the mantle is sampled densely
  // enough that every voxel it cuts holds a point), and where it enters lies within one voxel
  // diagonal of the mantle (the voxel holds a point of it).
  const double diagonal_m = std::sqrt(3.0) * specs[1].point_resolution_m;
  int hits = 0;
  for (int k = 0; k < 720; ++k) {
    const double a = 2.0 * M_PI * k / 720;
    for (double elevation : {-0.4, 0.0, 0.3}) {
      const Vec3 d = Vec3(std::cos(a) * std::cos(elevation), std::sin(a) * std::cos(elevation),
                          std::sin(elevation));
      const auto e = exact.Raycast(specs[1].start_p_W, d, 6.0);
      const auto c = cloud.Raycast(specs[1].start_p_W, d, 6.0);
      if (!e) {
        // Only a ray grazing a mantle can meet the cloud's voxels where the cylinder is missed.
        if (c) {
          EXPECT_LT(exact.Distance(specs[1].start_p_W + *c * d, 1.0), diagonal_m) << k;
        }
        continue;
      }
      ++hits;
      ASSERT_TRUE(c.has_value()) << "ray " << k << " misses the cloud, the cylinder at " << *e;
      EXPECT_LE(*c, *e + 1e-9) << k;
      EXPECT_LE(exact.Distance(specs[1].start_p_W + *c * d, 1.0), diagonal_m) << k;
    }
  }
  EXPECT_GT(hits, 100);
  // The depth camera sees the pillars in the cloud world as in the exact one, their silhouettes
  // widened by at most a voxel on each side (radius 0.3-0.5 m + 0.1 m: under 1.7x the pixels).
  const DepthCamera cam{CameraParams{}};
  RandomStream rng_cloud(1, "sensor"), rng_exact(1, "sensor");
  for (int k = 0; k < 8; ++k) {
    const auto fc = cam.Capture(cloud, specs[1].start_p_W, YawAttitude(k * M_PI / 4), rng_cloud);
    const auto fe = cam.Capture(exact, specs[1].start_p_W, YawAttitude(k * M_PI / 4), rng_exact);
    EXPECT_GE(fc.hits_W.size(), fe.hits_W.size()) << k;
    EXPECT_LE(static_cast<double>(fc.hits_W.size()), 1.7 * static_cast<double>(fe.hits_W.size()))
        << k;
  }
}

// SPEC: a mesh's transform is 4 x 4 nested ([[...], [...], [...], [...]], row-major); a flat list
// of 16 is accepted too. Both place the mesh alike, at the known answer.
TEST(WorldYaml, MeshTransformNestedEqualsFlat) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("eaae_transform_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // One triangle (and its back, so the solid is closed enough for the reader): (1, 0, 0),
  // (0, 1, 0), (0, 0, 1).
  std::ofstream(dir / "tri.stl") << "solid t\n"
                                    "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\n"
                                    "vertex 0 0 1\nendloop\nendfacet\n"
                                    "facet normal 0 0 -1\nouter loop\nvertex 1 0 0\nvertex 0 0 1\n"
                                    "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  const std::string head =
      "name: t\nbounds: {min: [-5, -5, 0], max: [5, 5, 3]}\nstart: {position: [-3, -3, 1]}\n"
      "meshes:\n";
  // A quarter turn about z, then 2 m along x and 1 m along y.
  const std::string nested =
      head +
      "  - {file: tri.stl, transform: [[0, -1, 0, 2], [1, 0, 0, 1], [0, 0, 1, 0], [0, 0, 0, 1]]}\n";
  const std::string flat =
      head + "  - {file: tri.stl, transform: [0, -1, 0, 2, 1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1]}\n";
  const WorldSpec a = io::ParseWorldYaml(nested, "n.yaml", dir.string(), 0.1, 2e9);
  const WorldSpec b = io::ParseWorldYaml(flat, "f.yaml", dir.string(), 0.1, 2e9);
  ASSERT_EQ(a.meshes.size(), 1u);
  ASSERT_EQ(b.meshes.size(), 1u);
  ASSERT_EQ(a.meshes[0].vertices_W.size(), b.meshes[0].vertices_W.size());
  for (size_t i = 0; i < a.meshes[0].vertices_W.size(); ++i) {
    EXPECT_EQ(a.meshes[0].vertices_W[i], b.meshes[0].vertices_W[i]) << i;
  }
  // (1, 0, 0) turns to (0, 1, 0), then moves to (2, 2, 0); (0, 1, 0) to (1, 1, 0).
  const auto has = [&](const Vec3& p) {
    for (const Vec3& v : a.meshes[0].vertices_W) {
      if ((v - p).norm() < 1e-12) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(Vec3(2, 2, 0)));
  EXPECT_TRUE(has(Vec3(1, 1, 0)));
  EXPECT_TRUE(has(Vec3(2, 1, 1)));
  // A short row, a word in a row or 3 rows: InputError naming the mesh entry and the line.
  for (const std::string& t :
       {std::string("[[0, -1, 0, 2], [1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"),
        std::string("[[0, -1, 0, 2], [1, 0, 0, x], [0, 0, 1, 0], [0, 0, 0, 1]]"),
        std::string("[[0, -1, 0, 2], [1, 0, 0, 1], [0, 0, 1, 0]]"),
        std::string("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 2]]")}) {
    SCOPED_TRACE(t);
    try {
      io::ParseWorldYaml(head + "  - {file: tri.stl, transform: " + t + "}\n", "w.yaml",
                         dir.string(), 0.1, 2e9);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 5) << e.what();
      EXPECT_NE(e.message().find("meshes[0].transform"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(WorldYaml, WindZonesAreReadAndTheirDefectsNameTheLine) {
  const std::string head =
      "bounds: {min: [-5, -5, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1]}\nwind_zones:\n";
  const WorldSpec w =
      io::ParseWorldYaml(head +
                             "  - {min: [0, 0, 0], max: [5, 5, 3], sheltered: true}\n"
                             "  - {min: [-5, -5, 0], max: [0, 0, 3], wind: [2, 0, 0]}\n",
                         "w.yaml", ".", 0.1, 2e9);
  ASSERT_EQ(w.wind_zones.size(), 2u);
  EXPECT_TRUE(w.wind_zones[0].sheltered);
  EXPECT_EQ(w.wind_zones[0].box.max_W, Vec3(5, 5, 3));
  EXPECT_FALSE(w.wind_zones[1].sheltered);
  EXPECT_EQ(w.wind_zones[1].wind_W_mps, Vec3(2, 0, 0));
  // Both or neither of wind and sheltered, a box turned inside out, a wind beyond 30 m/s, an
  // unknown key: InputError naming the zone and its line.
  for (const std::string& zone :
       {std::string("{min: [0, 0, 0], max: [1, 1, 1], wind: [1, 0, 0], sheltered: true}"),
        std::string("{min: [0, 0, 0], max: [1, 1, 1]}"),
        std::string("{min: [0, 0, 0], max: [1, -1, 1], sheltered: true}"),
        std::string("{min: [0, 0, 0], max: [1, 1, 1], wind: [40, 0, 0]}"),
        std::string("{min: [0, 0, 0], max: [1, 1, 1], gusts: 2, sheltered: true}")}) {
    SCOPED_TRACE(zone);
    try {
      io::ParseWorldYaml(head + "  - " + zone + "\n", "w.yaml", ".", 0.1, 2e9);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 4) << e.what();
      EXPECT_NE(e.message().find("wind_zones[0]"), std::string::npos) << e.what();
    }
  }
}

// A team's starts, UAV 1 first: read with their yaws; one outside the bounds, beside an
// obstacle, not a mapping or with an unknown key is an InputError naming the entry and its line.
TEST(WorldYaml, StartsAreReadAndTheirDefectsNameTheLine) {
  const std::string head =
      "bounds: {min: [-5, -5, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1]}\n"
      "obstacles:\n  - {type: box, center: [3, 3, 1], size: [1, 1, 2]}\nstarts:\n"
      "  - {position: [0, 0, 1]}\n";
  const WorldSpec w = io::ParseWorldYaml(head + "  - {position: [-2, 1, 1.5], yaw: 1.5}\n",
                                         "w.yaml", ".", 0.1, 2e9);
  ASSERT_EQ(w.starts.size(), 2u);
  EXPECT_EQ(w.starts[0].p_W, Vec3(0, 0, 1));
  EXPECT_EQ(w.starts[1].p_W, Vec3(-2, 1, 1.5));
  EXPECT_EQ(w.starts[1].yaw_rad, 1.5);
  for (const std::string& entry :
       {std::string("{position: [9, 0, 1]}"), std::string("{position: [3, 2.4, 1]}"),
        std::string("[1, 2, 3]"), std::string("{position: [1, 0, 1], heading: 2}")}) {
    SCOPED_TRACE(entry);
    try {
      io::ParseWorldYaml(head + "  - " + entry + "\n", "w.yaml", ".", 0.1, 2e9);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 7) << e.what();
      EXPECT_NE(e.message().find("starts[1]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace eaae
