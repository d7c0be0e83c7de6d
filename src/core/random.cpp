#include "eaae/core/random.hpp"

namespace eaae {
namespace {
// FNV-1a, so a stream's name maps to the same sub-seed on every platform.
std::uint64_t HashName(std::string_view name) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}
}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::string_view name) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(HashName(name)),
                    static_cast<std::uint32_t>(HashName(name) >> 32)};
  engine_.seed(seq);
}

}  // namespace eaae
