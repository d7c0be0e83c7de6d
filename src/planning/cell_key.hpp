#pragma once
// Hash keys of integer cell coordinates, for the planners' closed sets and caches.
#include <cstdint>

#include "eaae/mapping/grid.hpp"

namespace eaae {

/// A cell of integer coordinates within +-2^20 as one key.
inline std::uint64_t PackCell(const Index3& k) {
  constexpr std::int64_t kOff = 1 << 20;
  return (static_cast<std::uint64_t>(k.x() + kOff) << 42) |
         (static_cast<std::uint64_t>(k.y() + kOff) << 21) |
         static_cast<std::uint64_t>(k.z() + kOff);
}

}  // namespace eaae
