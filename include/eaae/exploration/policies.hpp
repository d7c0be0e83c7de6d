#pragma once
// Frontier-selection rules. As in the paper, every policy chooses among the same candidates
// (feasible, top-k by information gain, planned successfully); only the rule differs.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eaae/core/registry.hpp"
#include "eaae/core/types.hpp"

namespace eaae {

/// What a tour is costed in (eaae/exploration/tour.hpp).
enum class TourObjective { kNone, kTime, kEnergy };

/// What a policy sees of one candidate.
struct CandidateSummary {
  Vec3 centroid_W{Vec3::Zero()};
  size_t cluster_size{0};  ///< information gain: frontier voxel count
  double predicted_energy_j{0.0};
  double duration_s{0.0};
  bool planned{false};  ///< a trajectory exists; only these may be chosen
  /// With a battery: the predicted rotor energy from the viewpoint home (0 without).
  double return_energy_j{0.0};
  /// For a tour policy: the cost (its objective's units) of the rest of the tour after this
  /// candidate's viewpoint (0 otherwise).
  double tour_rest_cost{0.0};
};

class DetailedPolicy;

class SelectionPolicy {
 public:
  virtual ~SelectionPolicy() = default;
  virtual std::string name() const = 0;
  /// What the decision must cost a whole tour in for this policy; kNone: no tour.
  virtual TourObjective tour_objective() const { return TourObjective::kNone; }
  /// Index of the chosen candidate, or nullopt when none is plannable.
  virtual std::optional<size_t> Choose(const std::vector<CandidateSummary>& candidates,
                                       const Vec3& uav_p_W) const = 0;
  /// A policy that chooses from the candidates in full (eaae/exploration/decision.hpp) returns
  /// itself here; the decision then calls its ChooseFrom instead of Choose.
  virtual const DetailedPolicy* AsDetailed() const { return nullptr; }
};

/// A policy that chooses the plannable candidate of least cost (ties: the first listed). Most
/// rules are one of these: a class overriding Cost, plus a line in the registry.
class CostPolicy : public SelectionPolicy {
 public:
  std::optional<size_t> Choose(const std::vector<CandidateSummary>& candidates,
                               const Vec3& uav_p_W) const override;
  virtual double Cost(const CandidateSummary& candidate, const Vec3& uav_p_W) const = 0;
};

/// The selection policies by name (the CLI's --policy, summary.json's "policy"): the built-in
/// ones, in the order the CLI lists them (src/exploration/policy_registry.cpp), then those
/// registered at run time (a Python callable, through the bindings).
using PolicyRegistry = Registry<SelectionPolicy>;
PolicyRegistry& Policies();
/// The registered names, in order: the built-in ones, then those registered at run time.
std::vector<std::string> PolicyNames();
/// Registers a policy made at run time under a name MakePolicy, PolicyNames and the
/// configuration's check know from then on; registering the name again replaces it.
/// ParameterError for a built-in name or an empty one. Thread-safe.
void RegisterPolicy(const std::string& name, const std::string& description,
                    PolicyRegistry::Factory make);
/// Forgets every policy registered at run time.
void ClearRegisteredPolicies();
/// "eaae (least predicted energy), nearest (...)": for help texts.
std::string PolicyHelp();
/// Throws ParameterError naming the unknown name and the registered ones.
std::unique_ptr<SelectionPolicy> MakePolicy(const std::string& name);

}  // namespace eaae
