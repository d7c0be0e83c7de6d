#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "eaae/experiments/api.hpp"
#include "parse_util.hpp"

namespace eaae::cli {

Runner AddPlantCommand(CLI::App& app) {
  struct Options {
    std::string config;
    double hover_s{60.0};
    bool json{false};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "plant",
      "Hover in a config's plant: the rotors' power as the model predicts it and as the plant "
      "flies it, and the pack's voltage, current and time to cut-off at that draw");
  cmd->add_option("--config", o->config, "a run's config (its quadrotor, plant and battery)")
      ->required();
  cmd->add_option("--hover", o->hover_s, "seconds of hover at 1 m (default 60)")
      ->check(FiniteRange(1.0, 3600.0));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const MissionConfig config = LoadMissionConfig(o->config, [](MissionConfig&) {});
    const PlantHover h = HoverInPlant(config, o->hover_s);
    if (o->json) {
      nlohmann::json j = {{"hover_s", h.hover_s},
                          {"model_power_w", h.model_power_w},
                          {"plant_power_w", h.plant_power_w},
                          {"rotors_drawn_w", h.rotors_drawn_w},
                          {"load_w", h.load_w},
                          {"cells", h.cells},
                          {"endurance_s", h.endurance_s}};
      if (h.cells) {
        j["full"] = {{"voltage_v", h.voltage_full_v}, {"current_a", h.current_full_a}};
        j["after_hover"] = {
            {"voltage_v", h.voltage_end_v}, {"current_a", h.current_end_a}, {"soc", h.soc_end}};
      }
      fmt::print("{}\n", j.dump(2));
      return 0;
    }
    fmt::print(
        "hover {:.0f} s at 1 m: rotors {:.1f} W predicted, {:.1f} W in the plant ({:+.1f} %)\n",
        h.hover_s, h.model_power_w, h.plant_power_w,
        100.0 * (h.plant_power_w / h.model_power_w - 1.0));
    fmt::print("drawn from the pack: {:.1f} W ({:.1f} W for the rotors, {:.1f} W of avionics)\n",
               h.load_w, h.rotors_drawn_w, h.load_w - h.rotors_drawn_w);
    if (h.cells) {
      fmt::print(
          "pack: {:.2f} V at {:.2f} A when full; {:.2f} V at {:.2f} A after {:.0f} s "
          "({:.1f} % charge left)\n",
          h.voltage_full_v, h.current_full_a, h.voltage_end_v, h.current_end_a, h.hover_s,
          100.0 * h.soc_end);
      fmt::print("cut-off at {:.2f} V after {:.1f} s ({:.1f} min) of that draw from full\n",
                 config.plant.cells.series * config.plant.cells.cutoff_v, h.endurance_s,
                 h.endurance_s / 60.0);
    } else {
      fmt::print(
          "no cells in the plant (plant.cells.enabled false): the model's battery, "
          "{:.0f} J on an energy basis, lasts {:.1f} s ({:.1f} min) at that draw\n",
          config.battery.capacity_j, h.endurance_s, h.endurance_s / 60.0);
    }
    return 0;
  };
}

}  // namespace eaae::cli
