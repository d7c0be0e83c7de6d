// The registered selection policies. Adding one: its class in a file of its own under
// policies/, then one line here.
#include "eaae/exploration/policies.hpp"
#include "policies/paper_policies.hpp"

namespace eaae {

PolicyRegistry& Policies() {
  using R = PolicyRegistry;
  static R registry(
      "policy",
      {
          {"eaae", "least predicted energy", R::Of<LeastEnergyPolicy>()},
          {"nearest", "nearest cluster centroid", R::Of<NearestPolicy>()},
          {"classic", "largest frontier count", R::Of<LargestGainPolicy>()},
          {"eaae-gain", "most frontier voxels per predicted joule", R::Of<GainPerEnergyPolicy>()},
          {"tour", "the whole tour over the clusters, least time", R::Of<TourTimePolicy>()},
          {"eaae-tour", "the whole tour over the clusters, least predicted energy",
           R::Of<TourEnergyPolicy>()},
      });
  return registry;
}

}  // namespace eaae
