#include "eaae/core/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "eaae/core/error.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace eaae {
namespace {

// Polls `done` for up to 50 us; true when it held within that time.
template <typename Done>
bool SpinUntil(Done&& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
  while (true) {
    for (int k = 0; k < 16; ++k) {
      if (done()) return true;
#if defined(__SSE2__)
      _mm_pause();
#endif
    }
    if (std::chrono::steady_clock::now() > until) return false;
  }
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  Require(threads >= 1 && threads <= 64, "threads", threads, "in [1, 64]");
  workers_.reserve(static_cast<size_t>(threads - 1));
  for (int w = 1; w < threads; ++w) workers_.emplace_back([this] { Work(); });
}

ThreadPool::~ThreadPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::RunShare() {
  const std::function<void(int)>& f = *job_;
  for (int i = next_++; i < n_; i = next_++) {
    try {
      f(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void ThreadPool::Work() {
  std::uint64_t seen = 0;
  while (true) {
    // Loops come 30 or more times a simulated second, a fraction of a millisecond apart: a
    // short spin takes the next one without the sleep and wake-up a blocking wait costs.
    SpinUntil([&] { return posted_.load(std::memory_order_acquire) != seen; });
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || posted_.load(std::memory_order_relaxed) != seen; });
      if (stop_) return;
      seen = posted_.load(std::memory_order_relaxed);
    }
    RunShare();
    if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_one();
    }
  }
}

void ThreadPool::ParallelFor(int n, const std::function<void(int)>& f) {
  if (n <= 0) return;
  const std::lock_guard<std::mutex> loop(loop_mutex_);
  if (workers_.empty() || n == 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    job_ = &f;
    n_ = n;
    next_ = 0;
    error_ = nullptr;
    busy_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    posted_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  RunShare();
  SpinUntil([&] { return busy_.load(std::memory_order_acquire) == 0; });
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_.load(std::memory_order_acquire) == 0; });
  job_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void ParallelFor(int n, int threads, const std::function<void(int)>& f) {
  const int workers = std::max(1, std::min(threads, n));
  if (workers == 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) f(i);
    });
  }
  for (auto& t : pool) t.join();
}

}  // namespace eaae
