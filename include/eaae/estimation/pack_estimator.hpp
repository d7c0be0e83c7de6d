#pragma once
// The battery's state as the UAV can know it: from the power module's voltage and current
// samples, never from the plant's cells. A joint extended Kalman filter (Plett, "Extended Kalman
// filtering for battery management systems of LiPB-based HEV battery packs", J. Power Sources
// 134(2), 2004, part 3: joint state and parameter estimation) on the pack's first-order
// equivalent circuit (the Thevenin model of docs/plant.md, as the UAV believes its pack to be):
//
//   x = [s, v1, c, r]:  state of charge (charge basis, share of the estimated capacity), the
//                       polarisation pair's voltage, V, the capacity as a share of the rated
//                       one, the resistances (R0 and R1, as ageing grows both) as a multiple
//                       of the rated ones;
//   s' = s - I dt / (c Q),   v1' = e^(-dt/tau) v1 + (1 - e^(-dt/tau)) r R1 I,   c, r random walks;
//   V = OCV(s) - v1 - I r R0   (the measurement: the terminal voltage the module reads).
//
// The rated charge Q is the pack's label (the budget's capacity_j at 3.7 V a cell); R0 is the
// budget's cell_resistance_ohm. The open-circuit voltage is the LiPo chart (battery.hpp). An aged
// pack reads a lower voltage for the charge drawn than a new one would: the filter takes that as
// less capacity (where the chart is steep) and a higher resistance (where the current changes).
// What the budget needs follows: the charge left above the cut-off voltage at the expected load,
// and the energy the terminals give down to it.
#include <cmath>

#include "eaae/core/params.hpp"
#include "eaae/core/types.hpp"

namespace eaae {

struct PackEstimatorParams {
  /// With estimation and the battery on: the budget reads the pack's state from this filter
  /// (off: it counts the metered energy against its model's capacity).
  bool enabled{true};
  /// Per cell, under load: the terminal voltage at which the pack is empty (the ESC's or the
  /// flight controller's low-voltage cut-off, set on the vehicle), V.
  double cutoff_v{3.3};
  /// The polarisation pair the UAV assumes, per cell: typical values for a 1.3-2 Ah high-rate
  /// LiPo cell (docs/plant.md); a real vehicle's come from a pulse test of its pack.
  double r1_ohm{0.005};
  double c1_f{3000.0};
  double soc_prior_sigma{0.03};        ///< a pack charged full before each sortie
  double capacity_prior_sigma{0.15};   ///< about the rated capacity, share
  double resistance_prior_sigma{0.5};  ///< about the rated resistances, multiple
  double voltage_sigma_v{0.05};        ///< a sample's voltage against the circuit's, V
  double current_sigma_a{0.2};         ///< a sample's current error (drives the charge), A
  double capacity_walk_per_sqrt_s{1e-4};
  double resistance_walk_per_sqrt_s{1e-3};
  /// The expected load is the metered power smoothed over this time, s.
  double load_tau_s{30.0};
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"enabled", &enabled, Finite(),
                   "the budget reads the pack's charge from its voltage and current (with "
                   "estimation and the battery)"});
    a->Visit(Param{"cutoff_v", &cutoff_v, Closed(2.5, 4.0),
                   "cell voltage under load at which the pack is empty, V"});
    a->Visit(
        Param{"r1_ohm", &r1_ohm, Closed(0, 1), "assumed polarisation resistance per cell, ohm"});
    a->Visit(
        Param{"c1_f", &c1_f, OpenClosed(0, 1e7), "assumed polarisation capacitance per cell, F"});
    a->Visit(Param{"soc_prior_sigma", &soc_prior_sigma, OpenClosed(0, 1),
                   "the state of charge's standard deviation at take-off"});
    a->Visit(Param{"capacity_prior_sigma", &capacity_prior_sigma, OpenClosed(0, 1),
                   "the capacity's prior standard deviation, share of the rated"});
    a->Visit(Param{"resistance_prior_sigma", &resistance_prior_sigma, OpenClosed(0, 10),
                   "the resistances' prior standard deviation, multiple of the rated"});
    a->Visit(Param{"voltage_sigma_v", &voltage_sigma_v, OpenClosed(0, 5),
                   "a voltage sample's difference from the circuit's, standard deviation, V"});
    a->Visit(Param{"current_sigma_a", &current_sigma_a, Closed(0, 50),
                   "a current sample's error, standard deviation, A"});
    a->Visit(Param{"capacity_walk_per_sqrt_s", &capacity_walk_per_sqrt_s, Closed(0, 1),
                   "the capacity's random walk, share/sqrt(s)"});
    a->Visit(Param{"resistance_walk_per_sqrt_s", &resistance_walk_per_sqrt_s, Closed(0, 1),
                   "the resistances' random walk, multiple/sqrt(s)"});
    a->Visit(Param{"load_tau_s", &load_tau_s, OpenClosed(0, 1e4),
                   "smoothing time of the expected load, s"});
  }
  void Validate() const { ValidateFields(*this, "estimation.pack"); }
};

/// What the pack is rated at, from the budget's battery section.
struct PackRating {
  int series{4};
  double capacity_ah{1.8};
  double r0_ohm{0.01};  ///< per cell
};

/// Copyable: the filter's state and the expected load.
struct PackEstimate {
  Vec4 x{1.0, 0.0, 1.0, 1.0};  ///< s, v1 (V), c, r
  Eigen::Matrix4d P{Eigen::Matrix4d::Zero()};
  double load_w{0.0};  ///< the metered power, smoothed
  int samples{0};
  double soc() const { return x[0]; }
  double soc_sigma() const { return std::sqrt(P(0, 0)); }
  double capacity_share() const { return x[2]; }
  double capacity_sigma() const { return std::sqrt(P(2, 2)); }
  double resistance_factor() const { return x[3]; }
};

class PackEstimator {
 public:
  /// Throws ParameterError for parameters out of range.
  PackEstimator(const PackEstimatorParams& params, const PackRating& rating);
  const PackEstimatorParams& params() const { return params_; }
  /// A pack charged full at take-off, loaded by `load_w` (the first expected load); keeps the
  /// capacity and resistance learnt (`before`, when given: the same pack recharged).
  PackEstimate Fresh(double load_w, const PackEstimate* before = nullptr) const;
  /// One sample of the power module, `dt_s` after the last.
  void Update(double voltage_v, double current_a, double dt_s, PackEstimate* e) const;

  /// The pack's open-circuit voltage at a state of charge, V.
  double OpenCircuitVoltage(double soc) const;
  /// Rated charge, C.
  double RatedCharge_C() const { return rated_c_; }
  /// The terminal voltage at steady load `load_w` (the polarisation pair settled), V; 0 when
  /// the pack cannot give that power at this charge.
  double TerminalVoltage(double soc, double load_w, double resistance_factor) const;
  /// The state of charge at which the terminal voltage at `load_w` reaches the cut-off.
  double CutoffSoc(double load_w, double resistance_factor) const;
  /// The energy the terminals give at `load_w` from `soc_from` down to `soc_to`, with the
  /// capacity share `c`, J (0 when soc_to >= soc_from).
  double TerminalEnergyJ(double soc_from, double soc_to, double c, double load_w,
                         double resistance_factor) const;

 private:
  PackEstimatorParams params_;
  PackRating rating_;
  double rated_c_, r0_, r1_, tau_s_, cutoff_v_;
};

/// A LiPo cell's nominal voltage, V: how a pack's rated energy (capacity_j) names its charge.
inline constexpr double kLipoNominalCell_V = 3.7;

}  // namespace eaae
