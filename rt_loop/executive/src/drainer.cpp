#include "saflip/rt/drainer.hpp"

#include <algorithm>
#include <chrono>

namespace saflip::rt {

NonRtDrainer::~NonRtDrainer() {
  stop();
}

bool NonRtDrainer::add(Callback callback) {
  if (running() || !callback) {
    return false;
  }
  callbacks_.push_back(std::move(callback));
  return true;
}

bool NonRtDrainer::start(std::int64_t period_ns) {
  if (running() || period_ns <= 0) {
    return false;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this, period = std::max<std::int64_t>(period_ns, 1'000'000)] { loop(period); });
  return true;
}

void NonRtDrainer::stop() {
  if (!running()) {
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

bool NonRtDrainer::drain_once() {
  if (running()) {
    return false;
  }
  run_all();
  return true;
}

std::uint64_t NonRtDrainer::rounds() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return rounds_;
}

void NonRtDrainer::run_all() {
  for (const Callback& c : callbacks_) {
    c();
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  ++rounds_;
}

void NonRtDrainer::loop(std::int64_t period_ns) {
  const auto period = std::chrono::nanoseconds(period_ns);
  auto next = std::chrono::steady_clock::now() + period;
  while (true) {
    bool stopping = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      stopping = wake_.wait_until(lock, next, [this] { return stop_; });
    }
    run_all();  // after the stop too: the last drain takes what was pushed before stop()
    if (stopping) {
      return;
    }
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) {
      next = now + period;  // a slow drain: no burst of catch-up rounds either
    }
  }
}

}  // namespace saflip::rt
