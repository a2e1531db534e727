#include "saflip/sim/world/cast_pool.hpp"

#include <algorithm>

namespace saflip::sim {

CastPool::CastPool(const World& world, unsigned threads) : world_(world) {
  const unsigned total = threads == 0 ? std::max(1U, std::thread::hardware_concurrency()) : threads;
  workers_.reserve(total - 1);
  for (unsigned k = 1; k < total; ++k) {
    workers_.emplace_back([this, k] { work(k); });
  }
}

CastPool::~CastPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) {
    w.join();
  }
}

std::size_t CastPool::share_begin(unsigned index) const {
  return std::min(rays_.size(), static_cast<std::size_t>(index) * per_share_);
}

void CastPool::work(unsigned index) {
  std::uint64_t seen = 0;
  for (;;) {
    std::span<const Ray> rays;
    std::span<RayHit> hits;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) {
        return;
      }
      seen = generation_;
      const std::size_t begin = share_begin(index);
      const std::size_t end = std::min(rays_.size(), begin + per_share_);
      rays = rays_.subspan(begin, end - begin);
      hits = hits_.subspan(begin, end - begin);
    }
    world_.cast_batch(rays, hits);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      --pending_;
    }
    done_.notify_one();
  }
}

bool CastPool::cast(std::span<const Ray> rays, std::span<RayHit> hits) {
  if (rays.size() != hits.size()) {
    return false;
  }
  if (workers_.empty() || rays.size() < kMinRaysToSplit) {
    return world_.cast_batch(rays, hits);
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    rays_ = rays;
    hits_ = hits;
    // Whole 16-ray packets per share, so every packet but the very last is full.
    per_share_ = (rays.size() / threads() + 15) / 16 * 16;
    pending_ = static_cast<unsigned>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  const std::size_t mine = std::min(rays.size(), per_share_);
  world_.cast_batch(rays.first(mine), hits.first(mine));
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  return true;
}

}  // namespace saflip::sim
