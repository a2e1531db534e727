#include "saflip/sim/world/cast_pool.hpp"

namespace saflip::sim {
namespace {

struct Batch {
  const World* world;
  std::span<const Ray> rays;
  std::span<RayHit> hits;
};

void cast_share(void* context, std::size_t begin, std::size_t end) {
  const auto& b = *static_cast<const Batch*>(context);
  b.world->cast_batch(b.rays.subspan(begin, end - begin), b.hits.subspan(begin, end - begin));
}

}  // namespace

bool CastPool::cast(std::span<const Ray> rays, std::span<RayHit> hits) {
  if (rays.size() != hits.size()) {
    return false;
  }
  if (rays.size() < kMinRaysToSplit) {
    return world_.cast_batch(rays, hits);
  }
  Batch batch{&world_, rays, hits};
  constexpr std::size_t kPacket = 16;  // Embree's packet: shares keep every packet but the last full
  pool_.run(rays.size(), kPacket, &cast_share, &batch);
  return true;
}

}  // namespace saflip::sim
