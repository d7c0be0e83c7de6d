#pragma once
// A rotor whose thrust and power change with the air through it (docs/plant.md): blade-element
// theory with uniform inflow for the thrust coefficient, Glauert's momentum theory for the
// inflow in edgewise and axial flight, an induced power factor and the profile power's growth
// with advance ratio. Fitted so that in hover it is the paper's rotor exactly: the thrust map's
// thrust and P(w). World-side: only the plant flies it.
#include "eaae/core/params.hpp"
#include "eaae/core/types.hpp"

namespace eaae {

struct RotorAeroParams {
  /// paper: the thrust map and P(w) at any airspeed (the model's rotor); momentum: this model.
  enum class Model { kPaper, kMomentum };
  Model model{Model::kPaper};
  static constexpr Choice<Model> kModels[] = {{Model::kPaper, "paper"},
                                              {Model::kMomentum, "momentum"}};
  double radius_m{0.0635};  ///< a 5-inch propeller (docs/plant.md says why)
  int blade_count{3};
  double chord_m{0.011};            ///< mean blade chord
  double lift_slope_per_rad{5.73};  ///< the blade sections' lift-curve slope
  double profile_drag_coefficient{0.02};
  double induced_power_factor{1.15};  ///< kappa: real induced power over momentum theory's
  double air_density_kgpm3{1.225};    ///< ISA sea level

  void Validate() const { ValidateFields(*this, "plant.rotor"); }
  /// Blade area over disk area: B c / (pi R).
  double Solidity() const { return blade_count * chord_m / (M_PI * radius_m); }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(ChoiceParam<Model>{"model", &model, kModels,
                                "the plant's rotors: paper (thrust map and P(w) at any airspeed) "
                                "or momentum (Glauert inflow, blade element)"});
    a->Visit(Param{"radius_m", &radius_m, Closed(0.01, 2), "rotor radius, m"});
    a->Visit(Param{"blade_count", &blade_count, Closed(2, 8), "blades per rotor"});
    a->Visit(Param{"chord_m", &chord_m, Closed(0.001, 0.5), "mean blade chord, m"});
    a->Visit(Param{"lift_slope_per_rad", &lift_slope_per_rad, Closed(1, 7),
                   "blade sections' lift-curve slope, 1/rad"});
    a->Visit(Param{"profile_drag_coefficient", &profile_drag_coefficient, Closed(0, 0.2),
                   "blade sections' mean profile drag coefficient"});
    a->Visit(Param{"induced_power_factor", &induced_power_factor, Closed(1, 2),
                   "induced power over momentum theory's ideal (kappa)"});
    a->Visit(
        Param{"air_density_kgpm3", &air_density_kgpm3, Closed(0.5, 1.5), "air density, kg/m^3"});
  }
};

/// The rotor of RotorAeroParams against the paper's, at one rotor speed and airflow.
class RotorAero {
 public:
  /// `thrust_coefficient_n_s2`: the thrust map's c2 (thrust = c2 w^2 in hover), N s^2/rad^2.
  /// ParameterError when the blades cannot give that thrust coefficient (it would ask for
  /// more than the pitch the blade element gives at the hover inflow).
  RotorAero(const RotorAeroParams& params, double thrust_coefficient_n_s2);

  struct Flow {
    double thrust_ratio{1.0};   ///< thrust over the thrust map's at this speed
    double extra_power_w{0.0};  ///< power over P(w) at this speed, W
    double inflow_ratio{0.0};   ///< lambda = (V_c + v_i) / (w R)
  };
  /// At rotor speed omega (rad/s) with the air meeting the disk at `edgewise_mps` along it and
  /// `axial_mps` through it (positive climbing: the air comes from above).
  Flow At(double omega_radps, double edgewise_mps, double axial_mps) const;

  /// Glauert's inflow ratio for a thrust coefficient, advance ratio mu and axial inflow ratio
  /// lambda_c: the root of lambda = lambda_c + C_T / (2 sqrt(mu^2 + lambda^2)).
  static double Inflow(double thrust_coefficient, double mu, double lambda_c);

  double hover_thrust_coefficient() const { return ct_hover_; }
  double hover_inflow_ratio() const { return lambda_hover_; }
  double collective_pitch_rad() const { return theta0_; }

 private:
  RotorAeroParams p_;
  double area_m2_, sigma_, ct_hover_, lambda_hover_, theta0_;
};

}  // namespace eaae
