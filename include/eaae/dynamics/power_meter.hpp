#pragma once
// What a UAV's power module measures of its battery: the pack's voltage and current, sampled
// at a rate with noise. The seam between the plant and the decision layer for energy: the
// battery's budget counts the energy drawn from these readings, never from the plant's truth.
#include <cstdint>

#include "eaae/core/params.hpp"
#include "eaae/core/random.hpp"

namespace eaae {

struct PowerMeterParams {
  /// Samples per second; 0: every physics step, and with no noise the reading is the load's
  /// power exactly (the ideal meter, which the paper's energy accounting amounts to).
  double rate_hz{0.0};
  double voltage_noise_v{0.0};  ///< standard deviation of each voltage sample, V
  double current_noise_a{0.0};  ///< standard deviation of each current sample, A
  bool Ideal() const { return rate_hz == 0.0 && voltage_noise_v == 0.0 && current_noise_a == 0.0; }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"rate_hz", &rate_hz, Closed(0, 10000),
                   "samples per second of the pack's voltage and current (0: every physics "
                   "step)"});
    a->Visit(Param{"voltage_noise_v", &voltage_noise_v, Closed(0, 5),
                   "standard deviation of a voltage sample, V"});
    a->Visit(Param{"current_noise_a", &current_noise_a, Closed(0, 50),
                   "standard deviation of a current sample, A"});
  }
  void Validate() const { ValidateFields(*this, "battery.meter"); }
};

/// One reading: the sample's time, voltage, current and their product.
struct PowerReading {
  double t_s{0.0};
  double voltage_v{0.0};
  double current_a{0.0};
  double power_w{0.0};
};

class PowerMeter {
 public:
  /// The stream is the seed's "power_meter".
  PowerMeter(const PowerMeterParams& params, std::uint64_t seed);
  /// The reading at t_s (non-decreasing) of a pack at `voltage_v` giving `current_a` to a load
  /// of `load_w` (the truth): a new sample when one is due, the last one held otherwise. The
  /// ideal meter reads load_w itself.
  const PowerReading& Read(double t_s, double voltage_v, double current_a, double load_w);
  const PowerReading& last() const { return last_; }
  int samples() const { return samples_; }

 private:
  PowerMeterParams params_;
  RandomStream rng_;
  PowerReading last_;
  double next_s_{0.0};
  bool started_{false};
  int samples_{0};
};

}  // namespace eaae
