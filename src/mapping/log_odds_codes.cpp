#include "eaae/mapping/log_odds_codes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace eaae {

namespace {

std::unique_ptr<std::atomic<std::uint16_t>[]> NoSteps() {
  auto next = std::make_unique<std::atomic<std::uint16_t>[]>(LogOddsCodes::kCodes);
  for (int c = 0; c < LogOddsCodes::kCodes; ++c)
    next[c].store(LogOddsCodes::kUnknown, std::memory_order_relaxed);
  return next;
}

}  // namespace

LogOddsCodes::LogOddsCodes(float occupied_log, float hit_log, float miss_log, float clamp_min_log,
                           float clamp_max_log)
    : occupied_log_(occupied_log),
      clamp_min_log_(clamp_min_log),
      clamp_max_log_(clamp_max_log),
      hit_{hit_log, NoSteps()},
      miss_{miss_log, NoSteps()},
      values_(std::make_unique<float[]>(kCodes)) {
  std::fill(values_.get(), values_.get() + kCodes, std::numeric_limits<float>::quiet_NaN());
}

LogOddsCodes::LogOddsCodes(const LogOddsCodes& other)
    : LogOddsCodes(other.occupied_log_, other.hit_.delta, other.miss_.delta, other.clamp_min_log_,
                   other.clamp_max_log_) {
  const std::lock_guard<std::mutex> lock(other.mutex_);
  std::copy(other.values_.get(), other.values_.get() + kCodes, values_.get());
  for (int c = 0; c < kCodes; ++c) {
    hit_.next[c].store(other.hit_.next[c].load(std::memory_order_relaxed),
                       std::memory_order_relaxed);
    miss_.next[c].store(other.miss_.next[c].load(std::memory_order_relaxed),
                        std::memory_order_relaxed);
  }
  index_ = other.index_;
  next_free_ = other.next_free_;
  next_occupied_ = other.next_occupied_;
  rounded_ = other.rounded_;
}

std::uint16_t LogOddsCodes::Code(float log_odds) {
  if (log_odds != log_odds) return kUnknown;
  const std::lock_guard<std::mutex> lock(mutex_);
  return CodeLocked(log_odds);
}

std::uint16_t LogOddsCodes::CodeLocked(float log_odds) {
  // -0 and +0 are one value to every reader, but not the same bits: kept as met.
  const auto bits = std::bit_cast<std::uint32_t>(log_odds);
  if (const auto it = index_.find(bits); it != index_.end()) return it->second;
  const bool occupied = log_odds >= occupied_log_;
  int& next = occupied ? next_occupied_ : next_free_;
  const int end = occupied ? kCodes : kOccupiedBit;
  if (next < end) {
    const auto code = static_cast<std::uint16_t>(next++);
    values_[code] = log_odds;
    index_.emplace(bits, code);
    return code;
  }
  // This state's codes ran out: the nearest value of the same state held.
  ++rounded_;
  const int begin = occupied ? kOccupiedBit : 1;
  int best = begin;
  for (int c = begin + 1; c < end; ++c) {
    if (std::abs(values_[c] - log_odds) < std::abs(values_[best] - log_odds)) best = c;
  }
  return static_cast<std::uint16_t>(best);
}

std::uint16_t LogOddsCodes::Learn(std::uint16_t c, Step& s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const float before = values_[c];
  const float base = before != before ? 0.0f : before;
  const std::uint16_t n = CodeLocked(std::clamp(base + s.delta, clamp_min_log_, clamp_max_log_));
  s.next[c].store(n, std::memory_order_release);
  return n;
}

int LogOddsCodes::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(index_.size());
}

std::int64_t LogOddsCodes::rounded() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return rounded_;
}

std::int64_t LogOddsCodes::bytes() const {
  // The value table and the two steps' tables; the index is small beside them.
  return static_cast<std::int64_t>(kCodes) *
         static_cast<std::int64_t>(sizeof(float) + 2 * sizeof(std::atomic<std::uint16_t>));
}

}  // namespace eaae
