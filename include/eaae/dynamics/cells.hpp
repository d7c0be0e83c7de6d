#pragma once
// The plant's battery: a LiPo pack of `series` cells as a first-order equivalent circuit (the
// Thevenin model of Chen and Rincon-Mora, IEEE Trans. Energy Conversion 21(2), 2006, with one RC
// pair): open-circuit voltage against the charge left, a series resistance R0 and one
// polarisation pair R1 || C1. A load of P watts at the terminals draws the current I with
//
//   V = OCV(q) - v1 - I R0,   P = V I,   dv1/dt = I / C1 - v1 / (R1 C1),   dq/dt = -I,
//
// and the pack is empty when V under load reaches the cut-off voltage (or P can no longer be
// drawn at all), not when the charge reaches zero. Ageing scales capacity and resistances.
// The model's battery (battery.hpp) is the planner's; this one is the truth a mission flies on.
#include "eaae/core/params.hpp"

namespace eaae {

struct CellParams {
  bool enabled{false};  ///< off: the plant's battery is the model's (no cut-off)
  int series{4};        ///< cells in series: the reference pack is 4S
  /// Charge when new, Ah: the reference Tattu 4S 1800 mAh (shared/reference/quadrotor.yaml).
  double capacity_ah{1.8};
  /// Per cell, ohm: series resistance and the polarisation pair. Typical values for a 1.3-2 Ah
  /// high-rate LiPo cell (no datasheet gives them; a balance charger measures a pack's R0, and
  /// R1 C1 = 15 s is the order of the relaxation seen after a current step).
  double r0_ohm{0.010};
  double r1_ohm{0.005};
  double c1_f{3000.0};
  double cutoff_v{3.3};           ///< per cell, under load: the pack is empty there
  double capacity_factor{1.0};    ///< ageing: the share of capacity_ah left
  double resistance_factor{1.0};  ///< ageing: R0 and R1 grow by this

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"enabled", &enabled, Finite(),
                   "an equivalent-circuit pack with a cut-off (off: the model's battery)"});
    a->Visit(Param{"series", &series, Closed(1, 24), "cells in series"});
    a->Visit(Param{"capacity_ah", &capacity_ah, OpenClosed(0, 1000), "charge when new, Ah"});
    a->Visit(Param{"r0_ohm", &r0_ohm, Closed(0, 1), "series resistance per cell, ohm"});
    a->Visit(Param{"r1_ohm", &r1_ohm, Closed(0, 1), "polarisation resistance per cell, ohm"});
    a->Visit(Param{"c1_f", &c1_f, OpenClosed(0, 1e7), "polarisation capacitance per cell, F"});
    a->Visit(Param{"cutoff_v", &cutoff_v, Closed(2.5, 4.0),
                   "cell voltage under load at which the pack is empty, V"});
    a->Visit(Param{"capacity_factor", &capacity_factor, OpenClosed(0, 1),
                   "ageing: share of the capacity left"});
    a->Visit(Param{"resistance_factor", &resistance_factor, Closed(1, 10),
                   "ageing: growth of R0 and R1"});
  }
  void Validate() const { ValidateFields(*this, "plant.cells"); }
};

/// What changes in the pack: all a copy needs to fly on.
struct CellState {
  double charge_used_c{0.0};  ///< drawn since full, C
  double v1_v{0.0};           ///< across the polarisation pair, V
  double current_a{0.0};      ///< of the last step, A
  double voltage_v{0.0};      ///< at the terminals in the last step, V (open-circuit before one)
  bool cut_off{false};        ///< the voltage under load reached cut-off: empty
};

class EquivalentCircuit {
 public:
  /// Throws ParameterError for parameters out of range.
  explicit EquivalentCircuit(const CellParams& params);
  const CellParams& params() const { return params_; }
  /// A full pack at rest.
  CellState Full() const;
  /// Charge left, share of the aged capacity, in [0, 1].
  double StateOfCharge(const CellState& s) const;
  /// Pack open-circuit voltage at a state of charge, V (the LiPo chart of battery.hpp,
  /// kLipoCellOcv_V, which is on a charge basis).
  double OpenCircuitVoltage(double soc) const;
  double R0() const { return r0_; }  ///< pack, ohm
  double R1() const { return r1_; }  ///< pack, ohm
  double Tau() const { return tau_s_; }
  /// Draws `power_w` at the terminals for `dt_s` (the current held over the step, the RC pair
  /// and the charge advanced exactly for it). Sets `cut_off` when the voltage under load is at
  /// or below cut-off or the power cannot be drawn (OCV - v1 < 2 sqrt(R0 P)); a cut-off pack
  /// stays so and draws nothing.
  void Step(double power_w, double dt_s, CellState* s) const;

 private:
  CellParams params_;
  double capacity_c_, r0_, r1_, tau_s_, cutoff_v_;
};

}  // namespace eaae
