#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "eaae/core/error.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/sensing/depth_camera.hpp"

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
      "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3 0\n4 5 6 0\nnan nan nan 0\n";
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
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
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

// FUEL's pillar scene (shared/scenes/fuel_pillar.pcd) inside FUEL's own box and start.
TEST(WorldYaml, FuelPillarSceneLoadsAndItsPillarsAreSeen) {
  const std::string pcd = std::string(EAAE_SHARED_DIR) + "/scenes/fuel_pillar.pcd";
  ASSERT_TRUE(std::filesystem::exists(pcd)) << pcd;
  const std::string dir = ::testing::TempDir() + "/fuel";
  std::filesystem::create_directories(dir);
  const std::string yaml = "name: fuel_pillar\nbounds: {min: [-10, -15, 0], max: [10, 15, 2]}\n"
                           "start: {position: [0, 0, 1], yaw: 0}\npointcloud: {file: " + pcd + "}\n";
  std::ofstream(dir + "/fuel.yaml") << yaml;
  const WorldSpec spec = io::LoadWorldSpec(dir + "/fuel.yaml");
  EXPECT_EQ(spec.points_W.size(), 144640u);
  const World world(spec);
  const DepthCamera cam{CameraParams{}};
  RandomStream rng(1, "sensor");
  // Look around from the start: the pillars (and only they) return.
  size_t hits = 0;
  for (int k = 0; k < 8; ++k) hits += cam.Capture(world, spec.start_p_W, YawAttitude(k * M_PI / 4), rng).hits_W.size();
  EXPECT_GT(hits, 1000u);
  // Points reach below z = 0 and above the box: they still block rays.
  EXPECT_TRUE(world.Raycast(Vec3(-5.39, -1.39, -0.5), Vec3::UnitZ(), 0.1).has_value() ||
              world.Distance(Vec3(-5.39, -1.39, -0.5), 0.2) < 0.2);
}

}  // namespace
}  // namespace eaae
