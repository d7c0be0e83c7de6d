#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "eaae/core/timing.hpp"
#include "eaae/dynamics/quadrotor_params.hpp"
#include "eaae/io/map_io.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/frontiers.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "parse_util.hpp"

namespace eaae::cli {

Runner AddScanCommand(CLI::App& app) {
  struct Options {
    std::string world;
    std::string pose;
    std::string out;
    std::string backend{"native"};
    bool json{false};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("scan", "Integrate one depth frame taken at a pose into an empty map");
  cmd->add_option("--world", o->world, kWorldOptionHelp)->required();
  cmd->add_option("--pose", o->pose, "camera pose X,Y,Z,YAW (m, m, m, rad)")->required();
  cmd->add_option("--out", o->out, "write the map as an OctoMap binary file (.bt)");
  cmd->add_option("--backend", o->backend, "map backend: native or octomap")
      ->check(CLI::IsMember({"native", "octomap"}));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const std::vector<double> pose = ParseNumberList(o->pose, 4, "--pose");
    MapParams map_params;
    map_params.backend = o->backend == "octomap" ? MapBackend::kOctomap : MapBackend::kNative;
    const World world(io::LoadWorldSpec(o->world, map_params.resolution_m, map_params.max_voxels));
    const DepthCamera camera{CameraParams{}};
    RandomStream rng(1, "sensor");
    const Vec3 p(pose[0], pose[1], pose[2]);
    CheckPose(world, p, QuadrotorParams{}.collision_radius_m, "--pose");  // as decide does
    const Stopwatch sensing;
    const DepthFrame frame = camera.Capture(world, p, YawAttitude(pose[3]), rng);
    const double sensing_ms = sensing.ElapsedMs();
    auto map = MakeOccupancyMap(map_params, world.bounds());
    ScanUpdate update;
    const Stopwatch mapping;
    map->Integrate(frame.origin_W, frame.hits_W, frame.free_ends_W, &update);
    const double mapping_ms = mapping.ElapsedMs();
    FrontierSet frontiers(map->geometry());
    frontiers.Update(*map, update.changed);
    const MapCounts c = map->Counts();
    if (!o->out.empty()) io::WriteBt(*map, o->out);
    if (o->json) {
      nlohmann::json j;
      j["free_voxels"] = c.free;
      j["occupied_voxels"] = c.occupied;
      j["unknown_voxels"] = c.unknown;
      j["frontier_voxels"] = frontiers.size();
      j["known_fraction"] = c.known_fraction();
      j["hits"] = frame.hits_W.size();
      j["backend"] = map->backend_name();
      j["timing_ms"] = {{"sensing", sensing_ms}, {"mapping", mapping_ms}};
      fmt::print("{}\n", j.dump());
    } else {
      fmt::print("world            {} ({} backend)\n", world.name(), map->backend_name());
      fmt::print("returns          {} of {} rays\n", frame.hits_W.size(),
                 camera.params().width * camera.params().height);
      fmt::print("voxels           {} free, {} occupied, {} unknown ({:.2f}% known)\n", c.free,
                 c.occupied, c.unknown, 100.0 * c.known_fraction());
      fmt::print("frontier voxels  {}\n", frontiers.size());
      fmt::print("time             {:.2f} ms sensing, {:.2f} ms mapping\n", sensing_ms, mapping_ms);
      if (!o->out.empty()) fmt::print("map written to   {}\n", o->out);
    }
    return 0;
  };
}

}  // namespace eaae::cli
