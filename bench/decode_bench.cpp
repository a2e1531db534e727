// BM_Decode/<model>: LiDAR packets per second through decode + scan assembly (DESIGN 9: goal
// >= 100x the sensor's packet rate on one core: VLP-16 754/s, OS1-128 at 1024x20 1280/s).
// Packets are synthetic, made by the codecs' own encoders; one iteration = one packet. The
// counter x_realtime is the measured packet rate divided by the sensor's.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "saflip/ouster/ouster_scan.hpp"
#include "saflip/velodyne/velodyne_encoder.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace {

namespace v = saflip::drivers::velodyne;
namespace o = saflip::drivers::ouster;

constexpr double kVlp16PacketsPerS = 754.0;
constexpr double kOs1PacketsPerS = 1280.0;

// Two seconds of VLP-16 at 600 rpm, strongest return, ~10 % no-returns.
const std::vector<std::array<std::uint8_t, v::kPacketBytes>>& vlp16_packets() {
  static const auto packets = [] {
    std::vector<std::array<std::uint8_t, v::kPacketBytes>> out(1508);
    const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> range(0.5F, 100.0F);
    std::vector<float> r(24 * v::kLasers);
    std::vector<std::uint8_t> in(24 * v::kLasers, 40);
    for (std::size_t k = 0; k < out.size(); ++k) {
      for (float& x : r) {
        x = rng() % 10 == 0 ? 0.0F : range(rng);
      }
      v::encode_ranges(cfg, static_cast<std::uint32_t>(static_cast<double>(k) * v::packet_period_us(cfg.mode)),
                       static_cast<double>(k) * v::azimuth_step_per_packet_cdeg(cfg), r, in, {}, {}, out[k]);
    }
    return out;
  }();
  return packets;
}

void BM_Decode_vlp16(benchmark::State& state) {
  const auto& packets = vlp16_packets();
  v::ScanAssembler assembler;
  assembler.init({v::Model::kVlp16});
  const auto cycle_us =
      static_cast<std::uint32_t>(static_cast<double>(packets.size()) * v::packet_period_us(v::ReturnMode::kStrongest));
  std::size_t k = 0;
  std::uint32_t offset_us = 0;
  std::uint64_t scans = 0;
  v::Packet pkt;
  for (auto _ : state) {
    saflip::hal::LidarDrop why{};
    if (v::decode_packet(packets[k], v::Model::kVlp16, pkt, why)) {
      pkt.timestamp_us = (pkt.timestamp_us + offset_us) % v::kMicrosPerHour;  // keep time moving on replay
      scans += assembler.add(pkt, 0) ? 1U : 0U;
    }
    benchmark::DoNotOptimize(assembler.completed().columns());
    if (++k == packets.size()) {
      k = 0;
      offset_us += cycle_us;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / kVlp16PacketsPerS, benchmark::Counter::kIsRate);
  state.counters["scans"] = static_cast<double>(scans);
  state.counters["dropped"] = static_cast<double>(assembler.counters().dropped(saflip::hal::LidarDrop::kOutOfOrder));
}

o::SensorInfo os1_128() {
  o::SensorInfo info;
  info.profile = o::Profile::kLegacy;
  info.pixels_per_column = 128;
  info.columns_per_frame = 1024;
  info.column_window_last = 1023;
  info.frequency_hz = 20.0;
  info.lidar_origin_to_beam_origin_mm = 15.806;
  for (int b = 0; b < 128; ++b) {
    info.beam_altitude_deg.push_back(22.5 - 45.0 * b / 127.0);
    info.beam_azimuth_deg.push_back((b % 4 - 1.5) * 1.4);
  }
  return info;
}

// One second of OS1-128 at 1024x20: 20 frames of 64 LEGACY packets (24896 bytes each).
const std::vector<std::vector<std::uint8_t>>& os1_packets() {
  static const auto packets = [] {
    const o::SensorInfo info = os1_128();
    const o::BeamOrder order = o::beam_order(info);
    const std::size_t bytes = o::packet_format(info.profile, 128).packet_bytes;
    std::vector<std::vector<std::uint8_t>> out;
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> range(0.5F, 120.0F);
    std::vector<float> r(std::size_t{16} * 128);
    std::vector<std::uint8_t> refl(std::size_t{16} * 128, 30);
    std::vector<o::ColumnInput> cols(16);
    for (std::uint16_t frame = 0; frame < 20; ++frame) {
      for (std::uint32_t first = 0; first < 1024; first += 16) {
        for (std::uint32_t c = 0; c < 16; ++c) {
          cols[c] = {frame * 50'000'000ULL + (first + c) * 48'828ULL, static_cast<std::uint16_t>(first + c), true};
        }
        for (float& x : r) {
          x = rng() % 10 == 0 ? 0.0F : range(rng);
        }
        std::vector<std::uint8_t> p(bytes);
        o::encode_packet(info, order, frame, cols, r, refl, p);
        out.push_back(std::move(p));
      }
    }
    return out;
  }();
  return packets;
}

void BM_Decode_os1_128_legacy(benchmark::State& state) {
  const auto& packets = os1_packets();
  o::ScanAssembler assembler;
  const char* what = nullptr;
  if (!assembler.init(os1_128(), what)) {
    state.SkipWithError(what);
    return;
  }
  std::size_t k = 0;
  std::uint64_t scans = 0;
  for (auto _ : state) {
    scans += assembler.add(packets[k], 0) ? 1U : 0U;
    benchmark::DoNotOptimize(assembler.completed().columns());
    k = k + 1 == packets.size() ? 0 : k + 1;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / kOs1PacketsPerS, benchmark::Counter::kIsRate);
  state.counters["scans"] = static_cast<double>(scans);
  state.counters["dropped"] = static_cast<double>(assembler.counters().dropped(saflip::hal::LidarDrop::kOutOfOrder));
}

[[maybe_unused]] const bool registered = [] {
  benchmark::RegisterBenchmark("BM_Decode/vlp16", BM_Decode_vlp16);
  benchmark::RegisterBenchmark("BM_Decode/os1-128-legacy", BM_Decode_os1_128_legacy);
  return true;
}();

}  // namespace
