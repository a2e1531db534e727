#pragma once
// Ray batches cast on several cores at once, with threads started once: the simulated LiDAR casts
// a few thousand rays between two flight-software cycles, too few to pay for starting threads per
// batch (World::cast_batch_parallel) but enough to split. Each thread takes a contiguous share in
// whole packets of 16 (World::cast_batch), so hits are the same as one thread's, bit for bit.
//
// Thread context: construct, cast() and destroy from one thread; the workers only run inside
// cast(). Allocates the threads at construction; cast() allocates nothing.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

class CastPool {
 public:
  /// `threads` counts the caller's thread too; 0 = one per hardware thread. 1 = no workers.
  CastPool(const World& world, unsigned threads);
  ~CastPool();
  CastPool(const CastPool&) = delete;
  CastPool& operator=(const CastPool&) = delete;

  /// hits[i] answers rays[i], as World::cast_batch; false (nothing touched) when the spans differ
  /// in size. Batches below kMinRaysToSplit stay on the caller's thread. O(rays log triangles /
  /// threads) plus one wake-up per worker.
  bool cast(std::span<const Ray> rays, std::span<RayHit> hits);

  [[nodiscard]] unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1U; }

  static constexpr std::size_t kMinRaysToSplit = 1024;

 private:
  void work(unsigned index);
  [[nodiscard]] std::span<const Ray>::size_type share_begin(unsigned index) const;

  const World& world_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // bumped per batch handed to the workers
  unsigned pending_ = 0;          // workers still casting the current batch
  bool stop_ = false;
  std::span<const Ray> rays_;
  std::span<RayHit> hits_;
  std::size_t per_share_ = 0;
  std::vector<std::thread> workers_;
};

}  // namespace saflip::sim
