#pragma once
// Runs a LiDAR capture (pcap or raw) through the firmware's own decoders and scan assembly, for
// `saflip lidar decode|stats`. Host-only: allocates freely, reports problems as messages that name
// the file or flag. Velodyne data on UDP 2368 and position packets on 8308; Ouster lidar and IMU
// ports from the metadata (default 7502 / 7503).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "saflip/hal/lidar.hpp"

namespace saflip::tool::lidar {

struct CaptureOptions {
  std::string model;  // vlp16, vlp16-hires, puck-lite, ouster
  std::string input;
  std::string metadata;  // Ouster only
  std::string format;    // pcap, raw, or empty = from the extension
};

struct CaptureSummary {
  std::string model;
  std::string format;
  std::uint64_t datagrams = 0;      // UDP datagrams (pcap) or records (raw)
  std::uint64_t lidar_packets = 0;  // on the data port
  std::uint64_t aux_packets = 0;    // Velodyne position / Ouster IMU packets decoded
  std::uint64_t aux_rejected = 0;
  std::uint64_t other_ports = 0;
  std::map<std::size_t, std::uint64_t> lidar_sizes;  // payload size -> count, for messages
  std::vector<std::size_t> points_per_scan;          // valid points of each emitted scan
  std::uint64_t scans_complete = 0, scans_partial = 0;
  hal::LidarCounters counters;
  std::map<std::string, std::uint64_t> reader_drops;  // pcap-level counters by name
  double rpm = 0.0;
  std::string return_mode;
  std::string product_id;      // Velodyne byte 1205 of the first decoded packet
  std::string profile;         // Ouster
  std::string profile_source;  // "metadata" or "packet size"
};

/// Called for every emitted scan, with its index (0 = first emitted, partial ones included).
using ScanSink = std::function<void(std::size_t index, const hal::LidarScan& scan)>;

/// Reads the capture and feeds every scan to `sink`. Returns false with `error` naming the file,
/// flag or key when the input is bad: unreadable file, unknown model/format, missing or bad
/// metadata, truncated pcap or raw file, no packet on the data port, or no packet that fits the
/// model (the message counts what did not fit and why).
bool run_capture(const CaptureOptions& opts, const ScanSink& sink, CaptureSummary& summary, std::string& error);

}  // namespace saflip::tool::lidar
