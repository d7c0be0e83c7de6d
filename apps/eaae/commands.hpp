#pragma once
// The eaae CLI: each command registers its options and returns its exit status.
#include <CLI/CLI.hpp>
#include <functional>

namespace eaae::cli {

using Runner = std::function<int()>;

Runner AddWorldsCommand(CLI::App& app);
Runner AddEnergyCommand(CLI::App& app);
Runner AddScanCommand(CLI::App& app);
Runner AddDecideCommand(CLI::App& app);
Runner AddRunCommand(CLI::App& app);
Runner AddBatchCommand(CLI::App& app);
Runner AddReportCommand(CLI::App& app);
Runner AddConfigCommand(CLI::App& app);
Runner AddViewCommand(CLI::App& app);
Runner AddPlantCommand(CLI::App& app);
Runner AddExportCommand(CLI::App& app);

}  // namespace eaae::cli
