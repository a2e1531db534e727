#include "lidar_capture.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <set>

#include "saflip/ouster/ouster_metadata.hpp"
#include "saflip/ouster/ouster_scan.hpp"
#include "saflip/pcap/pcap_file.hpp"
#include "saflip/pcap/pcap_reader.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"
#include "saflip/velodyne/velodyne_position.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace saflip::tool::lidar {
namespace {

namespace pc = drivers::pcap;
namespace v = drivers::velodyne;
namespace o = drivers::ouster;

struct Packet {
  std::uint16_t port = 0;
  std::span<const std::uint8_t> payload;
  std::int64_t t_ns = 0;
};

// Walks a pcap or raw file; raw records all count as the data port.
class PacketStream {
 public:
  bool open(const std::vector<std::uint8_t>& bytes, const std::string& format, std::size_t raw_record,
            std::uint16_t raw_port, const std::string& path, std::string& error) {
    raw_ = format == "raw";
    raw_port_ = raw_port;
    path_ = path;
    if (raw_) {
      if (raw_record == 0 || bytes.size() % raw_record != 0 || bytes.empty()) {
        error = path + ": raw file of " + std::to_string(bytes.size()) + " bytes is not a whole number of " +
                std::to_string(raw_record) + "-byte packets (truncated, or not this model)";
        return false;
      }
      rawr_.open(bytes, raw_record);
      return true;
    }
    if (!pcap_.open(bytes)) {
      error = path + ": " + pc::to_string(pcap_.error());
      return false;
    }
    return true;
  }
  // 1 = packet, 0 = end, -1 = error (message set).
  int next(Packet& out, std::string& error) {
    if (raw_) {
      std::span<const std::uint8_t> p;
      const pc::ReadResult r = rawr_.next(p);
      if (r != pc::ReadResult::kDatagram) {
        return 0;
      }
      out = {raw_port_, p, static_cast<std::int64_t>(rawr_.offset())};
      return 1;
    }
    pc::Datagram d;
    const pc::ReadResult r = pcap_.next(d);
    if (r == pc::ReadResult::kError) {
      error = path_ + ": " + pc::to_string(pcap_.error()) + " at byte offset " + std::to_string(pcap_.error_offset());
      return -1;
    }
    if (r == pc::ReadResult::kEnd) {
      return 0;
    }
    out = {d.dst_port, d.payload, d.t_ns};
    return 1;
  }
  void reader_drops(std::map<std::string, std::uint64_t>& out) const {
    if (raw_) {
      return;
    }
    const pc::PcapCounters& c = pcap_.counters();
    out = {{"not_ipv4", c.not_ipv4},
           {"not_udp", c.not_udp},
           {"bad_ip_header", c.bad_ip_header},
           {"bad_udp_length", c.bad_udp_length},
           {"udp_checksum_errors", c.udp_checksum_errors},
           {"truncated_frames", c.truncated_frames},
           {"fragment_timeouts", c.fragment_timeouts},
           {"fragment_evictions", c.fragment_evictions},
           {"fragments_bad", c.fragments_bad}};
  }

 private:
  bool raw_ = false;
  std::uint16_t raw_port_ = 0;
  std::string path_;
  pc::PcapReader pcap_;
  pc::RawReader rawr_;
};

std::string resolve_format(const CaptureOptions& opts, std::string& error) {
  if (!opts.format.empty()) {
    if (opts.format != "pcap" && opts.format != "raw") {
      error = "--format: expected pcap or raw, got '" + opts.format + "'";
      return {};
    }
    return opts.format;
  }
  const auto dot = opts.input.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : opts.input.substr(dot + 1);
  if (ext == "pcap") {
    return "pcap";
  }
  if (ext == "bin" || ext == "raw") {
    return "raw";
  }
  error = opts.input + ": cannot tell the format from the extension; pass --format pcap|raw";
  return {};
}

std::string hex_byte(std::uint8_t b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", b);
  return buf;
}

std::string sizes_text(const std::map<std::size_t, std::uint64_t>& sizes) {
  std::string s;
  for (const auto& [size, n] : sizes) {
    s += (s.empty() ? "" : ", ") + std::to_string(n) + " x " + std::to_string(size) + " bytes";
  }
  return s;
}

std::string drops_text(const hal::LidarCounters& c) {
  std::string s;
  for (std::size_t i = 0; i < hal::kLidarDropCount; ++i) {
    if (c.drops[i] != 0) {
      s += (s.empty() ? "" : ", ") + std::to_string(c.drops[i]) + " " + hal::to_string(static_cast<hal::LidarDrop>(i));
    }
  }
  return s;
}

void take_scan(const hal::LidarScan& s, const ScanSink& sink, CaptureSummary& summary) {
  sink(summary.points_per_scan.size(), s);
  summary.points_per_scan.push_back(s.valid_count());
}

bool run_velodyne(const CaptureOptions& opts, v::Model model, const std::vector<std::uint8_t>& bytes,
                  const ScanSink& sink, CaptureSummary& summary, std::string& error) {
  PacketStream stream;
  if (!stream.open(bytes, summary.format, v::kPacketBytes, v::kDataPort, opts.input, error)) {
    return false;
  }
  v::ScanAssembler assembler;
  if (!assembler.init(v::ScanConfig{model})) {
    error = "internal: velodyne assembler init failed";
    return false;
  }
  hal::LidarCounters decode_drops;
  std::set<v::ReturnMode> modes;
  double rpm_sum = 0.0;
  std::uint64_t rpm_n = 0;
  Packet p;
  int r;
  while ((r = stream.next(p, error)) == 1) {
    ++summary.datagrams;
    if (p.port == v::kPositionPort) {
      v::PositionPacket pos;
      hal::LidarDrop why{};
      (v::decode_position_packet(p.payload, pos, why) ? summary.aux_packets : summary.aux_rejected)++;
      continue;
    }
    if (p.port != v::kDataPort) {
      ++summary.other_ports;
      continue;
    }
    ++summary.lidar_packets;
    ++summary.lidar_sizes[p.payload.size()];
    v::Packet pkt;
    hal::LidarDrop why{};
    if (!v::decode_packet(p.payload, model, pkt, why)) {
      decode_drops.count(why);
      continue;
    }
    if (summary.product_id.empty()) {
      summary.product_id = hex_byte(pkt.product_id);
    }
    modes.insert(pkt.mode);
    if (assembler.add(pkt, p.t_ns)) {
      take_scan(assembler.completed(), sink, summary);
    }
    rpm_sum += assembler.rpm();
    ++rpm_n;
  }
  if (r < 0) {
    return false;
  }
  if (assembler.flush()) {
    take_scan(assembler.completed(), sink, summary);
  }
  summary.counters = assembler.counters();
  for (std::size_t i = 0; i < hal::kLidarDropCount; ++i) {
    summary.counters.drops[i] += decode_drops.drops[i];
  }
  summary.rpm = rpm_n > 0 ? rpm_sum / static_cast<double>(rpm_n) : 0.0;
  summary.return_mode = modes.size() == 1 ? std::string(v::to_string(*modes.begin())) : (modes.empty() ? "" : "mixed");
  stream.reader_drops(summary.reader_drops);
  if (summary.lidar_packets == 0) {
    error = opts.input + ": no packets on UDP port " + std::to_string(v::kDataPort) + " (Velodyne data)";
    return false;
  }
  if (summary.counters.packets_decoded == 0) {
    error = opts.input + ": none of the " + std::to_string(summary.lidar_packets) + " packets on port " +
            std::to_string(v::kDataPort) + " fits model " + opts.model + " (" + drops_text(summary.counters) +
            "; expected " + std::to_string(v::kPacketBytes) + "-byte payloads with product id " +
            hex_byte(v::model_info(model).product_ids[0]) + " or " + hex_byte(v::model_info(model).product_ids[1]) +
            "; got " + sizes_text(summary.lidar_sizes) + ")";
    return false;
  }
  return true;
}

bool run_ouster(const CaptureOptions& opts, const std::vector<std::uint8_t>& bytes, const ScanSink& sink,
                CaptureSummary& summary, std::string& error) {
  if (opts.metadata.empty()) {
    error = "--metadata: required for --model ouster (the sensor's metadata JSON)";
    return false;
  }
  o::SensorInfo info;
  o::MetadataNotes notes;
  if (!o::load_sensor_info(opts.metadata, info, error, &notes)) {
    return false;
  }
  summary.profile_source = notes.profile_named ? "metadata" : "default (LEGACY)";
  if (!notes.profile_named && summary.format == "pcap") {
    // The metadata of older firmware names no profile: the packet size does.
    PacketStream peek;
    if (!peek.open(bytes, summary.format, 0, 0, opts.input, error)) {
      return false;
    }
    Packet p;
    std::string ignored;
    while (peek.next(p, ignored) == 1) {
      if (p.port == info.udp_port_lidar) {
        for (o::Profile prof : {o::Profile::kLegacy, o::Profile::kRng19Rfl8Sig16Nir16}) {
          if (p.payload.size() ==
              o::packet_format(prof, info.pixels_per_column, info.columns_per_packet).packet_bytes) {
            info.profile = prof;
            summary.profile_source = "packet size";
          }
        }
        break;
      }
    }
  }
  summary.profile = o::to_string(info.profile);
  o::ScanAssembler assembler;
  const char* what = nullptr;
  if (!assembler.init(info, what)) {
    error = opts.metadata + ": " + what;
    return false;
  }
  PacketStream stream;
  if (!stream.open(bytes, summary.format, assembler.format().packet_bytes, info.udp_port_lidar, opts.input, error)) {
    return false;
  }
  double rpm_sum = 0.0;
  std::uint64_t rpm_n = 0;
  auto take = [&](const hal::LidarScan& s) {
    if (s.meta.complete && s.columns() > 1) {
      // Time from the first to the last column spans W - 1 column periods.
      const double span_ns = s.t_offset_ns()[s.index(0, s.columns() - 1)];
      if (span_ns > 0) {
        rpm_sum += 60e9 / (span_ns * s.columns() / (s.columns() - 1));
        ++rpm_n;
      }
    }
    take_scan(s, sink, summary);
  };
  Packet p;
  int r;
  while ((r = stream.next(p, error)) == 1) {
    ++summary.datagrams;
    if (p.port == info.udp_port_imu) {
      o::ImuPacket imu;
      hal::LidarDrop why{};
      (o::decode_imu_packet(p.payload, imu, why) ? summary.aux_packets : summary.aux_rejected)++;
      continue;
    }
    if (p.port != info.udp_port_lidar) {
      ++summary.other_ports;
      continue;
    }
    ++summary.lidar_packets;
    ++summary.lidar_sizes[p.payload.size()];
    if (assembler.add(p.payload, p.t_ns)) {
      take(assembler.completed());
    }
  }
  if (r < 0) {
    return false;
  }
  if (assembler.flush()) {
    take(assembler.completed());
  }
  summary.counters = assembler.counters();
  summary.rpm = rpm_n > 0 ? rpm_sum / static_cast<double>(rpm_n) : 60.0 * info.frequency_hz;
  summary.return_mode = "single";
  stream.reader_drops(summary.reader_drops);
  if (summary.lidar_packets == 0) {
    error = opts.input + ": no packets on UDP port " + std::to_string(info.udp_port_lidar) + " (Ouster lidar data)";
    return false;
  }
  if (summary.counters.packets_decoded == 0) {
    error = opts.metadata + ": metadata does not match the packets: it describes " + summary.profile + " with " +
            std::to_string(info.pixels_per_column) + " channels (" + std::to_string(assembler.format().packet_bytes) +
            "-byte packets) but " + opts.input + " has " + sizes_text(summary.lidar_sizes) + " on port " +
            std::to_string(info.udp_port_lidar) + " (" + drops_text(summary.counters) + ")";
    return false;
  }
  return true;
}

}  // namespace

bool run_capture(const CaptureOptions& opts, const ScanSink& sink, CaptureSummary& summary, std::string& error) {
  summary = CaptureSummary{};
  summary.model = opts.model;
  v::Model vmodel{};
  const bool velodyne = v::parse_model(opts.model, vmodel);
  if (!velodyne && opts.model != "ouster") {
    error = "--model: expected vlp16, vlp16-hires, puck-lite or ouster, got '" + opts.model + "'";
    return false;
  }
  if (velodyne && !opts.metadata.empty()) {
    error = "--metadata: only for --model ouster";
    return false;
  }
  summary.format = resolve_format(opts, error);
  if (summary.format.empty()) {
    return false;
  }
  std::vector<std::uint8_t> bytes;
  if (!pc::load_file(opts.input, bytes, error)) {
    return false;
  }
  return velodyne ? run_velodyne(opts, vmodel, bytes, sink, summary, error)
                  : run_ouster(opts, bytes, sink, summary, error);
}

}  // namespace saflip::tool::lidar
