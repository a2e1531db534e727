#pragma once
// The non-real-time side of the loop (DESIGN 6): one std::thread that calls registered drain
// callbacks - the flight log writer, captures.csv, operator messages, a health summary - at a low
// rate until stopped. The loop never waits for it: the loop only pushes into the lock-free SPSC
// rings (rt_loop/telemetry), a full ring drops and counts, and each callback pops what is there.
//
// The simulator does not start the thread: it calls drain_once() on its own thread between cycles
// so a run stays deterministic, with the same callbacks.
//
// Threading: add() before start(); start()/stop() from the owning thread; callbacks run on the
// drainer thread (or the caller of drain_once()), one at a time, in the order added. stop() runs
// one last drain after the thread has seen the stop, so what was pushed before stop() is drained.
// Host-side code: allocates at add() and start().

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace saflip::rt {

class NonRtDrainer {
 public:
  using Callback = std::function<void()>;

  NonRtDrainer() = default;
  NonRtDrainer(const NonRtDrainer&) = delete;
  NonRtDrainer& operator=(const NonRtDrainer&) = delete;
  NonRtDrainer(NonRtDrainer&&) = delete;
  NonRtDrainer& operator=(NonRtDrainer&&) = delete;
  ~NonRtDrainer();  // stop()

  /// Registers a callback; false once started.
  bool add(Callback callback);
  /// Starts the thread, draining every `period_ns` (at least 1 ms). False when already running or
  /// the period is not positive.
  bool start(std::int64_t period_ns);
  /// Wakes the thread, waits for it to finish its last drain and joins it. Idempotent.
  void stop();
  /// Runs every callback once on the calling thread. Only when the thread is not running.
  bool drain_once();

  [[nodiscard]] bool running() const { return thread_.joinable(); }
  /// Drain rounds completed (on the thread or by drain_once()).
  [[nodiscard]] std::uint64_t rounds() const;

 private:
  void loop(std::int64_t period_ns);
  void run_all();

  std::vector<Callback> callbacks_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::uint64_t rounds_ = 0;
};

}  // namespace saflip::rt
