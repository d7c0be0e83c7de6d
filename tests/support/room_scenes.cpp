#include "support/room_scenes.hpp"

#include <fmt/format.h>
#include <fstream>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae::test {

const std::vector<Box>& RoomBoxes() {
  static const std::vector<Box> boxes = {{Vec3(2.03, 1.07, 0.61), Vec3(0.8, 1.3, 1.22), 0.0},
                                         {Vec3(4.12, 2.66, 1.04), Vec3(0.54, 0.54, 2.08), 0.4},
                                         {Vec3(1.18, 3.13, 0.43), Vec3(1.46, 0.34, 0.86), -0.9}};
  return boxes;
}

const char* const kRoomHeader =
    "bounds: {min: [0, 0, 0], max: [6, 4, 2.5]}\n"
    "enclosed: true\n"
    "start: {position: [0.7, 0.6, 1.0], yaw: 0.4}\n";

WorldSpec RoomWithPrimitiveBoxes() {
  std::string yaml = std::string(kRoomHeader) + "obstacles:\n";
  for (const Box& b : RoomBoxes()) {
    yaml += fmt::format("  - {{type: box, center: [{}, {}, {}], size: [{}, {}, {}], yaw: {}}}\n",
                        b.center_W.x(), b.center_W.y(), b.center_W.z(), b.size_m.x(), b.size_m.y(),
                        b.size_m.z(), b.yaw_rad);
  }
  return io::ParseWorldYaml(yaml, "primitives.yaml", ".", 0.1, 1e8);
}

std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("eaae_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

std::string LoadError(const std::filesystem::path& world_file) {
  try {
    io::LoadWorldSpec(world_file.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::unique_ptr<OccupancyMap> ScanMap(const World& world, const std::vector<Vec3>& poses,
                                      const std::vector<Quat>& attitudes) {
  const DepthCamera camera{CameraParams{}};
  auto map = MakeOccupancyMap(MapParams{}, world.bounds());
  RandomStream rng(1, "sensor");
  for (const Vec3& p : poses) {
    for (const Quat& q : attitudes) {
      const DepthFrame f = camera.Capture(world, p, q, rng);
      map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
    }
  }
  return map;
}

MapDifference CompareMaps(const OccupancyMap& a, const OccupancyMap& b) {
  MapDifference d;
  for (std::int64_t i = 0; i < a.geometry().size(); ++i) {
    d.differ += a.State(i) != b.State(i) ? 1 : 0;
    d.known += a.State(i) != VoxelState::kUnknown ? 1 : 0;
  }
  return d;
}

}  // namespace eaae::test
