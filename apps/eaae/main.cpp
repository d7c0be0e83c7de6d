// eaae command-line entry point: the only place that parses command lines.
#include <fmt/format.h>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"eaae: energy-aware autonomous exploration for quadrotors (EAAE, ICUAS 2026)"};
  app.set_version_flag("--version",
                       fmt::format("eaae {} ({})", eaae::Version(), eaae::GitCommit()));
  app.require_subcommand(1);
  std::map<CLI::App*, eaae::cli::Runner> runners;
  auto add = [&](eaae::cli::Runner (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    eaae::cli::Runner r = adder(app);
    runners[app.get_subcommands({})[before]] = std::move(r);
  };
  add(&eaae::cli::AddWorldsCommand);
  add(&eaae::cli::AddEnergyCommand);
  add(&eaae::cli::AddScanCommand);
  add(&eaae::cli::AddDecideCommand);
  add(&eaae::cli::AddRunCommand);
  add(&eaae::cli::AddBatchCommand);
  add(&eaae::cli::AddReportCommand);
  add(&eaae::cli::AddConfigCommand);
  add(&eaae::cli::AddViewCommand);
  add(&eaae::cli::AddPlantCommand);
  add(&eaae::cli::AddExportCommand);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const std::exception& e) {
    // A validator's own failure on a value: the command line's fault, said in one line.
    std::fprintf(stderr, "eaae: %s\n", e.what());
    return 2;
  }
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
    return 2;
  } catch (const eaae::InputError& e) {
    std::fprintf(stderr, "eaae: %s\n", e.what());
    return 2;
  } catch (const eaae::ParameterError& e) {
    std::fprintf(stderr, "eaae: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    // What is left is a run-time failure (a file that cannot be written, memory), not input.
    std::fprintf(stderr, "eaae: error: %s\n", e.what());
    return 1;
  } catch (...) {
    // Nothing may escape as an abort (std::terminate), whatever a library throws.
    std::fprintf(stderr, "eaae: error: unknown exception\n");
    return 1;
  }
}
