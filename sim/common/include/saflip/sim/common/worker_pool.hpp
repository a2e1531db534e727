#pragma once
// A fixed set of worker threads, started once, that split one range of independent items with the
// caller: the simulator's per-cycle work (a few thousand LiDAR rays, a dozen packets) is too small
// to pay for starting threads each time, but worth splitting over the cores.
//
// run(items, grain, task, context) calls task(context, begin, end) on contiguous shares of
// [0, items), each a whole number of `grain`s but the last, one share per thread, the caller's
// thread taking the first; it returns when every share is done. Tasks must not touch shared
// state except through their own indices.
//
// Thread context: construct, run() and destroy from one thread; workers run tasks only inside
// run(), and spin (yielding) for up to 2 ms after each before they sleep. Allocates the threads at
// construction; run() allocates nothing.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace saflip::sim {

class WorkerPool {
 public:
  using Task = void (*)(void* context, std::size_t begin, std::size_t end);

  /// `threads` counts the caller's thread too; 0 = one per hardware thread; 1 = no workers.
  explicit WorkerPool(unsigned threads) {
    const unsigned total = threads == 0 ? std::max(1U, std::thread::hardware_concurrency()) : threads;
    workers_.reserve(total - 1);
    for (unsigned k = 1; k < total; ++k) {
      workers_.emplace_back([this, k] { work(k); });
    }
  }
  ~WorkerPool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true, std::memory_order_release);
    }
    wake_.notify_all();
    for (auto& w : workers_) {
      w.join();
    }
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  WorkerPool(WorkerPool&&) = delete;
  WorkerPool& operator=(WorkerPool&&) = delete;

  [[nodiscard]] unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1U; }

  /// O(items / threads) of task time plus one hand-over per worker; with one grain or less, or no
  /// workers, the caller runs it all.
  void run(std::size_t items, std::size_t grain, Task task, void* context) {
    grain = std::max<std::size_t>(1, grain);
    if (workers_.empty() || items <= grain) {
      task(context, 0, items);
      return;
    }
    const std::size_t grains = (items + grain - 1) / grain;
    const std::size_t per = (grains + threads() - 1) / threads() * grain;
    items_ = items;
    per_share_ = per;
    task_ = task;
    context_ = context;
    pending_.store(static_cast<unsigned>(workers_.size()), std::memory_order_relaxed);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      generation_.fetch_add(1, std::memory_order_release);  // publishes the fields above
    }
    wake_.notify_all();
    task(context, 0, std::min(items, per));
    if (!spin_until([&] { return pending_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
    }
  }

 private:
  // Batches come every few hundred microseconds while a simulation runs, and a sleeping thread
  // takes tens of microseconds to wake (more in a virtual machine): both sides first spin,
  // yielding the core, for up to this long before they sleep.
  static constexpr std::chrono::microseconds kSpin{2000};

  template <typename Ready>
  static bool spin_until(Ready ready) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (!ready()) {
      if (std::chrono::steady_clock::now() > until) {
        return false;
      }
      std::this_thread::yield();  // gives way to any other runnable thread
    }
    return true;
  }

  void work(unsigned index) {
    std::uint64_t seen = 0;
    for (;;) {
      auto fresh = [&] {
        return stop_.load(std::memory_order_acquire) || generation_.load(std::memory_order_acquire) != seen;
      };
      if (!spin_until(fresh)) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, fresh);
      }
      if (stop_.load(std::memory_order_acquire)) {
        return;
      }
      seen = generation_.load(std::memory_order_acquire);
      const std::size_t begin = std::min(items_, static_cast<std::size_t>(index) * per_share_);
      const std::size_t end = std::min(items_, begin + per_share_);
      if (begin < end) {
        task_(context_, begin, end);
      }
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        const std::lock_guard<std::mutex> lock(mutex_);  // so the caller cannot miss the notify
        done_.notify_one();
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::atomic<std::uint64_t> generation_{0};  // bumped per run() handed to the workers
  std::atomic<unsigned> pending_{0};          // workers still on the current run()
  std::atomic<bool> stop_{false};
  std::size_t items_ = 0;
  std::size_t per_share_ = 0;
  Task task_ = nullptr;
  void* context_ = nullptr;
  std::vector<std::thread> workers_;
};

}  // namespace saflip::sim
