#include <fmt/format.h>

#include <chrono>
#include <memory>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/experiments/run_mcap.hpp"

namespace eaae::cli {

Runner AddExportCommand(CLI::App& app) {
  struct Options {
    std::string dir, mcap, compression;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a run folder (or a team's) in another format: --mcap, for Foxglove");
  cmd->add_option("DIR", o->dir, "a run folder written by eaae run (or a team's)")->required();
  cmd->add_option("--mcap", o->mcap,
                  "write an MCAP log (docs/mcap.md) to FILE, default DIR/run.mcap")
      ->expected(0, 1)
      ->required();
  cmd->add_option(
         "--compression", o->compression,
         fmt::format("chunk compression: zstd or none (default {})",
                     io::mcap::ZstdAvailable() ? "zstd" : "none: no libzstd in this build"))
      ->check(CLI::IsMember({"zstd", "none"}));
  return [o]() {
    io::mcap::Compression c = io::mcap::DefaultCompression();
    if (o->compression == "none") c = io::mcap::Compression::kNone;
    if (o->compression == "zstd") {
      if (!io::mcap::ZstdAvailable()) {
        throw InputError("--compression", 0, "zstd: this build has no libzstd");
      }
      c = io::mcap::Compression::kZstd;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const McapExport e = ExportRunMcap(o->dir, o->mcap, c);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::uint64_t total = 0;
    for (const auto& [topic, n] : e.messages) total += n;
    fmt::print("{}: {:.2f} MB ({}), {} messages on {} channels, in {:.2f} s\n", e.file.string(),
               static_cast<double>(e.bytes) / 1e6, e.compression, total, e.messages.size(), s);
    for (const auto& [topic, n] : e.messages) fmt::print("  {} {}\n", topic, n);
    return 0;
  };
}

}  // namespace eaae::cli
