#pragma once
// Frontier-selection rules. As in the paper, every policy chooses among the same candidates
// (feasible, top-k by information gain, planned successfully); only the rule differs.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eaae/core/types.hpp"

namespace eaae {

/// What a policy sees of one candidate.
struct CandidateSummary {
  Vec3 centroid_W{Vec3::Zero()};
  size_t cluster_size{0};           ///< information gain: frontier voxel count
  double predicted_energy_j{0.0};
  double duration_s{0.0};
  bool planned{false};              ///< a trajectory exists; only these may be chosen
};

class SelectionPolicy {
 public:
  virtual ~SelectionPolicy() = default;
  virtual std::string name() const = 0;
  /// Index of the chosen candidate, or nullopt when none is plannable.
  virtual std::optional<size_t> Choose(const std::vector<CandidateSummary>& candidates,
                                       const Vec3& uav_p_W) const = 0;
};

/// `eaae` (least predicted energy), `nearest` (centroid nearest the UAV), `classic` (largest
/// frontier count), `eaae-gain` (most frontier voxels per predicted joule). Throws
/// ParameterError for any other name.
std::unique_ptr<SelectionPolicy> MakePolicy(const std::string& name);
const std::vector<std::string>& PolicyNames();

}  // namespace eaae
