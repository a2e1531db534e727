// libFuzzer target: Ouster lidar and IMU packets through the scan assembler, with a fixed
// metadata (16 beams, 512 columns; LEGACY or RNG19 chosen by the first byte).
// Input: one option byte, then length-prefixed packets (fuzz_input.hpp).
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "saflip/ouster/ouster_scan.hpp"

namespace o = saflip::drivers::ouster;

namespace {

o::SensorInfo fixed_info(o::Profile profile) {
  o::SensorInfo info;
  info.profile = profile;
  info.pixels_per_column = 16;
  info.columns_per_frame = 512;
  info.column_window_first = 0;
  info.column_window_last = 511;
  info.lidar_origin_to_beam_origin_mm = 15.806;
  for (int b = 0; b < 16; ++b) {
    info.beam_altitude_deg.push_back(16.0 - 2.0 * b);
    info.beam_azimuth_deg.push_back(b % 2 == 0 ? 3.0 : -3.0);
  }
  info.serial = 992210000957ULL;
  info.init_id = 5431293;
  return info;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) {
    return 0;
  }
  static o::ScanAssembler assemblers[2];
  static const bool ready = [] {
    const char* what = nullptr;
    return assemblers[0].init(fixed_info(o::Profile::kLegacy), what) &&
           assemblers[1].init(fixed_info(o::Profile::kRng19Rfl8Sig16Nir16), what);
  }();
  if (!ready) {
    std::abort();
  }
  o::ScanAssembler& a = assemblers[data[0] & 1];
  a.reset();  // independent, reproducible runs
  saflip::fuzz::PacketSplitter split({data + 1, size - 1});
  std::span<const std::uint8_t> p;
  auto check = [&] {
    const auto& s = a.completed();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if ((s.valid()[i] != 0) != std::isfinite(s.xyz_m()[i].x())) {
        std::abort();
      }
    }
  };
  while (split.next(p)) {
    o::ImuPacket imu;
    saflip::hal::LidarDrop why{};
    if (o::decode_imu_packet(p, imu, why) && !std::isfinite(imu.accel_g[0])) {
      std::abort();
    }
    if (a.add(p, 0)) {
      check();
    }
  }
  if (a.flush()) {
    check();
  }
  return 0;
}
