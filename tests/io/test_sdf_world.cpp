// Gazebo SDF worlds: an SDF world with a posed, included mesh model gives the same depth frames
// as the same boxes in YAML; shapes and poses compose; includes that cannot be resolved or loop
// are refused naming the URI.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/io/mesh_io.hpp"
#include "eaae/io/sdf_world.hpp"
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

std::string ModelConfig(const std::string& name) {
  return fmt::format(
      "<?xml version=\"1.0\"?><model><name>{}</name><sdf version=\"1.7\">model.sdf</sdf></model>\n",
      name);
}

std::string WorldSdf(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\">\n<world name=\"w\">\n" + body +
         "</world>\n</sdf>\n";
}

std::string PoseText(const Vec3& p, const Vec3& rpy) {
  return fmt::format("<pose>{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}</pose>", p.x(), p.y(),
                     p.z(), rpy.x(), rpy.y(), rpy.z());
}

// The boxes as a mesh model under models/, in a frame the include's pose and the link's and
// collision's poses put back.
void WriteBoxesModel(const fs::path& dir) {
  std::vector<TriangleMesh> parts;
  for (const Box& b : RoomBoxes()) parts.push_back(test::BoxTriangles(b));
  // World <- model (include pose) <- link <- collision: three rotations and offsets.
  const Vec3 rpy_m(0.0, 0.0, 0.5), rpy_l(0.1, 0.0, 0.0), rpy_c(0.0, -0.2, 0.3);
  const Vec3 p_m(1.0, 0.5, 0.0), p_l(0.0, 0.2, 0.1), p_c(-0.3, 0.0, 0.05);
  auto X = [](const Vec3& p, const Vec3& rpy) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = io::RotationFromRpy(rpy.x(), rpy.y(), rpy.z());
    x.translation() = p;
    return x;
  };
  const Eigen::Isometry3d X_WC = X(p_m, rpy_m) * X(p_l, rpy_l) * X(p_c, rpy_c);
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  // Meshes in centimetres, scaled back by the mesh's <scale>.
  test::WriteBinaryStl(
      (dir / "models/boxes/meshes/boxes.stl").string(),
      test::Moved(test::Merged(parts), 100.0 * X_CW.linear(), 100.0 * X_CW.translation()));
  WriteText(dir / "models/boxes/model.config", ModelConfig("boxes"));
  WriteText(
      dir / "models/boxes/model.sdf",
      "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\"><model name=\"boxes\"><static>true</static>"
      "<link name=\"l\">" +
          PoseText(p_l, rpy_l) + "<collision name=\"c\">" + PoseText(p_c, rpy_c) +
          "<geometry><mesh><uri>model://boxes/meshes/boxes.stl</uri><scale>0.01 0.01 "
          "0.01</scale></mesh></geometry></collision></link></model></sdf>\n");
  WriteText(dir / "world.sdf", WorldSdf("<include><uri>model://sun</uri></include>\n"
                                        "<include><uri>model://ground_plane</uri></include>\n"
                                        "<include><uri>model://boxes</uri>" +
                                        PoseText(p_m, rpy_m) + "</include>\n"));
}

TEST(SdfWorld, IncludedPosedMeshModelGivesTheBoxesDepthFrames) {
  const fs::path dir = FreshDir("sdf_frames");
  WriteBoxesModel(dir);
  WriteText(dir / "w.yaml", std::string(kRoomHeader) + "sdf: {file: world.sdf}\n");
  const World boxes(test::RoomWithPrimitiveBoxes());
  const World sdf(io::LoadWorldSpec((dir / "w.yaml").string()));
  EXPECT_EQ(sdf.TriangleCount(), 36u + 2u);  // the boxes and the ground plane
  const DepthCamera cam{CameraParams{}};
  int hits = 0;
  for (const Vec3& p : {Vec3(0.7, 0.6, 1.0), Vec3(3.2, 2.0, 1.4), Vec3(5.3, 0.7, 0.5)}) {
    for (int k = 0; k < 8; ++k) {
      const Quat q(Eigen::AngleAxisd(2.0 * M_PI * k / 8.0, Vec3::UnitZ()) *
                   Eigen::AngleAxisd(0.3, Vec3::UnitY()));  // down: the ground plane too
      const std::vector<float> a = cam.RenderDepth(boxes, p, q), b = cam.RenderDepth(sdf, p, q);
      for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(std::isnan(a[i]), std::isnan(b[i])) << i;
        if (std::isnan(a[i])) continue;
        ASSERT_NEAR(a[i], b[i], 1e-3) << "pixel " << i << " at " << p.transpose();
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, 100000);
}

TEST(SdfWorld, IncludedPosedMeshModelGivesTheBoxesMapAfterAScan) {
  const fs::path dir = FreshDir("sdf_map");
  WriteBoxesModel(dir);
  WriteText(dir / "w.yaml", std::string(kRoomHeader) + "sdf: {file: world.sdf}\n");
  const World boxes(test::RoomWithPrimitiveBoxes()),
      sdf(io::LoadWorldSpec((dir / "w.yaml").string()));
  std::vector<Quat> attitudes;
  for (int k = 0; k < 8; ++k) {
    attitudes.emplace_back(Eigen::AngleAxisd(2.0 * M_PI * k / 8.0, Vec3::UnitZ()) *
                           Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  }
  const std::vector<Vec3> poses = {Vec3(0.7, 0.6, 1.0), Vec3(3.2, 2.0, 1.4), Vec3(5.3, 0.7, 0.5)};
  const test::MapDifference d = test::CompareMaps(*test::ScanMap(boxes, poses, attitudes),
                                                  *test::ScanMap(sdf, poses, attitudes));
  EXPECT_GT(d.known, 30000);  // frames pitched down: fewer voxels than level ones see
  EXPECT_EQ(d.differ, 0);
}

TEST(SdfWorld, DirectWorldTakesItsBoundsFromTheGeometryAndFindsAStart) {
  const fs::path dir = FreshDir("sdf_direct");
  WriteText(
      dir / "room.world",
      WorldSdf("<include><uri>model://ground_plane</uri></include>\n"
               "<model name=\"walls\"><static>true</static>"
               "<link name=\"l\">"
               "<collision name=\"a\"><pose>0 -4 1.5 0 0 0</pose><geometry><box><size>10 0.2 "
               "3</size></box></geometry></collision>"
               "<collision name=\"b\"><pose>0 4 1.5 0 0 0</pose><geometry><box><size>10 0.2 "
               "3</size></box></geometry></collision>"
               "<collision name=\"p\"><pose>2 1 1.5 0 0 0</pose><geometry><cylinder><radius>0.3"
               "</radius><length>3</length></cylinder></geometry></collision>"
               "<collision name=\"s\"><pose>-3 0 1 0 0 0</pose><geometry><sphere><radius>0.5"
               "</radius></sphere></geometry></collision>"
               "<collision name=\"t\"><pose>-1 -2 1 1.5707963267948966 0 0</pose><geometry>"
               "<cylinder><radius>0.2</radius><length>1</length></cylinder></geometry>"
               "</collision>"
               "<collision name=\"k\"><pose>3 -2 1 0 0 0</pose><geometry><capsule><radius>0.25"
               "</radius><length>1</length></capsule></geometry></collision>"
               "</link></model>\n"
               "<model name=\"robot\"><link name=\"b\"><collision name=\"c\"><geometry><box>"
               "<size>1 1 1</size></box></geometry></collision></link></model>\n"));
  const io::SdfObstacles o = io::LoadSdfWorld((dir / "room.world").string());
  EXPECT_EQ(o.boxes.size(), 2u);
  EXPECT_EQ(o.cylinders.size(), 1u);
  EXPECT_EQ(o.meshes.size(), 4u);  // sphere, tilted cylinder, capsule, ground plane
  EXPECT_EQ(o.planes, 1);
  EXPECT_EQ(o.skipped_dynamic_models, 1);
  EXPECT_NEAR((o.bounds.min_W - Vec3(-5, -4.1, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((o.bounds.max_W - Vec3(5, 4.1, 3)).norm(), 0.0, 1e-9);
  const World w(io::LoadWorldSpec((dir / "room.world").string()));
  EXPECT_GE(w.Distance(w.start_p_W(), 1.0), 0.9);
  EXPECT_NEAR(w.start_p_W().z(), 1.0, 1e-9);
  // The shapes, by ray: the sphere's near side, the tilted cylinder lying along y, the capsule's
  // cap, the plane under it all. Tessellated curves lie within r (1 - cos(pi / 48)) inside.
  const double sag = 1.0 - std::cos(M_PI / io::kSdfSegments);
  EXPECT_NEAR(*w.Raycast(Vec3(-3, -2, 1), Vec3::UnitY(), 5.0), 1.5, 0.5 * sag + 1e-9);
  EXPECT_NEAR(*w.Raycast(Vec3(-1, -3, 1), Vec3::UnitY(), 5.0), 0.5, 1e-9);
  EXPECT_NEAR(*w.Raycast(Vec3(3, -2, 2.5), -Vec3::UnitZ(), 5.0), 0.75, 0.25 * sag + 1e-9);
  EXPECT_NEAR(*w.Raycast(Vec3(0, 0, 1), -Vec3::UnitZ(), 5.0), 1.0, 1e-9);
  // A given start replaces the found one, and is checked.
  const StartPose s{Vec3(0, 2, 1.5), 0.3};
  EXPECT_EQ(io::LoadWorldSpec((dir / "room.world").string(), 0.1, 2e9, s).start_p_W, s.p_W);
  EXPECT_THROW(
      io::LoadWorldSpec((dir / "room.world").string(), 0.1, 2e9, StartPose{Vec3(2, 1, 1), 0.0}),
      InputError);
}

TEST(SdfWorld, BadWorldsAreRefusedNamingWhat) {
  const fs::path dir = FreshDir("sdf_bad");
  WriteText(dir / "missing.world",
            WorldSdf("<include><uri>model://no_such_model</uri></include>\n"));
  std::string e = test::LoadError(dir / "missing.world");
  EXPECT_NE(e.find("model://no_such_model"), std::string::npos) << e;
  EXPECT_NE(e.find((dir / "models").string()), std::string::npos) << e;  // the paths searched
  // A model that includes itself.
  WriteText(dir / "models/loop/model.config", ModelConfig("loop"));
  WriteText(dir / "models/loop/model.sdf",
            "<?xml version=\"1.0\"?><sdf version=\"1.7\"><model name=\"loop\"><link "
            "name=\"l\"/><include><uri>model://"
            "loop</uri><name>again</name></include></model></sdf>\n");
  WriteText(dir / "loop.world", WorldSdf("<include><uri>model://loop</uri></include>\n"));
  e = test::LoadError(dir / "loop.world");
  EXPECT_NE(e.find("model://loop"), std::string::npos) << e;
  // Malformed XML, a missing mesh, a world of nothing but a ground plane.
  WriteText(dir / "broken.world",
            "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\">\n<world name=\"w\">\n"
            "<model name=\"m\"><static>true</static>\n</sdf>\n");
  e = test::LoadError(dir / "broken.world");
  EXPECT_NE(e.find("broken.world"), std::string::npos) << e;
  WriteText(
      dir / "nomesh.world",
      WorldSdf("<model name=\"m\"><static>true</static><link name=\"l\"><collision name=\"c\">"
               "<geometry><mesh><uri>gone.stl</uri></mesh></geometry></collision></link></model>"));
  e = test::LoadError(dir / "nomesh.world");
  EXPECT_NE(e.find("gone.stl"), std::string::npos) << e;
  EXPECT_NE(e.find("m::l::c"), std::string::npos) << e;
  WriteText(dir / "flat.world", WorldSdf("<include><uri>model://ground_plane</uri></include>\n"));
  e = test::LoadError(dir / "flat.world");
  EXPECT_NE(e.find("no volume"), std::string::npos) << e;
}

// Two posts 2 km apart: 6.4e7 lattice points at the 0.25 m step, so the start search coarsens
// to its max_points; a world past the voxel budget is refused before any search.
TEST(SdfWorld, AWideFloorsStartSearchStaysBounded) {
  const fs::path dir = FreshDir("sdf_wide");
  const std::string posts =
      "<model name=\"m\"><static>true</static><link name=\"l\">"
      "<collision name=\"a\"><pose>0.5 0.5 1 0 0 0</pose><geometry><box><size>1 1 2</size></box>"
      "</geometry></collision>"
      "<collision name=\"b\"><pose>1999.5 1999.5 1 0 0 0</pose><geometry><box><size>1 1 2</size>"
      "</box></geometry></collision></link></model>\n";
  WriteText(dir / "wide.world", WorldSdf(posts));
  const std::string wide = (dir / "wide.world").string();
  const io::StartSearch search;
  const WorldSpec spec = io::LoadWorldSpec(wide, 0.5, 2e9, std::nullopt, search);
  // Every point away from the posts is equally clear: the lattice point nearest the middle.
  const double step_m = std::sqrt(2000.0 * 2000.0 / search.max_points);
  EXPECT_LE((spec.start_p_W.head<2>() - Vec3(1000, 1000, 0).head<2>()).norm(), step_m);
  EXPECT_NEAR(spec.start_p_W.z(), search.height_m, 1e-9);
  // At 0.1 m the floor holds 8e9 voxels, past the default budget.
  const std::string e = test::LoadError(dir / "wide.world");
  EXPECT_NE(e.find("max_voxels"), std::string::npos) << e;
  EXPECT_NE(e.find("wide.world"), std::string::npos) << e;
}

// The SDF fuzzer's findings, kept in fuzz/regressions/sdf_world/: a version libsdformat's
// std::stoi throws on, an include path too long for the system to look up (std::filesystem
// throws). Each is bad input, refused naming the file.
TEST(SdfWorld, FuzzFindingsAreRefusedNamingTheFile) {
  const fs::path regressions = fs::path(EAAE_SOURCE_DIR) / "fuzz" / "regressions" / "sdf_world";
  for (const char* name : {"version_not_a_number.world", "include_path_too_long.world"}) {
    const std::string path = (regressions / name).string();
    try {
      (void)io::LoadWorldSpec(path);
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
    }
  }
}

TEST(SdfWorld, ModelPathsComeFromTheEnvironmentInOrder) {
  setenv("SDF_PATH", "/a:/b", 1);
  setenv("GAZEBO_MODEL_PATH", "/c", 1);
  setenv("GZ_SIM_RESOURCE_PATH", "/d::/e", 1);
  const std::vector<std::string> p = io::ModelSearchPaths("/w/x.world");
  unsetenv("SDF_PATH");
  unsetenv("GAZEBO_MODEL_PATH");
  unsetenv("GZ_SIM_RESOURCE_PATH");
  EXPECT_EQ(p, (std::vector<std::string>{"/w/models", "/a", "/b", "/c", "/d", "/e"}));
}

}  // namespace
}  // namespace eaae
