// LiDAR point geometry as properties (DESIGN 5, notes/lidar-formats.md): random sensors and random
// packets, every decoded point checked against the formula written out again here in double.
//
// Ouster: random beam tables (altitudes in any order, azimuth offsets), beam-origin offsets,
// lidar_to_sensor transforms (any rotation and translation), frame widths and column windows; the
// point at (ring r, column c) must be the r-th lowest beam's, by the OS1 manual's formula at
// encoder angle 2 pi (1 - c / W).
// Velodyne: every model, random start azimuths and rotation rates, random ranges; the point at
// (ring r, column j) must lie at the r-th lowest laser's elevation and at the azimuth of its
// firing (block azimuth plus the packet-wide rate times the firing's offset), with
// y = -r cos(w) sin(a).
// A failure names its seed; SAFLIP_PROPERTY_SEED=<n> replays from base seed n.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "saflip/ouster/ouster_scan.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace o = saflip::drivers::ouster;
namespace v = saflip::drivers::velodyne;
using Eigen::Vector3d;

namespace {

constexpr double kPi = std::numbers::pi;

std::uint32_t base_seed() {
  const char* env = std::getenv("SAFLIP_PROPERTY_SEED");
  return env != nullptr ? static_cast<std::uint32_t>(std::strtoul(env, nullptr, 10)) : 20'260'617U;
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// Beams sorted by altitude, ties by index: ring r is rank_order[r].
std::vector<std::uint32_t> rank_order(const std::vector<double>& altitude) {
  std::vector<std::uint32_t> beams(altitude.size());
  std::iota(beams.begin(), beams.end(), 0U);
  std::stable_sort(beams.begin(), beams.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return altitude[a] < altitude[b]; });
  return beams;
}

// --- Ouster ---

struct OusterCase {
  o::SensorInfo info;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vector3d translation_mm = Vector3d::Zero();
};

OusterCase random_ouster(std::mt19937& rng) {
  OusterCase c;
  o::SensorInfo& info = c.info;
  info.profile = (rng() & 1U) != 0 ? o::Profile::kLegacy : o::Profile::kRng19Rfl8Sig16Nir16;
  info.pixels_per_column = (rng() & 1U) != 0 ? 16 : 32;
  const std::uint32_t widths[] = {512, 1024, 2048};
  info.columns_per_frame = widths[rng() % 3];
  // A window of one to three packets somewhere in the frame: the scan completes on its last column.
  const auto packets = static_cast<std::uint32_t>(1 + rng() % 3);
  info.column_window_first = 16 * static_cast<std::uint32_t>(rng() % (info.columns_per_frame / 16 - packets));
  info.column_window_last = info.column_window_first + 16 * packets - 1;
  for (std::uint32_t b = 0; b < info.pixels_per_column; ++b) {
    info.beam_altitude_deg.push_back(uniform(rng, -45.0, 45.0));
    info.beam_azimuth_deg.push_back(uniform(rng, -6.0, 6.0));
  }
  info.lidar_origin_to_beam_origin_mm = uniform(rng, 0.0, 30.0);
  const Vector3d axis = Vector3d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
  c.rotation = Eigen::AngleAxisd(uniform(rng, -kPi, kPi), axis).toRotationMatrix();
  c.translation_mm = Vector3d(uniform(rng, -60, 60), uniform(rng, -60, 60), uniform(rng, -60, 60));
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      info.lidar_to_sensor_transform[static_cast<std::size_t>(4 * r + k)] = c.rotation(r, k);
    }
    info.lidar_to_sensor_transform[static_cast<std::size_t>(4 * r + 3)] = c.translation_mm[r];
  }
  return c;
}

// The OS1 manual's formula, in mm, then the transform, in metres.
Vector3d ouster_reference_m(const OusterCase& c, std::uint32_t beam, std::uint32_t column, double range_mm) {
  const o::SensorInfo& info = c.info;
  const double theta_e = 2.0 * kPi * (1.0 - static_cast<double>(column) / info.columns_per_frame);
  const double theta_a = -2.0 * kPi * info.beam_azimuth_deg[beam] / 360.0;
  const double phi = 2.0 * kPi * info.beam_altitude_deg[beam] / 360.0;
  const double n = info.lidar_origin_to_beam_origin_mm;
  const Vector3d p_mm((range_mm - n) * std::cos(theta_e + theta_a) * std::cos(phi) + n * std::cos(theta_e),
                      (range_mm - n) * std::sin(theta_e + theta_a) * std::cos(phi) + n * std::sin(theta_e),
                      (range_mm - n) * std::sin(phi));
  return (c.rotation * p_mm + c.translation_mm) * 1e-3;
}

TEST(OusterGeometryProperties, GivenRandomBeamTablesTransformsAndWindows_WhenAssembled_ThenEveryPointIsTheFormulas) {
  const std::uint32_t seed0 = base_seed();
  for (std::uint32_t kase = 0; kase < 120; ++kase) {
    const std::uint32_t seed = seed0 + kase;
    std::mt19937 rng(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const OusterCase c = random_ouster(rng);
    const o::SensorInfo& info = c.info;
    const std::uint32_t n = info.pixels_per_column;
    o::ScanAssembler a;
    const char* what = nullptr;
    ASSERT_TRUE(a.init(info, what)) << what;
    const o::BeamOrder order = o::beam_order(info);
    const std::size_t bytes = o::packet_format(info.profile, n).packet_bytes;
    // Ranges in ring order, as the encoder takes them: ring r is the r-th lowest beam.
    std::vector<float> ranges(std::size_t{16} * n);
    const std::vector<std::uint8_t> reflectivity(std::size_t{16} * n, 9);
    std::vector<float> sent(static_cast<std::size_t>(info.columns_per_frame) * n, 0.0F);
    bool finished = false;
    for (std::uint32_t first = info.column_window_first; first <= info.column_window_last; first += 16) {
      std::vector<o::ColumnInput> cols(16);
      for (std::uint32_t k = 0; k < 16; ++k) {
        cols[k].measurement_id = static_cast<std::uint16_t>(first + k);
        cols[k].timestamp_ns = 1'000'000'000ULL + (first + k) * 48'828ULL;
      }
      for (std::size_t k = 0; k < ranges.size(); ++k) {
        ranges[k] = rng() % 10 == 0 ? 0.0F : static_cast<float>(std::round(uniform(rng, 0.5, 120.0) * 1000.0) / 1000.0);
        sent[static_cast<std::size_t>(first) * n + k] = ranges[k];
      }
      std::vector<std::uint8_t> pkt(bytes);
      ASSERT_TRUE(o::encode_packet(info, order, 7, cols, ranges, reflectivity, pkt));
      finished = a.add(pkt, 1) || finished;
    }
    ASSERT_TRUE(finished);
    const saflip::hal::LidarScan& s = a.completed();
    ASSERT_TRUE(s.meta.complete);
    const std::vector<std::uint32_t> beam_of_ring = rank_order(info.beam_altitude_deg);
    for (std::uint32_t col = info.column_window_first; col <= info.column_window_last; ++col) {
      for (std::uint32_t r = 0; r < n; ++r) {
        const std::size_t i = s.index(r, col);
        const float want = sent[static_cast<std::size_t>(col) * n + r];
        if (want == 0.0F) {
          ASSERT_EQ(s.valid()[i], 0) << "ring " << r << " column " << col;
          continue;
        }
        ASSERT_EQ(s.valid()[i], 1) << "ring " << r << " column " << col;
        ASSERT_NEAR(s.range_m()[i], want, 5e-4F) << "ring " << r << " column " << col;
        const double range_mm = std::round(static_cast<double>(want) * 1000.0);
        const Vector3d expected = ouster_reference_m(c, beam_of_ring[r], col, range_mm);
        ASSERT_LT((s.xyz_m()[i].cast<double>() - expected).norm(), 2e-4)
            << "ring " << r << " column " << col << " got " << s.xyz_m()[i].transpose() << " want "
            << expected.transpose();
      }
    }
  }
}

// --- Velodyne ---

TEST(VelodyneGeometryProperties, GivenRandomModelsAzimuthsAndRates_WhenAssembled_ThenEveryPointLiesOnItsFiring) {
  const std::uint32_t seed0 = base_seed() + 1000U;
  const v::Model models[] = {v::Model::kVlp16, v::Model::kPuckLite, v::Model::kVlp16HiRes};
  // One assembler per model, reset per case: init() sizes buffers for a revolution at min_rpm.
  std::array<v::ScanAssembler, 3> assemblers;
  for (std::size_t m = 0; m < 3; ++m) {
    v::ScanConfig cfg;
    cfg.model = models[m];
    ASSERT_TRUE(assemblers[m].init(cfg));
  }
  for (std::uint32_t kase = 0; kase < 300; ++kase) {
    const std::uint32_t seed = seed0 + kase;
    std::mt19937 rng(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::size_t model_index = rng() % 3;
    const v::Model model = models[model_index];
    const v::ModelInfo& info = v::model_info(model);
    // Azimuth units per ns at 300..1200 rpm; block azimuths as the sensor stamps them (rounded).
    const double rpm = uniform(rng, 300.0, 1200.0);
    const double rate = rpm / 60.0 * v::kAzimuthUnitsPerRev / 1e9;
    const double span = rate * v::kBlockDurationNs * (v::kBlocks - 1);
    const double az0 = uniform(rng, 0.0, v::kAzimuthUnitsPerRev - span - 200.0);  // no wrap in the packet
    v::Packet pkt;
    pkt.mode = (rng() & 1U) != 0 ? v::ReturnMode::kStrongest : v::ReturnMode::kLast;
    pkt.product_id = info.product_ids[0];
    pkt.timestamp_us = static_cast<std::uint32_t>(rng() % 3'000'000'000U);
    for (std::size_t b = 0; b < v::kBlocks; ++b) {
      pkt.blocks[b].azimuth_cdeg =
          static_cast<std::uint16_t>(std::lround(az0 + rate * v::kBlockDurationNs * static_cast<double>(b)));
      for (std::size_t ch = 0; ch < v::kChannelsPerBlock; ++ch) {
        pkt.blocks[b].distance_2mm[ch] = rng() % 10 == 0 ? 0 : static_cast<std::uint16_t>(250 + rng() % 50'000);
        pkt.blocks[b].reflectivity[ch] = static_cast<std::uint8_t>(rng());
      }
    }
    std::array<std::uint8_t, v::kPacketBytes> wire{};
    v::encode_packet(pkt, wire);
    v::Packet decoded;
    saflip::hal::LidarDrop why{};
    ASSERT_TRUE(v::decode_packet(wire, model, decoded, why));
    v::ScanAssembler& a = assemblers[model_index];
    a.reset();
    ASSERT_FALSE(a.add(decoded, 5));
    ASSERT_TRUE(a.flush());
    const saflip::hal::LidarScan& s = a.completed();
    ASSERT_EQ(s.columns(), 2 * v::kBlocks);  // two firing sequences per block, in order

    // The packet-wide rate the sensor's stamps give, as velodyne_decoder computes it.
    const double stamped_rate =
        static_cast<double>(pkt.blocks[v::kBlocks - 1].azimuth_cdeg - pkt.blocks[0].azimuth_cdeg) /
        (static_cast<double>(v::kBlocks - 1) * v::kBlockDurationNs);
    std::vector<double> elevation(info.vertical_deg.begin(), info.vertical_deg.end());
    const std::vector<std::uint32_t> laser_of_ring = rank_order(elevation);
    for (std::uint32_t col = 0; col < s.columns(); ++col) {
      const std::size_t b = col / 2;
      const std::uint32_t seq = col % 2;
      for (std::uint32_t r = 0; r < v::kLasers; ++r) {
        const std::uint32_t laser = laser_of_ring[r];
        const std::size_t ch = seq * v::kLasers + laser;
        const std::size_t i = s.index(r, col);
        const std::uint16_t d = pkt.blocks[b].distance_2mm[ch];
        if (d == 0) {
          ASSERT_EQ(s.valid()[i], 0) << "ring " << r << " column " << col;
          continue;
        }
        ASSERT_EQ(s.valid()[i], 1) << "ring " << r << " column " << col;
        const double range = d * 0.002;
        ASSERT_NEAR(s.range_m()[i], range, 1e-4) << "ring " << r << " column " << col;
        const double firing_ns = static_cast<double>(seq) * v::kFiringSpacingNs + laser * v::kLaserSpacingNs;
        const double az_rad = (pkt.blocks[b].azimuth_cdeg + stamped_rate * firing_ns) / 100.0 * kPi / 180.0;
        const double w_rad = info.vertical_deg[laser] * kPi / 180.0;
        const Vector3d expected(range * std::cos(w_rad) * std::cos(az_rad), -range * std::cos(w_rad) * std::sin(az_rad),
                                range * std::sin(w_rad));
        // The azimuth is kept in whole 0.01 deg: half of that at the range, plus float rounding.
        const double tol = range * (0.5 / 100.0 * kPi / 180.0) + 1e-4;
        ASSERT_LT((s.xyz_m()[i].cast<double>() - expected).norm(), tol)
            << "ring " << r << " column " << col << " got " << s.xyz_m()[i].transpose() << " want "
            << expected.transpose();
      }
    }
  }
}

}  // namespace
