// The plant's equivalent-circuit pack against known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "eaae/dynamics/battery.hpp"
#include "eaae/dynamics/cells.hpp"

namespace eaae {
namespace {

constexpr double kLoad_W = 130.0;  // the reference quadrotor's mean draw in a mission

CellParams Pack() {
  CellParams p;
  p.enabled = true;
  return p;
}

// Flies the pack at a constant power from full until cut-off; the time, s.
double TimeToCutOff(const EquivalentCircuit& c, double power_w, double dt_s) {
  CellState s = c.Full();
  double t = 0.0;
  while (!s.cut_off && t < 1e5) {
    c.Step(power_w, dt_s, &s);
    if (!s.cut_off) t += dt_s;
  }
  return t;
}

// The pack's ODE by classic RK4 on (charge drawn, v1) with the current solved at each stage: an
// integrator independent of EquivalentCircuit::Step's exact one. Cut-off time by linear
// interpolation of the terminal voltage, s.
double ReferenceTimeToCutOff(const EquivalentCircuit& c, double power_w, double dt_s) {
  const CellParams& p = c.params();
  const double q_c = p.capacity_ah * 3600.0 * p.capacity_factor;
  const double c1 = p.c1_f / p.series;
  auto current = [&](double q, double v1) {
    const double e = c.OpenCircuitVoltage(1.0 - q / q_c) - v1;
    return (e - std::sqrt(e * e - 4.0 * c.R0() * power_w)) / (2.0 * c.R0());
  };
  auto voltage = [&](double q, double v1) {
    return c.OpenCircuitVoltage(1.0 - q / q_c) - v1 - current(q, v1) * c.R0();
  };
  const double cutoff = p.series * p.cutoff_v;
  double q = 0.0, v1 = 0.0, t = 0.0, v = voltage(q, v1);
  while (t < 1e5) {
    auto f = [&](double qq, double vv, double* dq, double* dv) {
      const double i = current(qq, vv);
      *dq = i;
      *dv = i / c1 - vv / (c.R1() * c1);
    };
    double k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v;
    f(q, v1, &k1q, &k1v);
    f(q + 0.5 * dt_s * k1q, v1 + 0.5 * dt_s * k1v, &k2q, &k2v);
    f(q + 0.5 * dt_s * k2q, v1 + 0.5 * dt_s * k2v, &k3q, &k3v);
    f(q + dt_s * k3q, v1 + dt_s * k3v, &k4q, &k4v);
    const double qn = q + dt_s / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
    const double vn = v1 + dt_s / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double v_next = voltage(qn, vn);
    if (v_next <= cutoff) return t + dt_s * (v - cutoff) / (v - v_next);
    q = qn, v1 = vn, v = v_next, t += dt_s;
  }
  return t;
}

TEST(Cells, AConstantDrawReachesCutOffWhenTheCircuitSays) {
  const EquivalentCircuit c(Pack());
  const double reference = ReferenceTimeToCutOff(c, kLoad_W, 0.005);
  const double stepped = TimeToCutOff(c, kLoad_W, 0.01);
  EXPECT_NEAR(stepped, reference, 0.01 * reference);
  // Order of magnitude from the pack's energy: 1.8 Ah at about 15 V over 130 W is near 750 s;
  // the cut-off at 3.3 V a cell leaves some of it in the cells.
  EXPECT_GT(reference, 500.0);
  EXPECT_LT(reference, 760.0);
}

// Without resistance the time follows in closed form: the energy between full and the charge at
// which the chart reaches cut-off, Q * integral of OCV over the state of charge (exact for the
// piecewise-linear chart), over the power.
TEST(Cells, WithoutResistanceTheTimeIsTheChartsEnergyOverThePower) {
  CellParams p = Pack();
  p.r0_ohm = 0.0;
  p.r1_ohm = 0.0;
  p.cutoff_v = 3.65;  // between the chart's 3.61 (5 %) and 3.69 (10 %)
  for (const double capacity_factor : {1.0, 0.8}) {
    p.capacity_factor = capacity_factor;
    const EquivalentCircuit c(p);
    const std::size_t n = kLipoCellOcv_V.size() - 1;
    const double ds = 1.0 / static_cast<double>(n);
    // The state of charge at cut-off: on the 5 %..10 % segment.
    const double soc_cut =
        ds + ds * (p.cutoff_v - kLipoCellOcv_V[1]) / (kLipoCellOcv_V[2] - kLipoCellOcv_V[1]);
    double integral = 0.5 * (p.cutoff_v + kLipoCellOcv_V[2]) * (2 * ds - soc_cut);
    for (std::size_t k = 2; k < n; ++k) {
      integral += 0.5 * (kLipoCellOcv_V[k] + kLipoCellOcv_V[k + 1]) * ds;
    }
    const double q_c = p.capacity_ah * 3600.0 * capacity_factor;
    const double expected = q_c * p.series * integral / kLoad_W;
    EXPECT_NEAR(TimeToCutOff(c, kLoad_W, 0.01), expected, 0.001 * expected) << capacity_factor;
  }
}

TEST(Cells, ACurrentStepSagsTheVoltageByIR0AtOnceThenTheRcPairMore) {
  const EquivalentCircuit c(Pack());
  CellState s = c.Full();
  const double ocv = c.OpenCircuitVoltage(1.0);
  EXPECT_DOUBLE_EQ(s.voltage_v, ocv);
  c.Step(kLoad_W, 0.001, &s);
  EXPECT_NEAR(ocv - s.voltage_v, s.current_a * c.R0(), 1e-12);
  EXPECT_NEAR(s.voltage_v * s.current_a, kLoad_W, 1e-9);
  // Held for five time constants, the pair charges to I R1 (1 - e^-5), and the voltage falls by
  // that too, beyond what the charge drawn lowers the open-circuit voltage (the current creeps
  // up as the voltage falls: 0.5 % allowed).
  for (int k = 0; k < static_cast<int>(5 * c.Tau() / 0.01); ++k) c.Step(kLoad_W, 0.01, &s);
  const double charged = 1.0 - std::exp(-5.0);
  EXPECT_NEAR(s.v1_v, s.current_a * c.R1() * charged, 0.005 * s.current_a * c.R1());
  const double ocv_now = c.OpenCircuitVoltage(c.StateOfCharge(s));
  EXPECT_NEAR(ocv_now - s.voltage_v, s.current_a * (c.R0() + c.R1() * charged),
              0.005 * s.current_a * (c.R0() + c.R1()));
}

TEST(Cells, APowerThePackCannotGiveCutsItOffAndAgeingShortensTheFlight) {
  const EquivalentCircuit c(Pack());
  CellState s = c.Full();
  const double e = c.OpenCircuitVoltage(1.0);
  c.Step(1.01 * e * e / (4.0 * c.R0()), 0.01, &s);  // past the most the pack can deliver
  EXPECT_TRUE(s.cut_off);
  c.Step(kLoad_W, 0.01, &s);
  EXPECT_EQ(s.current_a, 0.0);
  EXPECT_EQ(s.charge_used_c, 0.0);
  CellParams aged = Pack();
  aged.capacity_factor = 0.8;
  aged.resistance_factor = 2.0;
  const double t_new = TimeToCutOff(c, kLoad_W, 0.01);
  const double t_aged = TimeToCutOff(EquivalentCircuit(aged), kLoad_W, 0.01);
  EXPECT_LT(t_aged, 0.8 * t_new);  // less charge, and more of it lost above cut-off
  EXPECT_GT(t_aged, 0.6 * t_new);
}

}  // namespace
}  // namespace eaae
