#include "fuzz_entries.hpp"

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "eaae/core/error.hpp"
#include "eaae/core/trajectory_csv.hpp"
#include "eaae/experiments/results.hpp"
#include "eaae/experiments/run_mcap.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/mesh_io.hpp"
#include "eaae/io/quadrotor_yaml.hpp"
#include "eaae/io/sdf_world.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/grid.hpp"
#include "eaae/world/world.hpp"

namespace eaae::fuzz {
namespace {

std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Bad input must come back as one of the two error types the CLI turns into exit status 2.
template <typename F>
int Expect(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const ParameterError&) {
  }
  return 0;
}

// The COLLADA and SDF readers read files: the input goes to one of this process's own.
std::string AsFile(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("eaae-fuzz-" + std::to_string(getpid()) + ext);
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

// What a world does with a mesh: its scene, a ray and a distance.
void Use(const TriangleMesh& mesh) {
  const TriangleScene scene({mesh});
  (void)scene.FirstHit(Vec3::Zero(), Vec3::UnitX(), 5.0);
  (void)scene.Distance(Vec3::Zero(), 1.0);
}

// STL, OBJ and PLY are parsed from memory, as LoadMesh parses a file's bytes.
int Mesh(const std::uint8_t* data, std::size_t size, io::MeshFormat format) {
  return Expect([&] { Use(io::ParseMesh(Text(data, size), format, "fuzz.mesh")); });
}

// Well inside libFuzzer's -timeout and -rss_limit_mb (scripts/fuzz.sh): an input the importer
// cannot read within them is refused, as LoadMesh refuses it past its own limits.
constexpr io::ImporterLimits kFuzzImporterLimits{2.0, 256ull << 20};

// An SDF world's start search, coarser than the CLI's: it visits the floor as often as a world
// the size of the seeds' (10 x 8 m at 0.25 m), whatever size a mutated world has.
constexpr io::StartSearch kFuzzStartSearch{.max_points = 1280};

}  // namespace

int MeshStl(const std::uint8_t* data, std::size_t size) {
  return Mesh(data, size, io::MeshFormat::kStl);
}
int MeshObj(const std::uint8_t* data, std::size_t size) {
  return Mesh(data, size, io::MeshFormat::kObj);
}
int MeshPly(const std::uint8_t* data, std::size_t size) {
  return Mesh(data, size, io::MeshFormat::kPly);
}
int MeshDae(const std::uint8_t* data, std::size_t size) {
  const std::string path = AsFile(data, size, ".dae");
  Expect([&] { Use(io::LoadMesh(path, kFuzzImporterLimits)); });
  std::filesystem::remove(path);
  return 0;
}

int SdfWorld(const std::uint8_t* data, std::size_t size) {
  const std::string path = AsFile(data, size, ".world");
  Expect([&] {
    const WorldSpec spec = io::LoadWorldSpec(path, 0.1, 5e7, std::nullopt, kFuzzStartSearch);
    const World world(spec);
    (void)world.Raycast(world.start_p_W(), Vec3::UnitX(), 5.0);
  });
  std::filesystem::remove(path);
  return 0;
}

int WorldYaml(const std::uint8_t* data, std::size_t size) {
  return Expect([&] {
    // A small voxel budget: an absurd world must be refused, never allocated.
    const WorldSpec spec =
        io::ParseWorldYaml(Text(data, size), "fuzz.yaml", "/nonexistent", 0.1, 5e7);
    const World world(spec);
    const GridGeometry grid(world.bounds(), 0.1, 5e7);
    (void)world.Distance(world.start_p_W(), 1.0);
    (void)world.Raycast(world.start_p_W(), Vec3::UnitX(), 5.0);
  });
}

int Pcd(const std::uint8_t* data, std::size_t size) {
  return Expect([&] { (void)io::ParsePcd(Text(data, size), "fuzz.pcd"); });
}

int TrajectoryCsv(const std::uint8_t* data, std::size_t size) {
  return Expect([&] { (void)ParseTrajectoryCsv(Text(data, size), "fuzz.csv"); });
}

int ConfigYaml(const std::uint8_t* data, std::size_t size) {
  return Expect([&] {
    MissionConfig config;
    io::ApplyConfigYaml(Text(data, size), "fuzz.yaml", &config);
    config.Finalize();
    (void)io::ConfigToYaml(config);
  });
}

int QuadrotorYaml(const std::uint8_t* data, std::size_t size) {
  return Expect([&] { (void)io::ParseQuadrotorYaml(Text(data, size), "fuzz.yaml"); });
}

int ResultsCsv(const std::uint8_t* data, std::size_t size) {
  return Expect([&] { (void)ParseResultsCsv(Text(data, size), "results.csv"); });
}

// A run's MCAP log as view, report and read_run read it: the file checked record by record, then
// the run's channels read back.
int Mcap(const std::uint8_t* data, std::size_t size) {
  return Expect([&] { (void)ParseRunMcap(Text(data, size), "fuzz.mcap", ""); });
}

const std::vector<NamedEntry>& Entries() {
  static const std::vector<NamedEntry> kEntries{
      {"world_yaml", &WorldYaml},
      {"pcd", &Pcd},
      {"trajectory_csv", &TrajectoryCsv},
      {"config_yaml", &ConfigYaml},
      {"quadrotor_yaml", &QuadrotorYaml},
      {"results_csv", &ResultsCsv},
      {"mesh_stl", &MeshStl},
      {"mesh_obj", &MeshObj},
      {"mesh_ply", &MeshPly},
      {"mesh_dae", &MeshDae},
      {"sdf_world", &SdfWorld},
      {"mcap", &Mcap},
  };
  return kEntries;
}

}  // namespace eaae::fuzz
