// `saflip lidar decode|stats`: a capture through the firmware's decoders, as points or as JSON.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "lidar_capture.hpp"

namespace saflip::tool {
namespace {

using nlohmann::json;

struct Row {
  std::uint32_t scan, ring, column;
  float x, y, z, range_m;
  std::uint16_t intensity;
  std::uint32_t t_offset_ns;
};

void add_capture_options(CLI::App& cmd, lidar::CaptureOptions& opts) {
  cmd.add_option("--model", opts.model, "vlp16 | vlp16-hires | puck-lite | ouster")->required();
  cmd.add_option("--input", opts.input, "capture: classic pcap, or raw concatenated payloads")->required();
  cmd.add_option("--metadata", opts.metadata, "Ouster metadata JSON (required for --model ouster)");
  cmd.add_option("--format", opts.format, "pcap | raw (default: from the extension, .pcap or .bin/.raw)");
}

int fail(const std::string& message) {
  std::fprintf(stderr, "saflip lidar: %s\n", message.c_str());
  return kExitBadInput;
}

int run_decode(const lidar::CaptureOptions& opts, std::optional<std::size_t> scan_k, const std::string& output) {
  const auto dot = output.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : output.substr(dot + 1);
  if (ext != "csv" && ext != "ply") {
    return fail("--output '" + output + "': expected a .csv or .ply file name");
  }
  std::vector<Row> rows;
  lidar::CaptureSummary summary;
  std::string error;
  const auto sink = [&](std::size_t index, const hal::LidarScan& s) {
    if (scan_k && *scan_k != index) {
      return;
    }
    for (std::uint32_t c = 0; c < s.columns(); ++c) {
      for (std::uint32_t r = 0; r < s.rings(); ++r) {
        const std::size_t i = s.index(r, c);
        if (s.valid()[i] == 0) {
          continue;
        }
        const auto& p = s.xyz_m()[i];
        rows.push_back({static_cast<std::uint32_t>(index), r, c, p.x(), p.y(), p.z(), s.range_m()[i], s.intensity()[i],
                        s.t_offset_ns()[i]});
      }
    }
  };
  if (!lidar::run_capture(opts, sink, summary, error)) {
    return fail(error);
  }
  if (scan_k && *scan_k >= summary.points_per_scan.size()) {
    return fail("--scan " + std::to_string(*scan_k) + ": " + opts.input + " has only " +
                std::to_string(summary.points_per_scan.size()) + " scan(s), numbered from 0");
  }
  std::FILE* f = std::fopen(output.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "saflip lidar: --output '%s': cannot write\n", output.c_str());
    return 1;
  }
  if (ext == "csv") {
    std::fprintf(f, "scan,ring,column,x,y,z,range_m,intensity,t_offset_ns\n");
    for (const Row& r : rows) {
      std::fprintf(f, "%u,%u,%u,%.4f,%.4f,%.4f,%.4f,%u,%u\n", r.scan, r.ring, r.column, static_cast<double>(r.x),
                   static_cast<double>(r.y), static_cast<double>(r.z), static_cast<double>(r.range_m), r.intensity,
                   r.t_offset_ns);
    }
  } else {
    std::fprintf(f,
                 "ply\nformat ascii 1.0\ncomment saflip lidar decode: %s, sensor frame, metres\nelement vertex %zu\n"
                 "property float x\nproperty float y\nproperty float z\nproperty float range_m\n"
                 "property ushort intensity\nproperty uint t_offset_ns\nproperty ushort ring\n"
                 "property uint column\nproperty uint scan\nend_header\n",
                 opts.model.c_str(), rows.size());
    for (const Row& r : rows) {
      std::fprintf(f, "%.4f %.4f %.4f %.4f %u %u %u %u %u\n", static_cast<double>(r.x), static_cast<double>(r.y),
                   static_cast<double>(r.z), static_cast<double>(r.range_m), r.intensity, r.t_offset_ns, r.ring,
                   r.column, r.scan);
    }
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok) {
    std::fprintf(stderr, "saflip lidar: --output '%s': write failed\n", output.c_str());
    return 1;
  }
  std::fprintf(stderr, "saflip lidar: %zu points from %zu scan(s) written to %s\n", rows.size(),
               scan_k ? std::size_t{1} : summary.points_per_scan.size(), output.c_str());
  return 0;
}

int run_stats(const lidar::CaptureOptions& opts) {
  lidar::CaptureSummary s;
  std::string error;
  if (!lidar::run_capture(
          opts, [](std::size_t, const hal::LidarScan&) {}, s, error)) {
    return fail(error);
  }
  json drops = json::object();
  for (std::size_t i = 0; i < hal::kLidarDropCount; ++i) {
    drops[hal::to_string(static_cast<hal::LidarDrop>(i))] = s.counters.drops[i];
  }
  drops["lost_packets"] = s.counters.lost_packets;
  drops["lost_columns"] = s.counters.lost_columns;
  drops["capture"] = s.reader_drops;
  json pts = json::array();
  for (std::size_t n : s.points_per_scan) {
    pts.push_back(n);
  }
  json sizes = json::object();
  for (const auto& [size, n] : s.lidar_sizes) {
    sizes[std::to_string(size)] = n;
  }
  json out = {{"input", opts.input},
              {"format", s.format},
              {"model", s.model},
              {"packets",
               {{"datagrams", s.datagrams},
                {"lidar", s.lidar_packets},
                {"decoded", s.counters.packets_decoded},
                {s.model == "ouster" ? "imu" : "position", s.aux_packets},
                {"aux_rejected", s.aux_rejected},
                {"other_ports", s.other_ports},
                {"lidar_sizes", sizes}}},
              {"scans",
               {{"total", s.points_per_scan.size()},
                {"complete", s.counters.scans_complete},
                {"partial", s.counters.scans_partial}}},
              {"points_per_scan", pts},
              {"drops", drops},
              {"rpm", s.rpm},
              {"return_mode", s.return_mode}};
  if (!s.product_id.empty()) {
    out["product_id"] = s.product_id;
  }
  if (!s.profile.empty()) {
    out["profile"] = s.profile;
    out["profile_source"] = s.profile_source;
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

void add_lidar_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("lidar", "Decode LiDAR captures (Velodyne VLP-16 family, Ouster)");
  cmd->require_subcommand(1);

  auto* decode = cmd->add_subcommand("decode", "Write the points of one scan (or all) in the sensor frame");
  auto opts = std::make_shared<lidar::CaptureOptions>();
  auto output = std::make_shared<std::string>();
  auto scan_k = std::make_shared<long long>(-1);
  add_capture_options(*decode, *opts);
  decode->add_option("--scan", *scan_k, "index of the scan to write (0 = first emitted, partial ones count)");
  decode->add_option("--output", *output, "FILE.csv or FILE.ply")->required();
  decode->callback([opts, output, scan_k, &exit_code] {
    if (*scan_k < -1) {
      exit_code = fail("--scan " + std::to_string(*scan_k) + ": expected a scan index >= 0");
      return;
    }
    std::optional<std::size_t> k;
    if (*scan_k >= 0) {
      k = static_cast<std::size_t>(*scan_k);
    }
    exit_code = run_decode(*opts, k, *output);
  });

  auto* stats = cmd->add_subcommand("stats", "Print JSON: packets, scans, points per scan, drops, rpm, mode");
  auto sopts = std::make_shared<lidar::CaptureOptions>();
  add_capture_options(*stats, *sopts);
  stats->callback([sopts, &exit_code] { exit_code = run_stats(*sopts); });
}

}  // namespace saflip::tool
