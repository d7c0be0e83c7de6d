#include "eaae/dynamics/wind.hpp"

#include <algorithm>
#include <cmath>

#include "eaae/core/error.hpp"

namespace eaae {

void PayloadEvent::Validate() const {
  ValidateFields(*this, "payload_event");
  if (ByTime() == (radius_m > 0.0)) {
    throw ParameterError(
        "a payload event happens either at a time (t_s >= 0) or at a place (radius_m > 0)");
  }
}

void PlantParams::Validate() const {
  ValidateFields(*this, "plant");
  for (const PayloadEvent& e : payload_events) e.Validate();
}

DiscreteGusts::DiscreteGusts(double amplitude_mps, double length_m, double mean_interval_s,
                             double min_airspeed_mps, std::uint64_t seed)
    : amplitude_mps_(amplitude_mps),
      length_m_(length_m),
      mean_interval_s_(mean_interval_s),
      min_airspeed_mps_(min_airspeed_mps),
      rng_(seed, "gusts") {
  Require(length_m > 0.0, "plant.gust_length_m", length_m, "> 0");
  Require(mean_interval_s > 0.0, "plant.gust_mean_interval_s", mean_interval_s, "> 0");
  Require(min_airspeed_mps > 0.0, "plant.turbulence_min_airspeed_mps", min_airspeed_mps, "> 0");
}

Vec3 DiscreteGusts::At(double t_s, double airspeed_mps, const Vec3& mean_W) {
  // An exponential interval by inversion; 1 - U lies in (0, 1].
  const auto interval = [&] { return -mean_interval_s_ * std::log(1.0 - rng_.Uniform(0.0, 1.0)); };
  if (!started_) {
    started_ = true;
    active_ = false;
    next_onset_s_ = t_s + interval();
  }
  if (active_ && t_s >= onset_s_ + duration_s_) active_ = false;
  if (!active_ && t_s >= next_onset_s_) {
    active_ = true;
    onset_s_ = t_s;
    duration_s_ = length_m_ / std::max(airspeed_mps, min_airspeed_mps_);
    const double angle = rng_.Uniform(0.0, 2.0 * M_PI);
    const Vec3 along(mean_W.x(), mean_W.y(), 0.0);
    direction_W_ = along.norm() > 1e-6 ? Vec3(along.normalized())
                                       : Vec3(std::cos(angle), std::sin(angle), 0.0);
    next_onset_s_ = t_s + interval();
    ++count_;
  }
  if (!active_) return Vec3::Zero();
  const double s = (t_s - onset_s_) / duration_s_;
  return direction_W_ * (0.5 * amplitude_mps_ * (1.0 - std::cos(2.0 * M_PI * s)));
}

WindField::WindField(const PlantParams& plant, std::span<const WindZone> zones, std::uint64_t seed)
    : profile_(plant.wind_profile),
      reference_height_m_(plant.wind_reference_height_m),
      exponent_(plant.wind_profile_exponent),
      roughness_m_(plant.wind_roughness_m),
      blend_m_(plant.wind_zone_blend_m),
      steady_W_(plant.wind_W_mps),
      zones_(zones.begin(), zones.end()) {
  Require(profile_ != PlantParams::WindProfile::kLog || reference_height_m_ > roughness_m_,
          "plant.wind_reference_height_m", reference_height_m_, "> plant.wind_roughness_m");
  if (plant.Turbulent()) {
    turbulence_.emplace(plant.Wind20ftMps(), plant.turbulence_sigma_mps,
                        plant.turbulence_min_airspeed_mps, plant.turbulence_step_s, seed);
  }
  if (plant.Gusty()) {
    gusts_.emplace(plant.gust_amplitude_mps, plant.gust_length_m, plant.gust_mean_interval_s,
                   plant.turbulence_min_airspeed_mps, seed);
  }
  const bool windy_zone = std::any_of(zones_.begin(), zones_.end(), [](const WindZone& z) {
    return !z.sheltered && z.wind_W_mps != Vec3::Zero();
  });
  still_ = steady_W_ == Vec3::Zero() && !turbulence_ && !gusts_ && !windy_zone;
  const bool profiled = profile_ != PlantParams::WindProfile::kUniform && steady_W_ != Vec3::Zero();
  varies_ = !still_ && (turbulence_ || gusts_ || !zones_.empty() || profiled);
}

Vec3 WindField::ProfileAt(const Vec3& p_W) const {
  const double h = std::max(p_W.z(), kMinHeight_m);
  switch (profile_) {
    case PlantParams::WindProfile::kUniform:
      break;
    case PlantParams::WindProfile::kPower:
      return steady_W_ * std::pow(h / reference_height_m_, exponent_);
    case PlantParams::WindProfile::kLog:
      return steady_W_ * (std::max(0.0, std::log(h / roughness_m_)) /
                          std::log(reference_height_m_ / roughness_m_));
  }
  return steady_W_;
}

WindField::ZoneSay WindField::ZoneAt(const Vec3& p_W) const {
  for (const WindZone& z : zones_) {
    if (!z.box.Contains(p_W)) continue;
    const double depth = std::min((p_W - z.box.min_W).minCoeff(), (z.box.max_W - p_W).minCoeff());
    return {blend_m_ > 0.0 ? std::min(1.0, depth / blend_m_) : 1.0, &z};
  }
  return {};
}

Vec3 WindField::MeanAt(const Vec3& p_W) const { return MeanIn(p_W, ZoneAt(p_W)); }

Vec3 WindField::MeanIn(const Vec3& p_W, const ZoneSay& z) const {
  const Vec3 outside = ProfileAt(p_W);
  if (z.zone == nullptr) return outside;
  const Vec3 inside = z.zone->sheltered ? Vec3::Zero() : z.zone->wind_W_mps;
  return (1.0 - z.weight) * outside + z.weight * inside;
}

Vec3 WindField::At(double t_s, const Vec3& p_W, const Vec3& v_W) {
  const ZoneSay z = ZoneAt(p_W);
  const Vec3 mean = MeanIn(p_W, z);
  if (!turbulence_ && !gusts_) return mean;
  const Vec3 airspeed_W = v_W - mean;
  Vec3 gust = Vec3::Zero();
  if (turbulence_) gust += turbulence_->At(t_s, p_W.z(), airspeed_W);
  if (gusts_) gust += gusts_->At(t_s, airspeed_W.norm(), mean);
  const double shown = z.zone != nullptr && z.zone->sheltered ? 1.0 - z.weight : 1.0;
  return mean + shown * gust;
}

void WindField::Restart() {
  if (turbulence_) turbulence_->Restart();
  if (gusts_) gusts_->Restart();
}

}  // namespace eaae
