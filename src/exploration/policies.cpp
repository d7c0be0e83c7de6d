#include "eaae/exploration/policies.hpp"

#include <fmt/format.h>

#include <limits>
#include <mutex>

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

namespace {

struct Registered {
  std::string name, description;
  std::function<std::unique_ptr<SelectionPolicy>()> make;
};

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::vector<Registered>& Registry() {
  static std::vector<Registered> r;
  return r;
}

}  // namespace

std::vector<std::string> PolicyNames() {
  std::vector<std::string> n;
  for (const PolicyEntry& e : Policies()) n.emplace_back(e.name);
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const Registered& r : Registry()) n.push_back(r.name);
  return n;
}

void RegisterPolicy(const std::string& name, const std::string& description,
                    std::function<std::unique_ptr<SelectionPolicy>()> make) {
  if (name.empty()) throw ParameterError("a policy needs a name");
  for (const PolicyEntry& e : Policies()) {
    if (name == e.name) {
      throw ParameterError(fmt::format("policy '{}' is built in; give another name", name));
    }
  }
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  for (Registered& r : Registry()) {
    if (r.name == name) {
      r = Registered{name, description, std::move(make)};
      return;
    }
  }
  Registry().push_back(Registered{name, description, std::move(make)});
}

void ClearRegisteredPolicies() {
  std::vector<Registered> gone;  // destroyed outside the lock
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  gone.swap(Registry());
}

std::string PolicyHelp() {
  std::string s;
  for (const PolicyEntry& e : Policies()) {
    s += fmt::format("{}{} ({})", s.empty() ? "" : ", ", e.name, e.description);
  }
  return s;
}

std::unique_ptr<SelectionPolicy> MakePolicy(const std::string& name) {
  for (const PolicyEntry& e : Policies()) {
    if (name == e.name) return e.make();
  }
  {
    const std::lock_guard<std::mutex> lock(RegistryMutex());
    for (const Registered& r : Registry()) {
      if (r.name == name) return r.make();
    }
  }
  throw ParameterError(
      fmt::format("unknown policy '{}' ({})", name.substr(0, 40), fmt::join(PolicyNames(), ", ")));
}

}  // namespace eaae
