#pragma once
// Ray batches cast on several cores at once, on a WorkerPool (threads started once): each thread
// takes a contiguous share in whole packets of 16 (World::cast_batch), so hits are the same as
// one thread's, bit for bit.
//
// Thread context: construct, cast() and destroy from one thread. Allocates the threads at
// construction; cast() allocates nothing.

#include <cstddef>
#include <span>

#include "saflip/sim/common/worker_pool.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

class CastPool {
 public:
  /// `threads` counts the caller's thread too; 0 = one per hardware thread; 1 = no workers.
  CastPool(const World& world, unsigned threads) : world_(world), pool_(threads) {}

  /// hits[i] answers rays[i], as World::cast_batch; false (nothing touched) when the spans differ
  /// in size. Batches below kMinRaysToSplit stay on the caller's thread. O(rays log triangles /
  /// threads) plus one wake-up per worker.
  bool cast(std::span<const Ray> rays, std::span<RayHit> hits);

  [[nodiscard]] unsigned threads() const { return pool_.threads(); }

  static constexpr std::size_t kMinRaysToSplit = 1024;

 private:
  const World& world_;
  WorkerPool pool_;
};

}  // namespace saflip::sim
