#include "eaae/dynamics/power_meter.hpp"

namespace eaae {

PowerMeter::PowerMeter(const PowerMeterParams& params, std::uint64_t seed)
    : params_(params), rng_(seed, "power_meter") {
  params_.Validate();
}

const PowerReading& PowerMeter::Read(double t_s, double voltage_v, double current_a,
                                     double load_w) {
  if (params_.Ideal()) {
    last_ = {t_s, voltage_v, current_a, load_w};
    ++samples_;
    return last_;
  }
  if (!started_) {
    started_ = true;
    next_s_ = t_s;
  }
  if (params_.rate_hz > 0.0 && t_s < next_s_) return last_;
  if (params_.rate_hz > 0.0) {
    // On the sampling grid from the first reading, whatever the step.
    while (next_s_ <= t_s) next_s_ += 1.0 / params_.rate_hz;
  }
  const double v =
      voltage_v + (params_.voltage_noise_v > 0.0 ? rng_.Normal(0.0, params_.voltage_noise_v) : 0.0);
  const double i =
      current_a + (params_.current_noise_a > 0.0 ? rng_.Normal(0.0, params_.current_noise_a) : 0.0);
  last_ = {t_s, v, i, v * i};
  ++samples_;
  return last_;
}

}  // namespace eaae
