#include "eaae/mission/battery_budget.hpp"

#include <algorithm>

#include "eaae/mission/mission.hpp"

namespace eaae {
namespace {

constexpr double kFloorSearch_m = 100.0;  // how far below the start a floor is looked for

}  // namespace

BatteryBudgeter::BatteryBudgeter(const BatteryParams& battery, const MissionParams& mission,
                                 const QuadrotorParams& quad, const World& world)
    : BatteryBudgeter(battery, mission, quad, world, world.start_p_W(), world.start_yaw_rad()) {}

BatteryBudgeter::BatteryBudgeter(const BatteryParams& battery, const MissionParams& mission,
                                 const QuadrotorParams& quad, const World& world,
                                 const Vec3& home_W, double home_yaw_rad)
    : model_(battery),
      avionics_w_(battery.avionics_power_w),
      reserve_fraction_(battery.reserve_fraction),
      capacity_j_(battery.capacity_j),
      safety_margin_(battery.safety_margin),
      landing_speed_mps_(mission.landing_speed_mps),
      hover_w_(quad.power.TotalPower_W(Vec4::Constant(quad.HoverOmega()))),
      home_W_(home_W),
      home_yaw_rad_(home_yaw_rad) {
  const auto down = world.Raycast(home_W_, -Vec3::UnitZ(), kFloorSearch_m);
  floor_z_m_ = down ? home_W_.z() - *down : world.bounds().min_W.z();
  touchdown_W_ = Vec3(home_W_.x(), home_W_.y(), floor_z_m_ + mission.touchdown_height_m);
}

double BatteryBudgeter::CellsEnergyAt(double soc, double rotor_j, double duration_s) const {
  if (duration_s <= 0.0) return 0.0;
  return model_.EnergyFor(soc, rotor_j / duration_s + avionics_w_, duration_s);
}

double BatteryBudgeter::AvailableJ(double soc) const {
  return (soc - reserve_fraction_) * capacity_j_;
}

double BatteryBudgeter::SafetyFactor(double mean_prediction_error) const {
  return 1.0 + safety_margin_ + kErrorMargins * mean_prediction_error;
}

double BatteryBudgeter::LandingDuration_s() const {
  const double dz = std::max(0.0, home_W_.z() - touchdown_W_.z());
  return std::max(kMinLanding_s, dz / landing_speed_mps_);
}

double BatteryBudgeter::LandingJ(double soc) const {
  const double duration_s = LandingDuration_s();
  return CellsEnergyAt(soc, hover_w_ * duration_s, duration_s);
}

EnergyBudget BatteryBudgeter::Budget(double soc, double mean_prediction_error) const {
  EnergyBudget b;
  b.home_W = home_W_;
  b.home_yaw_rad = home_yaw_rad_;
  b.available_j = AvailableJ(soc);
  b.safety_factor = SafetyFactor(mean_prediction_error);
  b.landing_j = LandingJ(soc);
  b.cells_j = [this, soc](double rotor_j, double duration_s) {
    return CellsEnergyAt(soc, rotor_j, duration_s);
  };
  return b;
}

}  // namespace eaae
