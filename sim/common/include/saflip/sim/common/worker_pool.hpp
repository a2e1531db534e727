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
// Thread context: construct, run() and destroy from one thread; workers run only inside run().
// Allocates the threads at construction; run() allocates nothing.

#include <algorithm>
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
      stop_ = true;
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

  /// O(items / threads) of task time plus one wake-up per worker; with one grain or less, or no
  /// workers, the caller runs it all.
  void run(std::size_t items, std::size_t grain, Task task, void* context) {
    grain = std::max<std::size_t>(1, grain);
    if (workers_.empty() || items <= grain) {
      task(context, 0, items);
      return;
    }
    const std::size_t grains = (items + grain - 1) / grain;
    const std::size_t per = (grains + threads() - 1) / threads() * grain;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      items_ = items;
      per_share_ = per;
      task_ = task;
      context_ = context;
      pending_ = static_cast<unsigned>(workers_.size());
      ++generation_;
    }
    wake_.notify_all();
    task(context, 0, std::min(items, per));
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return pending_ == 0; });
  }

 private:
  void work(unsigned index) {
    std::uint64_t seen = 0;
    for (;;) {
      Task task = nullptr;
      void* context = nullptr;
      std::size_t begin = 0;
      std::size_t end = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) {
          return;
        }
        seen = generation_;
        begin = std::min(items_, static_cast<std::size_t>(index) * per_share_);
        end = std::min(items_, begin + per_share_);
        task = task_;
        context = context_;
      }
      if (begin < end) {
        task(context, begin, end);
      }
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        --pending_;
      }
      done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // bumped per run() handed to the workers
  unsigned pending_ = 0;          // workers still on the current run()
  bool stop_ = false;
  std::size_t items_ = 0;
  std::size_t per_share_ = 0;
  Task task_ = nullptr;
  void* context_ = nullptr;
  std::vector<std::thread> workers_;
};

}  // namespace saflip::sim
