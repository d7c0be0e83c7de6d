#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/core/trajectory_csv.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/experiments/api.hpp"
#include "eaae/io/quadrotor_yaml.hpp"
#include "parse_util.hpp"

namespace eaae::cli {

Runner AddEnergyCommand(CLI::App& app) {
  struct Options {
    std::string trajectory;
    std::string quad;
    std::string config;
    bool json{false};
    double physics_hz{1000.0};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "energy",
      "Fly a reference trajectory offline with the quadrotor model and its geometric controller "
      "and print the predicted energy");
  cmd->add_option("--trajectory", o->trajectory, "trajectory CSV: t,x,y,z,vx,vy,vz,ax,ay,az,yaw")
      ->required();
  CLI::Option* quad_option = cmd->add_option(
      "--quad", o->quad, "quadrotor YAML (default: the built-in 0.752 kg reference)");
  cmd->add_option("--config", o->config,
                  "a run's config: its quadrotor is the model, and the trajectory is flown in its "
                  "plant too (the plant's energy beside the prediction)")
      ->excludes(quad_option);
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--physics-hz", o->physics_hz,
                  "RK4 physics rate, at least the 300 Hz control rate (default 1000)")
      ->check(FiniteRange(300.0, 100000.0));
  return [o]() {
    const std::optional<MissionConfig> config =
        o->config.empty()
            ? std::nullopt
            : std::optional<MissionConfig>(LoadMissionConfig(o->config, [](MissionConfig&) {}));
    const QuadrotorParams quad = config            ? config->quad
                                 : o->quad.empty() ? QuadrotorParams{}
                                                   : io::LoadQuadrotorYaml(o->quad);
    const auto samples = ReadTrajectoryCsv(o->trajectory);
    EnergyEstimate e;
    std::optional<PlantFlight> plant;
    try {
      e = PredictEnergy(quad, samples, o->physics_hz);
      if (config) plant = FlyInPlant(quad, config->plant, config->seed, samples, o->physics_hz);
    } catch (const ParameterError& err) {
      throw InputError(o->trajectory, 0, err.what());
    }
    if (o->json) {
      nlohmann::json j = EnergyJson(e);
      if (plant) j["plant"] = PlantFlightJson(*plant, e);
      fmt::print("{}\n", j.dump());
    } else {
      fmt::print("trajectory          {}\n", o->trajectory);
      fmt::print("duration            {:.3f} s\n", e.duration_s);
      fmt::print("predicted energy    {:.1f} J  (exact integral {:.1f} J)\n", e.energy_j,
                 e.energy_exact_j);
      fmt::print("mean / peak power   {:.1f} W / {:.1f} W\n", e.mean_power_w, e.peak_power_w);
      fmt::print("max position error  {:.3f} m\n", e.max_position_error_m);
      fmt::print("rotor saturated     {}\n", e.rotor_saturated ? "yes" : "no");
      if (e.diverged)
        fmt::print("WARNING: the controller diverged; energy covers the flight until then\n");
      if (plant) {
        fmt::print("plant energy        {:.1f} J  ({:.1f} W mean; the prediction is {:+.1f} %)\n",
                   plant->energy_j, plant->mean_power_w,
                   100.0 * PredictionRelativeError(*plant, e));
        fmt::print("plant position error {:.3f} m at most\n", plant->max_position_error_m);
      }
    }
    return e.diverged ? 1 : 0;
  };
}

}  // namespace eaae::cli
