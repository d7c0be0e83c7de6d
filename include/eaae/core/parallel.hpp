#pragma once
// The one place the library starts threads: a pool of persistent workers running blocking
// parallel loops. Per-frame loops (camera rows, ray walks, distance transforms) run 30 times a
// simulated second; starting threads for each cost more than the work they shared.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace eaae {

class ThreadPool {
 public:
  /// `threads` in [1, 64]: the caller's thread and threads - 1 workers.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Runs f(i) for every i in [0, n), on the caller and the workers; returns when every call
  /// has. The first exception thrown by a call is rethrown here (the other calls still run).
  /// Calls from several threads are taken one loop at a time.
  void ParallelFor(int n, const std::function<void(int)>& f);

 private:
  void Work();
  void RunShare();
  std::mutex loop_mutex_;  // one loop at a time
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_{nullptr};
  int n_{0};
  std::atomic<int> next_{0};
  std::atomic<int> busy_{0};              // workers still in the current loop
  std::atomic<std::uint64_t> posted_{0};  // loops posted so far
  bool stop_{false};
  std::exception_ptr error_;
  std::vector<std::thread> workers_;
};

/// A one-off loop on up to `threads` threads, started and joined here (for loops too rare for a
/// pool to pay off).
void ParallelFor(int n, int threads, const std::function<void(int)>& f);

}  // namespace eaae
