#include "eaae/dynamics/cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "eaae/dynamics/battery.hpp"

namespace eaae {

EquivalentCircuit::EquivalentCircuit(const CellParams& params) : params_(params) {
  params_.Validate();
  const double n = params_.series;
  capacity_c_ = params_.capacity_ah * 3600.0 * params_.capacity_factor;
  r0_ = n * params_.r0_ohm * params_.resistance_factor;
  r1_ = n * params_.r1_ohm * params_.resistance_factor;
  tau_s_ = params_.r1_ohm * params_.resistance_factor * params_.c1_f;  // per cell = pack
  cutoff_v_ = n * params_.cutoff_v;
}

CellState EquivalentCircuit::Full() const {
  CellState s;
  s.voltage_v = OpenCircuitVoltage(1.0);
  return s;
}

double EquivalentCircuit::StateOfCharge(const CellState& s) const {
  return std::clamp(1.0 - s.charge_used_c / capacity_c_, 0.0, 1.0);
}

double EquivalentCircuit::OpenCircuitVoltage(double soc) const {
  return params_.series * ChartVoltage(kLipoCellOcv_V, soc);
}

void EquivalentCircuit::Step(double power_w, double dt_s, CellState* s) const {
  if (s->cut_off) {
    s->current_a = 0.0;
    return;
  }
  const double e = OpenCircuitVoltage(StateOfCharge(*s)) - s->v1_v;
  const double i = e > 0.0 ? LoadCurrent(e, r0_, power_w) : std::numeric_limits<double>::infinity();
  if (!std::isfinite(i)) {  // the power cannot be drawn
    s->cut_off = true;
    s->current_a = 0.0;
    s->voltage_v = cutoff_v_;
    return;
  }
  s->current_a = i;
  s->voltage_v = e - i * r0_;
  if (s->voltage_v <= cutoff_v_) {
    s->cut_off = true;
    return;
  }
  const double decay = tau_s_ > 0.0 ? std::exp(-dt_s / tau_s_) : 0.0;
  s->v1_v = s->v1_v * decay + i * r1_ * (1.0 - decay);
  s->charge_used_c += i * dt_s;
}

}  // namespace eaae
