// libFuzzer target for the point-cloud readers behind `saflip plan` (DESIGN 10, 11): any bytes as a
// PLY and as a PCD file must give a cloud or a message - never a crash, a hang or a huge allocation.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "saflip/sim/point_cloud_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  saflip::sim::PointCloud cloud;
  std::string error;
  const bool ply = saflip::sim::parse_ply(bytes, "fuzz.ply", cloud, error);
  if (ply != error.empty()) {
    __builtin_trap();  // success must come without a message, failure with one
  }
  error.clear();
  const bool pcd = saflip::sim::parse_pcd(bytes, "fuzz.pcd", cloud, error);
  if (pcd != error.empty()) {
    __builtin_trap();
  }
  (void)saflip::sim::detect_cloud_format(bytes);
  return 0;
}
