#include "eaae/dynamics/imu.hpp"

#include <cmath>

namespace eaae {

Imu::Imu(const ImuParams& params, std::uint64_t seed) : params_(params), rng_(seed, "imu") {
  params_.Validate();
}

Vec3 Imu::Noise(double sigma) {
  if (sigma <= 0.0) return Vec3::Zero();
  return Vec3(rng_.Normal(0.0, sigma), rng_.Normal(0.0, sigma), rng_.Normal(0.0, sigma));
}

bool Imu::Sample(double t_s, const QuadState& truth, const Vec3& a_WB_W, ImuSample* out) {
  const double period_s = 1.0 / params_.rate_hz;
  if (!started_) {
    started_ = true;
    next_s_ = t_s;
  }
  // 1e-9 s: the mission clock's rounding never skips a sample on the grid.
  if (t_s + 1e-9 < next_s_) return false;
  while (next_s_ <= t_s + 1e-9) next_s_ += period_s;
  const double root_rate = std::sqrt(params_.rate_hz);
  const double root_period = std::sqrt(period_s);
  out->t_s = t_s;
  out->f_B_mps2 = SpecificForce_B(truth.q_WB, a_WB_W) + accel_bias_ +
                  Noise(params_.accel_noise_density * root_rate);
  out->w_B_radps = truth.w_WB_B + gyro_bias_ + Noise(params_.gyro_noise_density * root_rate);
  accel_bias_ += Noise(params_.accel_bias_random_walk * root_period);
  gyro_bias_ += Noise(params_.gyro_bias_random_walk * root_period);
  return true;
}

}  // namespace eaae
