#pragma once
/// \file batch/parallel.hpp
/// A small pool of std::threads for the batch kernels (batch/batch.hpp): the caller's
/// thread and threads - 1 workers take chunks of one job from a shared counter until none
/// is left. Set-up code only (it allocates and starts threads); not for bare-metal targets,
/// which is why ccr.hpp does not include it.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace ccr {

/// A fixed set of threads that run one job at a time, split into chunks.
class ThreadPool {
 public:
  /// threads in total, the calling thread included; 0 means std::thread::hardware_concurrency().
  explicit ThreadPool(int threads = 0) {
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { work(w); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  /// Threads in total (the caller included).
  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls task(chunk, worker) once for every chunk in [0, chunks), spread over the threads
  /// (worker in [0, size()), 0 the calling thread; no two calls with the same worker run at
  /// once); returns when every call has returned. task must not throw.
  template <typename Task>
  void run(long chunks, Task&& task) {
    if (workers_.empty() || chunks <= 1) {
      for (long c = 0; c < chunks; ++c) task(c, 0);
      return;
    }
    using F = std::remove_reference_t<Task>;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      call_ = [](void* ctx, long chunk, int worker) { (*static_cast<F*>(ctx))(chunk, worker); };
      context_ = const_cast<void*>(static_cast<const void*>(&task));
      chunks_ = chunks;
      next_.store(0);
      busy_ = static_cast<int>(workers_.size());
      ++generation_;
    }
    wake_.notify_all();
    drain(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return busy_ == 0; });
  }

 private:
  void drain(int worker) {
    for (long c = next_.fetch_add(1); c < chunks_; c = next_.fetch_add(1)) call_(context_, c, worker);
  }
  void work(int worker) {
    long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      drain(worker);
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  void (*call_)(void*, long, int) = nullptr;
  void* context_ = nullptr;
  long chunks_ = 0;
  std::atomic<long> next_{0};
  int busy_ = 0;
  long generation_ = 0;
  bool stop_ = false;
};

}  // namespace ccr
