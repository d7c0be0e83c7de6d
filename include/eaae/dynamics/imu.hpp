#pragma once
// What the UAV's IMU measures of the plant: the specific force (acceleration less gravity) and
// the body rates, in the body frame, sampled at a rate with white noise and a bias that walks.
// The noise model is the continuous-time one of Kalibr's IMU noise model (Furgale et al.;
// a datasheet's noise density and bias instability map onto it): a sample's white noise has
// sigma = density * sqrt(rate), and the bias takes a step of random_walk * sqrt(1 / rate) per
// sample. World-side: it reads the truth and hands on only what a real IMU would.
#include <cstdint>

#include "eaae/core/params.hpp"
#include "eaae/core/random.hpp"
#include "eaae/dynamics/models.hpp"

namespace eaae {

struct ImuParams {
  double rate_hz{200.0};  ///< samples per second
  /// Continuous-time white noise densities: m/s^2/sqrt(Hz) and rad/s/sqrt(Hz).
  double accel_noise_density{0.0};
  double gyro_noise_density{0.0};
  /// Bias random walks: m/s^3/sqrt(Hz) and rad/s^2/sqrt(Hz); the bias starts at zero.
  double accel_bias_random_walk{0.0};
  double gyro_bias_random_walk{0.0};
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"rate_hz", &rate_hz, Closed(1, 10000), "samples per second"});
    a->Visit(Param{"accel_noise_density", &accel_noise_density, Closed(0, 10),
                   "accelerometer white noise density, m/s^2/sqrt(Hz)"});
    a->Visit(Param{"gyro_noise_density", &gyro_noise_density, Closed(0, 10),
                   "gyroscope white noise density, rad/s/sqrt(Hz)"});
    a->Visit(Param{"accel_bias_random_walk", &accel_bias_random_walk, Closed(0, 10),
                   "accelerometer bias random walk, m/s^3/sqrt(Hz)"});
    a->Visit(Param{"gyro_bias_random_walk", &gyro_bias_random_walk, Closed(0, 10),
                   "gyroscope bias random walk, rad/s^2/sqrt(Hz)"});
  }
  void Validate() const { ValidateFields(*this, "plant.imu"); }
};

/// One IMU sample, body frame.
struct ImuSample {
  double t_s{0.0};
  Vec3 f_B_mps2{Vec3::Zero()};  ///< specific force: R^T (a_W - g_W); at rest, +9.81 up
  Vec3 w_B_radps{Vec3::Zero()};
};

class Imu {
 public:
  /// The stream is the seed's "imu".
  Imu(const ImuParams& params, std::uint64_t seed);
  /// At t_s (non-decreasing), of a body in `truth` accelerating at a_WB_W: true when a sample
  /// fell due (on the grid of the rate from the first call), written to `out`.
  bool Sample(double t_s, const QuadState& truth, const Vec3& a_WB_W, ImuSample* out);
  const ImuParams& params() const { return params_; }
  const Vec3& accel_bias() const { return accel_bias_; }
  const Vec3& gyro_bias() const { return gyro_bias_; }

 private:
  ImuParams params_;
  RandomStream rng_;
  Vec3 accel_bias_{Vec3::Zero()}, gyro_bias_{Vec3::Zero()};
  double next_s_{0.0};
  bool started_{false};
  Vec3 Noise(double sigma);
};

/// The specific force of a body accelerating at a_WB_W with attitude q_WB, body frame, m/s^2.
inline Vec3 SpecificForce_B(const Quat& q_WB, const Vec3& a_WB_W) {
  return q_WB.conjugate() * (a_WB_W + Vec3(0.0, 0.0, kGravity_mps2));
}

}  // namespace eaae
