#include "eaae/exploration/policies.hpp"

#include <fmt/format.h>

#include <limits>

#include "eaae/core/error.hpp"

namespace eaae {

std::optional<size_t> CostPolicy::Choose(const std::vector<CandidateSummary>& c,
                                         const Vec3& uav_p_W) const {
  std::optional<size_t> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < c.size(); ++i) {
    if (!c[i].planned) continue;
    const double cost = Cost(c[i], uav_p_W);
    if (!best || cost < best_cost) best = i, best_cost = cost;
  }
  return best;
}

std::vector<std::string> PolicyNames() { return Policies().Names(); }

void RegisterPolicy(const std::string& name, const std::string& description,
                    PolicyRegistry::Factory make) {
  Policies().Register(name, description, std::move(make));
}

void ClearRegisteredPolicies() { Policies().ClearRegistered(); }

std::string PolicyHelp() { return Policies().Help(); }

std::unique_ptr<SelectionPolicy> MakePolicy(const std::string& name) {
  return Policies().Make(name);
}

}  // namespace eaae
