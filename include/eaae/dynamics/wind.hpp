#pragma once
// The wind a plant's vehicle flies in (docs/plant.md): a steady wind with an optional vertical
// profile, zones of a world with their own steady wind or none, Dryden turbulence and discrete
// 1-cosine gusts. World-side truth: the planner's model never reads it.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "eaae/core/random.hpp"
#include "eaae/core/types.hpp"
#include "eaae/dynamics/plant.hpp"
#include "eaae/dynamics/turbulence.hpp"

namespace eaae {

/// Discrete gusts of the 1-cosine shape (MIL-F-8785C's discrete gust, up and back down): a gust
/// of amplitude A and length L met at airspeed V lasts d = L / max(V, V_min) and blows
/// A/2 (1 - cos(2 pi s / d)) at s seconds after its onset, horizontally, along the steady wind
/// where there is one and in a direction drawn uniformly otherwise. Onsets arrive as a Poisson
/// process of the mean interval; one arriving during a gust waits for its end. The stream is
/// the seed's "gusts".
class DiscreteGusts {
 public:
  DiscreteGusts(double amplitude_mps, double length_m, double mean_interval_s,
                double min_airspeed_mps, std::uint64_t seed);
  /// The gust velocity at t_s (non-decreasing), W, m/s, for a UAV moving through the air at
  /// `airspeed_mps` in a steady wind `mean_W`.
  Vec3 At(double t_s, double airspeed_mps, const Vec3& mean_W);
  /// Onsets so far.
  int count() const { return count_; }
  /// The clock starts again at the next At (after a simulator Reset); the stream goes on.
  void Restart() { started_ = false; }

 private:
  double amplitude_mps_, length_m_, mean_interval_s_, min_airspeed_mps_;
  RandomStream rng_;
  bool started_{false};
  double next_onset_s_{0.0};
  double onset_s_{0.0}, duration_s_{0.0};
  bool active_{false};
  Vec3 direction_W_{Vec3::UnitX()};
  int count_{0};
};

class WindField {
 public:
  /// `zones`: the world's (first containing zone wins); `seed`: the plant's streams.
  WindField(const PlantParams& plant, std::span<const WindZone> zones, std::uint64_t seed);
  /// No wind anywhere, ever: the vehicle flies in still air.
  bool still() const { return still_; }
  /// The wind changes with place or time (else it is steady_W() everywhere).
  bool varies() const { return varies_; }
  const Vec3& steady_W() const { return steady_W_; }
  /// The steady wind at p_W (profile and zones, no turbulence or gusts), m/s.
  Vec3 MeanAt(const Vec3& p_W) const;
  /// The wind at p_W at t_s (non-decreasing) for a UAV moving at v_W, m/s. Turbulence and
  /// gusts advance with time wherever the UAV is; a sheltered zone only hides them.
  Vec3 At(double t_s, const Vec3& p_W, const Vec3& v_W);
  /// After a simulator Reset to another time.
  void Restart();
  const std::optional<DiscreteGusts>& gusts() const { return gusts_; }

  /// The height the profile and the turbulence scales take at least, m.
  static constexpr double kMinHeight_m = 0.1;

 private:
  // The plant's own steady wind at p_W (its profile), and the zone weight and value there.
  Vec3 ProfileAt(const Vec3& p_W) const;
  struct ZoneSay {
    double weight{0.0};  // 0 outside every zone, 1 deeper inside one than the blend
    const WindZone* zone{nullptr};
  };
  ZoneSay ZoneAt(const Vec3& p_W) const;
  Vec3 MeanIn(const Vec3& p_W, const ZoneSay& zone) const;  // MeanAt with the zone found

  PlantParams::WindProfile profile_;
  double reference_height_m_, exponent_, roughness_m_, blend_m_;
  Vec3 steady_W_;
  std::vector<WindZone> zones_;
  std::optional<DrydenTurbulence> turbulence_;
  std::optional<DiscreteGusts> gusts_;
  bool still_{true}, varies_{false};
};

}  // namespace eaae
