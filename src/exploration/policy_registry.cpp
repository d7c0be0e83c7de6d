// The registered selection policies. Adding one: its class in a file of its own under
// policies/, then one line here.
#include "eaae/exploration/policies.hpp"
#include "policies/paper_policies.hpp"

namespace eaae {
namespace {

template <typename P>
std::unique_ptr<SelectionPolicy> Make() {
  return std::make_unique<P>();
}

}  // namespace

const std::vector<PolicyEntry>& Policies() {
  static const std::vector<PolicyEntry> entries = {
      {"eaae", "least predicted energy", &Make<LeastEnergyPolicy>},
      {"nearest", "nearest cluster centroid", &Make<NearestPolicy>},
      {"classic", "largest frontier count", &Make<LargestGainPolicy>},
      {"eaae-gain", "most frontier voxels per predicted joule", &Make<GainPerEnergyPolicy>},
      {"tour", "the whole tour over the clusters, least time", &Make<TourTimePolicy>},
      {"eaae-tour", "the whole tour over the clusters, least predicted energy",
       &Make<TourEnergyPolicy>},
  };
  return entries;
}

}  // namespace eaae
