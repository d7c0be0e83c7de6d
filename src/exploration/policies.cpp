#include "eaae/exploration/policies.hpp"

#include <fmt/format.h>
#include <functional>
#include <limits>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

// Picks the plannable candidate of least cost (ties: the first).
class RulePolicy final : public SelectionPolicy {
 public:
  using Cost = std::function<double(const CandidateSummary&, const Vec3&)>;
  RulePolicy(std::string name, Cost cost) : name_(std::move(name)), cost_(std::move(cost)) {}
  std::string name() const override { return name_; }
  std::optional<size_t> Choose(const std::vector<CandidateSummary>& c, const Vec3& uav) const override {
    std::optional<size_t> best;
    double best_cost = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < c.size(); ++i) {
      if (!c[i].planned) continue;
      const double cost = cost_(c[i], uav);
      if (!best || cost < best_cost) best = i, best_cost = cost;
    }
    return best;
  }

 private:
  std::string name_;
  Cost cost_;
};

}  // namespace

const std::vector<std::string>& PolicyNames() {
  static const std::vector<std::string> names = {"eaae", "nearest", "classic", "eaae-gain"};
  return names;
}

std::unique_ptr<SelectionPolicy> MakePolicy(const std::string& name) {
  if (name == "eaae") {
    return std::make_unique<RulePolicy>(name, [](const CandidateSummary& c, const Vec3&) { return c.predicted_energy_j; });
  }
  if (name == "nearest") {
    return std::make_unique<RulePolicy>(name, [](const CandidateSummary& c, const Vec3& uav) { return (c.centroid_W - uav).norm(); });
  }
  if (name == "classic") {
    return std::make_unique<RulePolicy>(name, [](const CandidateSummary& c, const Vec3&) { return -static_cast<double>(c.cluster_size); });
  }
  if (name == "eaae-gain") {
    return std::make_unique<RulePolicy>(name, [](const CandidateSummary& c, const Vec3&) {
      return -static_cast<double>(c.cluster_size) / std::max(c.predicted_energy_j, 1e-9);
    });
  }
  throw ParameterError(fmt::format("unknown policy '{}' (eaae, nearest, classic, eaae-gain)", name));
}

}  // namespace eaae
