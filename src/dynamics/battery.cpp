#include "eaae/dynamics/battery.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "eaae/core/error.hpp"
#include "eaae/dynamics/models.hpp"

namespace eaae {

void BatteryParams::Validate() const {
  ValidateFields(*this, "battery");
  if (critical_fraction > 0.0 && critical_fraction >= reserve_fraction) {
    throw ParameterError(fmt::format(
        "battery.critical_fraction = {} must be below battery.reserve_fraction = {} (or 0)",
        critical_fraction, reserve_fraction));
  }
}

BatteryModel::BatteryModel(const BatteryParams& params)
    : BatteryModel(params, std::vector<double>(kLipoCellOcv_V.begin(), kLipoCellOcv_V.end())) {}

BatteryModel::BatteryModel(const BatteryParams& params, std::vector<double> cell_ocv_V)
    : params_(params), cell_ocv_V_(std::move(cell_ocv_V)) {
  params_.Validate();
  if (cell_ocv_V_.size() < 2) throw ParameterError("battery: a cell curve needs two points");
  for (size_t i = 0; i < cell_ocv_V_.size(); ++i) {
    Require(std::isfinite(cell_ocv_V_[i]) && cell_ocv_V_[i] > 0.0, "battery.cell_ocv_V",
            cell_ocv_V_[i], "> 0");
    if (i > 0) {
      Require(cell_ocv_V_[i] >= cell_ocv_V_[i - 1], "battery.cell_ocv_V", cell_ocv_V_[i],
              "not below the point before");
    }
  }
}

double ChartVoltage(std::span<const double> cell_ocv_V, double soc) {
  const double s = std::clamp(soc, 0.0, 1.0) * static_cast<double>(cell_ocv_V.size() - 1);
  const size_t i = std::min(static_cast<size_t>(s), cell_ocv_V.size() - 2);
  const double f = s - static_cast<double>(i);
  return cell_ocv_V[i] + f * (cell_ocv_V[i + 1] - cell_ocv_V[i]);
}

double LoadCurrent(double source_v, double resistance_ohm, double load_w) {
  if (load_w <= 0.0) return 0.0;
  if (resistance_ohm <= 0.0) return load_w / source_v;
  const double disc = source_v * source_v - 4.0 * resistance_ohm * load_w;
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  return 2.0 * load_w / (source_v + std::sqrt(disc));
}

double BatteryModel::OpenCircuitVoltage(double soc) const {
  return params_.cell_count * ChartVoltage(cell_ocv_V_, soc);
}

double BatteryModel::Current(double soc, double load_w) const {
  return LoadCurrent(OpenCircuitVoltage(soc), PackResistance(), load_w);
}

double BatteryModel::CellPower(double soc, double load_w) const {
  return OpenCircuitVoltage(soc) * Current(soc, load_w);
}

double BatteryModel::EnergyFor(double soc, double load_w, double duration_s) const {
  constexpr double kStep_s = 0.1;
  BatteryState s;
  s.soc = soc;
  for (double t = 0.0; t < duration_s - 1e-12; t += kStep_s) {
    s = StepBattery(*this, s, load_w, std::min(kStep_s, duration_s - t));
    if (s.collapsed) return std::numeric_limits<double>::infinity();
  }
  return s.drawn_j;
}

BatteryState StepBattery(const BatteryModel& model, const BatteryState& state, double load_w,
                         double dt_s) {
  BatteryState next = state;
  if (state.collapsed) return next;
  const auto rate = [&](double soc) { return model.SocRate(soc, load_w); };
  const double soc = Rk4Step(rate, state.soc, dt_s);
  if (!std::isfinite(soc) || soc <= 0.0) {
    next.collapsed = true;
    next.soc = std::isfinite(soc) ? std::max(soc, 0.0) : 0.0;
    return next;
  }
  next.soc = soc;
  next.drawn_j += (state.soc - soc) * model.params().capacity_j;
  next.delivered_j += load_w * dt_s;
  return next;
}

}  // namespace eaae
