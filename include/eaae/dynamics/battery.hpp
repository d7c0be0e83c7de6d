#pragma once
// The battery as a graybox cell model (after agilib's composable models): a LiPo pack of
// cell_count cells in series, each an open-circuit voltage that falls with the state of charge
// behind an internal resistance. A load of P watts draws the current I with (V_oc - I R) I = P,
// so the cells give V_oc I = P + I^2 R: more than the load by a resistive loss that grows with
// power. State of charge is on an energy basis: the fraction of capacity_j (the cells' energy
// at their open-circuit voltage) still in the cells, so it compares directly with
// reserve_fraction.
#include <array>
#include <limits>
#include <span>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/dynamics/power_meter.hpp"

namespace eaae {

struct BatteryParams {
  bool enabled{false};  ///< off: the paper's missions, no battery accounting or constraint
  /// The cells' energy when full, J. The reference quadrotor's Tattu 4S 1800 mAh pack at 14.8 V
  /// nominal (shared/reference/quadrotor.yaml: battery_energy_j).
  double capacity_j{95904.0};
  /// Never planned below: a decision or the flight home must leave at least this share.
  double reserve_fraction{0.2};
  /// On-board computer and sensors beside the rotors, W. 0 keeps the paper's energy; a real
  /// build draws about 10-20 W more (a Jetson-class computer 10-15 W, a depth camera 2-4 W).
  double avionics_power_w{0.0};
  int cell_count{4};  ///< the reference pack is 4S
  /// DC internal resistance per cell, ohm: an assumed typical value for a 1.3-2 Ah high-rate
  /// LiPo cell (not from a datasheet; a balance charger measures a pack's own).
  double cell_resistance_ohm{0.01};
  /// Margin on every predicted energy beyond what the measured prediction error asks.
  double safety_margin{0.05};
  /// How often, in flight, the plan home is re-made and checked against the battery, s.
  double home_check_period_s{1.0};
  /// A UAV away from home whose state of charge (as its budget knows it) falls to this, or
  /// whose way home keeps failing, brakes and lands where it is (termination `landed_away`).
  /// 0: never (it flies on until home, stuck or out of charge). Below reserve_fraction.
  double critical_fraction{0.0};
  /// What the budget knows of the energy drawn: the power module's readings.
  PowerMeterParams meter{};

  /// The `battery` section's fields (eaae/core/params.hpp).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"enabled", &enabled, Finite(), "battery-bounded missions (off: the paper's)"});
    a->Visit(Param{"capacity_j", &capacity_j, OpenClosed(0, 1e9), "cell energy when full, J"});
    a->Visit(Param{"reserve_fraction", &reserve_fraction, ClosedOpen(0, 1),
                   "share of capacity never planned below"});
    a->Visit(Param{"avionics_power_w", &avionics_power_w, Closed(0, 1000),
                   "computer and sensors beside the rotors, W"});
    a->Visit(Param{"cell_count", &cell_count, Closed(1, 24), "cells in series"});
    a->Visit(Param{"cell_resistance_ohm", &cell_resistance_ohm, Closed(0, 1),
                   "internal resistance per cell, ohm"});
    a->Visit(Param{"safety_margin", &safety_margin, Closed(0, 1),
                   "margin on predicted energies beyond the measured prediction error"});
    a->Visit(Param{"home_check_period_s", &home_check_period_s, Closed(0.1, 10),
                   "period of the in-flight check that the battery pays the way home, s"});
    a->Visit(Param{"critical_fraction", &critical_fraction, ClosedOpen(0, 1),
                   "state of charge at which a UAV away from home lands where it is (0: never); "
                   "below reserve_fraction"});
    a->Visit(Section{"meter", &meter,
                     "the power module: the pack's voltage and current as the budget reads them"});
  }
  void Validate() const;
};

/// Open-circuit voltage of one LiPo cell against state of charge: the resting voltages of the
/// AMPOW LiPo voltage chart (blog.ampow.com/lipo-voltage-chart), 4.20 V full to 3.27 V empty,
/// every 5 %, joined linearly. The chart is on a charge basis; here it is read on the energy basis
/// of the state of charge (the two differ by the voltage's variation, a few per cent).
inline constexpr std::array<double, 21> kLipoCellOcv_V = {3.27, 3.61, 3.69, 3.71, 3.73, 3.75, 3.77,
                                                          3.79, 3.80, 3.82, 3.84, 3.85, 3.87, 3.91,
                                                          3.95, 3.98, 4.02, 4.08, 4.11, 4.15, 4.20};

/// A cell's open-circuit voltage from a chart of equally spaced states of charge from 0 to 1
/// (at least two points), joined linearly; soc clamped to [0, 1], V.
double ChartVoltage(std::span<const double> cell_ocv_V, double soc);
/// The current a load of `load_w` draws from a source of `source_v` behind `resistance_ohm`:
/// the smaller root of (V - I R) I = P, the stable operating point (the larger one wastes most
/// power in R), A. 0 for no load; +infinity when V^2 < 4 R P (the voltage would collapse).
double LoadCurrent(double source_v, double resistance_ohm, double load_w);

class BatteryModel {
 public:
  /// The reference LiPo curve (kLipoCellOcv_V).
  explicit BatteryModel(const BatteryParams& params);
  /// Any cell curve: open-circuit volts at equally spaced states of charge from 0 to 1.
  BatteryModel(const BatteryParams& params, std::vector<double> cell_ocv_V);
  const BatteryParams& params() const { return params_; }
  /// Pack open-circuit voltage, V (soc clamped to [0, 1]).
  double OpenCircuitVoltage(double soc) const;
  double PackResistance() const { return params_.cell_count * params_.cell_resistance_ohm; }
  /// Current for a load, A; +infinity when the pack cannot deliver that power at this charge
  /// (V_oc^2 < 4 R P: the voltage would collapse).
  double Current(double soc, double load_w) const;
  /// Power taken from the cells for a load: load plus resistive loss, W (+inf as Current).
  double CellPower(double soc, double load_w) const;
  /// d soc / dt under a load, 1/s.
  double SocRate(double soc, double load_w) const {
    return -CellPower(soc, load_w) / params_.capacity_j;
  }
  /// The cells' energy a constant load takes over duration_s from soc (RK4 at 0.1 s), J.
  double EnergyFor(double soc, double load_w, double duration_s) const;

 private:
  BatteryParams params_;
  std::vector<double> cell_ocv_V_;
};

/// What changes: the charge left and the energy drawn so far.
struct BatteryState {
  double soc{1.0};
  double drawn_j{0.0};      ///< from the cells (load plus loss)
  double delivered_j{0.0};  ///< to the load
  bool collapsed{false};    ///< a load it could not deliver, or the charge ran out
};

/// One RK4 step of the state of charge under a constant load over dt_s.
BatteryState StepBattery(const BatteryModel& model, const BatteryState& state, double load_w,
                         double dt_s);

}  // namespace eaae
