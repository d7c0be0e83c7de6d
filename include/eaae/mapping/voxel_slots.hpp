#pragma once
// A map from voxel index to a 32-bit slot, for sets of voxels that lie on surfaces (the frontier)
// and so fill few voxels of any page: open addressing with linear probing and backward-shift
// erase (no tombstones), at most half full, shrunk when it is an eighth full. Memory follows the
// voxels held now, not every voxel ever held. Not thread-safe for writes.
#include <cstdint>
#include <vector>

namespace eaae {

class VoxelSlots {
 public:
  /// The slot of voxel `index`, or -1 when it is not held.
  std::int32_t Find(std::int64_t index) const {
    if (size_ == 0) return -1;
    for (size_t i = Home(index);; i = (i + 1) & mask_) {
      if (keys_[i] == index) return slots_[i];
      if (keys_[i] == kEmpty) return -1;
    }
  }
  /// Holds `index` at `slot` (replacing its slot when it is held already). index >= 0.
  void Set(std::int64_t index, std::int32_t slot) {
    if (2 * (size_ + 1) > keys_.size()) Rehash(keys_.empty() ? kMinCapacity : 2 * keys_.size());
    size_t i = Home(index);
    for (; keys_[i] != kEmpty; i = (i + 1) & mask_) {
      if (keys_[i] == index) {
        slots_[i] = slot;
        return;
      }
    }
    keys_[i] = index;
    slots_[i] = slot;
    ++size_;
  }
  /// Drops `index` (nothing when it is not held).
  void Erase(std::int64_t index) {
    if (size_ == 0) return;
    size_t i = Home(index);
    for (; keys_[i] != index; i = (i + 1) & mask_) {
      if (keys_[i] == kEmpty) return;
    }
    // Backward shift: every later key of the run whose home is not cyclically in (i, j] moves
    // into the hole, so that each key stays reachable from its home without tombstones.
    for (size_t j = (i + 1) & mask_; keys_[j] != kEmpty; j = (j + 1) & mask_) {
      const size_t home = Home(keys_[j]);
      const bool stays = i <= j ? (i < home && home <= j) : (i < home || home <= j);
      if (stays) continue;
      keys_[i] = keys_[j];
      slots_[i] = slots_[j];
      i = j;
    }
    keys_[i] = kEmpty;
    --size_;
    if (keys_.size() > kMinCapacity && 8 * size_ < keys_.size()) Rehash(keys_.size() / 2);
  }
  void Clear() {
    keys_.clear();
    slots_.clear();
    keys_.shrink_to_fit();
    slots_.shrink_to_fit();
    size_ = 0;
    mask_ = 0;
  }
  size_t size() const { return size_; }
  std::int64_t bytes() const {
    return static_cast<std::int64_t>(keys_.capacity() * sizeof(std::int64_t) +
                                     slots_.capacity() * sizeof(std::int32_t));
  }

 private:
  static constexpr std::int64_t kEmpty = -1;
  static constexpr size_t kMinCapacity = 16;
  size_t Home(std::int64_t index) const {
    // MurmurHash3's 64-bit finalizer: neighbouring indices land far apart.
    auto k = static_cast<std::uint64_t>(index);
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return static_cast<size_t>(k) & mask_;
  }
  void Rehash(size_t capacity) {
    std::vector<std::int64_t> keys(capacity, kEmpty);
    std::vector<std::int32_t> slots(capacity, -1);
    keys.swap(keys_);
    slots.swap(slots_);
    mask_ = capacity - 1;
    size_ = 0;
    for (size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] != kEmpty) Set(keys[i], slots[i]);
    }
  }
  std::vector<std::int64_t> keys_;
  std::vector<std::int32_t> slots_;
  size_t size_{0};
  size_t mask_{0};
};

}  // namespace eaae
