#include "eaae/core/parallel.hpp"

#include <algorithm>
#include <utility>

#include "eaae/core/error.hpp"

namespace eaae {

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
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    lock.unlock();
    RunShare();
    lock.lock();
    if (--busy_ == 0) done_.notify_one();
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
    busy_ = static_cast<int>(workers_.size());
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  RunShare();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == 0; });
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
