#pragma once
// Dryden turbulence in the MIL-F-8785C low-altitude form (docs/plant.md): each gust component
// a linear filter of white noise whose spectrum is the Dryden form, stepped by its exact
// discretisation, so that its variance and autocorrelation are the model's at any step.
#include <cstdint>

#include "eaae/core/random.hpp"
#include "eaae/core/types.hpp"

namespace eaae {

/// Scale lengths and intensities of the three gust components: u along the mean airspeed
/// (horizontal), v across it (horizontal), w vertical.
struct DrydenScales {
  Vec3 length_m{Vec3::Zero()};   ///< L_u, L_v, L_w
  Vec3 sigma_mps{Vec3::Zero()};  ///< sigma_u, sigma_v, sigma_w
};

/// MIL-F-8785C low altitude, from the height (clamped to 10..1000 ft, the form's range) and the
/// wind speed at 20 ft: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (h in ft);
/// sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
DrydenScales MilF8785cLowAltitude(double height_m, double wind_20ft_mps);

class DrydenTurbulence {
 public:
  /// `sigma_mps`: each component's standard deviation (u, v, w), or zero for the MIL form's
  /// from `wind_20ft_mps`; `min_airspeed_mps`: the speed the frozen field passes the UAV at
  /// least (Taylor's hypothesis fails in still air); gusts are drawn every `step_s`. The
  /// stream is the seed's "turbulence".
  DrydenTurbulence(double wind_20ft_mps, const Vec3& sigma_mps, double min_airspeed_mps,
                   double step_s, std::uint64_t seed);
  /// The gust velocity in W, m/s, once the field has advanced to t_s (in steps of step_s;
  /// t_s must not decrease), for a UAV at `height_m` moving through the air at `airspeed_W`
  /// (its velocity less the steady wind).
  Vec3 At(double t_s, double height_m, const Vec3& airspeed_W);
  /// The field's clock starts again at the next At (after the simulator's Reset to another
  /// time); its random state goes on.
  void Restart() { started_ = false; }
  /// The scales used for a UAV at that height.
  DrydenScales Scales(double height_m) const;

 private:
  void Draw(double height_m, const Vec3& airspeed_W);
  double wind_20ft_mps_;
  Vec3 sigma_mps_;
  double min_airspeed_mps_, step_s_;
  RandomStream rng_;
  // Unit-variance states: u first order; v and w two first-order lags in series, whose
  // stationary covariance is [[2, 1], [1, 1]] (docs/plant.md).
  double u_{0.0};
  Eigen::Vector2d v_{Eigen::Vector2d::Zero()}, w_{Eigen::Vector2d::Zero()};
  double next_s_{0.0};
  bool started_{false};
  Vec3 gust_W_{Vec3::Zero()};
};

}  // namespace eaae
