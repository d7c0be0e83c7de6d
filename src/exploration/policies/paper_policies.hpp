#pragma once
// The paper's rules (EAAE and its two baselines), the gain-per-joule variant and the tours.
#include "eaae/exploration/policies.hpp"

namespace eaae {

/// EAAE: the least predicted energy to the viewpoint (and, with a battery, back home from it).
class LeastEnergyPolicy final : public CostPolicy {
 public:
  std::string name() const override { return "eaae"; }
  double Cost(const CandidateSummary& c, const Vec3&) const override {
    return c.predicted_energy_j + c.return_energy_j;
  }
};

/// Nearest: the cluster centroid nearest the UAV.
class NearestPolicy final : public CostPolicy {
 public:
  std::string name() const override { return "nearest"; }
  double Cost(const CandidateSummary& c, const Vec3& uav_p_W) const override {
    return (c.centroid_W - uav_p_W).norm();
  }
};

/// Classic: the largest frontier count (information gain).
class LargestGainPolicy final : public CostPolicy {
 public:
  std::string name() const override { return "classic"; }
  double Cost(const CandidateSummary& c, const Vec3&) const override {
    return -static_cast<double>(c.cluster_size);
  }
};

/// The most frontier voxels per predicted joule (with a battery, the way home included).
class GainPerEnergyPolicy final : public CostPolicy {
 public:
  std::string name() const override { return "eaae-gain"; }
  double Cost(const CandidateSummary& c, const Vec3&) const override {
    return -static_cast<double>(c.cluster_size) /
           std::max(c.predicted_energy_j + c.return_energy_j, kMinEnergy_j);
  }

 private:
  static constexpr double kMinEnergy_j = 1e-9;  // a zero prediction ranks first, not NaN
};

/// The whole tour on time, as FUEL costs it: the first leg's planned duration plus the rest of
/// the tour by the leg model.
class TourTimePolicy final : public CostPolicy {
 public:
  std::string name() const override { return "tour"; }
  TourObjective tour_objective() const override { return TourObjective::kTime; }
  double Cost(const CandidateSummary& c, const Vec3&) const override {
    return c.duration_s + c.tour_rest_cost;
  }
};

/// The whole tour on energy: the first leg's predicted energy (flown offline in full) plus the
/// rest of the tour by the leg model fitted to the estimator.
class TourEnergyPolicy final : public CostPolicy {
 public:
  std::string name() const override { return "eaae-tour"; }
  TourObjective tour_objective() const override { return TourObjective::kEnergy; }
  double Cost(const CandidateSummary& c, const Vec3&) const override {
    return c.predicted_energy_j + c.tour_rest_cost;
  }
};

}  // namespace eaae
