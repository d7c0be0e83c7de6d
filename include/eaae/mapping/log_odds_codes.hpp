#pragma once
// The log-odds values a map holds, each under a 16-bit code, so that a voxel takes two bytes and
// keeps its float to the bit. A map's values are few: each is a clamped sum of the two updates
// (hit and miss), with the rounding of the order they came in; the hall after 600 s held 581
// distinct values over 5.8e6 known voxels. The code's top bit is the state (set: occupied), so a
// voxel's state needs no lookup, and code 0 is unknown. A hit or a miss on a code is learnt once
// and then looked up.
//
// Thread safety: Value, AfterHit, AfterMiss and Code may be called from several threads at once
// (a new value is interned under a lock; learnt steps are published atomically). Beyond 32 767
// distinct values of one state (never reached by a built-in mission) a new value is held as the
// nearest value of its state already held, and counted in rounded().
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>

namespace eaae {

class LogOddsCodes {
 public:
  static constexpr std::uint16_t kUnknown = 0;
  static constexpr std::uint16_t kOccupiedBit = 0x8000;
  static constexpr int kCodes = 1 << 16;

  /// A value at or above occupied_log is occupied; a step adds hit_log or miss_log to the value
  /// (0 for unknown) and clamps it to [clamp_min_log, clamp_max_log], as OccupancyMap::Apply.
  LogOddsCodes(float occupied_log, float hit_log, float miss_log, float clamp_min_log,
               float clamp_max_log);
  LogOddsCodes(const LogOddsCodes& other);
  LogOddsCodes& operator=(const LogOddsCodes&) = delete;

  /// The value of a code (NaN for unknown).
  float Value(std::uint16_t code) const { return values_[code]; }
  /// The code of a value, interned when new (NaN: kUnknown).
  std::uint16_t Code(float log_odds);
  /// The code after one hit, or one miss, on a voxel of code c.
  std::uint16_t AfterHit(std::uint16_t c) { return After(c, hit_); }
  std::uint16_t AfterMiss(std::uint16_t c) { return After(c, miss_); }
  static bool Occupied(std::uint16_t c) { return (c & kOccupiedBit) != 0; }
  /// Distinct values held, and new values held as a near one once a state's codes ran out.
  int size() const;
  std::int64_t rounded() const;
  std::int64_t bytes() const;

 private:
  struct Step {
    float delta;
    // Per code, the code after the step; 0 (unknown, which no step gives) until learnt.
    std::unique_ptr<std::atomic<std::uint16_t>[]> next;
  };
  std::uint16_t After(std::uint16_t c, Step& s) {
    const std::uint16_t n = s.next[c].load(std::memory_order_acquire);
    return n != kUnknown ? n : Learn(c, s);
  }
  std::uint16_t Learn(std::uint16_t c, Step& s);
  std::uint16_t CodeLocked(float log_odds);  // under mutex_
  float occupied_log_, clamp_min_log_, clamp_max_log_;
  Step hit_, miss_;
  std::unique_ptr<float[]> values_;                         // per code; NaN where none
  std::unordered_map<std::uint32_t, std::uint16_t> index_;  // a value's bits to its code
  int next_free_{1}, next_occupied_{kOccupiedBit};
  std::int64_t rounded_{0};
  mutable std::mutex mutex_;
};

}  // namespace eaae
