// The fuzzers' mesh findings (fuzz/regressions/) as a user meets them: `eaae scan` on a world
// holding each exits 2 within 30 s, with one line on stderr naming the world and the mesh.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "cli_runner.hpp"

namespace eaae::test {
namespace {

constexpr double kWithinS = 30.0;  // the bound on a refusal

TEST(MeshBounds, ScanOnAWorldOfEachFuzzFindingExitsTwoInBoundedTime) {
  const std::string dir = TempDir("mesh_bounds");
  const std::filesystem::path regressions =
      std::filesystem::path(EAAE_SOURCE_DIR) / "fuzz" / "regressions";
  for (const char* mesh : {"mesh_dae/collada_grows_past_9GB.dae", "mesh_ply/ply_hangs.ply",
                           "mesh_stl/stl_leaks.stl"}) {
    SCOPED_TRACE(mesh);
    const std::string path = (regressions / mesh).string();
    const std::string world = dir + "/fz.yaml";
    WriteFile(world,
              "name: fz\nbounds: {min: [-5, -5, 0], max: [5, 5, 2]}\n"
              "start: {position: [0, 0, 1], yaw: 0}\nmeshes:\n  - {file: " +
                  path + "}\n");
    const auto t0 = std::chrono::steady_clock::now();
    const CliResult r = RunCli("scan --world " + world + " --pose 0,0,1,0 --json");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_LT(s, kWithinS);
    EXPECT_EQ(r.err.rfind("eaae: ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_NE(r.err.find("fz.yaml:5"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

}  // namespace
}  // namespace eaae::test
