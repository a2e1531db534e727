#pragma once
// Capture readers for LiDAR recordings: classic pcap (Ethernet / IPv4 / UDP, with IPv4 fragment
// reassembly, since Ouster datagrams exceed the MTU) and raw files of concatenated fixed-size
// payloads. Pure parsing over bytes in memory: the file loader is in pcap_file.hpp.
//
// Nothing in a capture is trusted: every length is checked against the bytes really present, and
// anything that does not parse is counted and skipped (a record that runs past the end of the
// file stops the reader with PcapError::kTruncatedRecord and its byte offset).
//
// Real-device quirks handled (seen in ../shared/data/lidar): VLP-16 position packets carry an IPv4
// total length of 1234 for a 540-byte datagram, so the UDP length decides the payload when the IP
// length claims more than the frame holds (counted ip_length_exceeds_frame); a fragment series can
// reuse an IP id after a stale first fragment (duplicate_id.pcap), so a reassembly older than
// the timeout (default 30 s, Linux's ipfrag_time) is discarded when a fragment of the same id
// arrives.

#include <cstdint>
#include <span>
#include <vector>

namespace saflip::drivers::pcap {

struct Datagram {
  std::int64_t t_ns = 0;                 // capture timestamp, ns since the epoch
  std::uint32_t src_ip = 0, dst_ip = 0;  // host order, a.b.c.d = a << 24 | ...
  std::uint16_t src_port = 0, dst_port = 0;
  std::span<const std::uint8_t> payload;  // valid until the next call of next()
  bool reassembled = false;               // came from IPv4 fragments
};

enum class ReadResult : std::uint8_t { kDatagram, kEnd, kError };

enum class PcapError : std::uint8_t {
  kNone,
  kBadMagic,             // not a classic pcap file (pcapng is not supported)
  kTruncatedHeader,      // shorter than the 24-byte global header
  kUnsupportedLinkType,  // not Ethernet (1), raw IPv4 (101, 228) or Linux cooked (113)
  kTruncatedRecord,      // a record header or its data runs past the end of the file
  kRecordTooLarge,       // a record longer than 256 KiB (no LiDAR frame is)
};

const char* to_string(PcapError e);

struct PcapCounters {
  std::uint64_t records = 0;
  std::uint64_t datagrams = 0;  // UDP datagrams returned
  std::uint64_t not_ipv4 = 0;   // ARP, IPv6, ...
  std::uint64_t not_udp = 0;
  std::uint64_t bad_ip_header = 0;            // version, header length, header checksum
  std::uint64_t bad_udp_length = 0;           // UDP length below 8 or beyond the bytes present
  std::uint64_t udp_checksum_errors = 0;      // non-zero checksum that does not verify
  std::uint64_t truncated_frames = 0;         // captured length shorter than the datagram (snaplen)
  std::uint64_t ip_length_exceeds_frame = 0;  // accepted: UDP length fitted the frame
  std::uint64_t fragments = 0;
  std::uint64_t fragment_timeouts = 0;   // stale reassemblies discarded
  std::uint64_t fragment_overlaps = 0;   // a fragment rewrote bytes already received
  std::uint64_t fragment_evictions = 0;  // all reassembly slots busy: oldest dropped
  std::uint64_t fragments_bad = 0;       // beyond 64 KiB, or inconsistent length
  std::uint64_t reassembled = 0;
};

/// IPv4 reassembly over a fixed number of slots (each 64 KiB), allocated by init().
class Ipv4Reassembler {
 public:
  /// Allocates `slots` buffers. Start-up only. Returns false for zero slots.
  bool init(std::size_t slots = 8, std::int64_t timeout_ns = 30'000'000'000LL);
  /// Adds one fragment's IP payload. `offset_bytes` from the fragment-offset field, `more` the MF
  /// flag. Returns a span over the complete IP payload (valid until the next add) once every byte
  /// is present, else an empty span. No allocation; O(fragment bytes / 8).
  std::span<const std::uint8_t> add(std::uint32_t src, std::uint32_t dst, std::uint16_t id, std::uint8_t proto,
                                    std::uint32_t offset_bytes, bool more, std::span<const std::uint8_t> data,
                                    std::int64_t t_ns, PcapCounters& counters);

 private:
  struct Slot {
    bool used = false;
    std::uint32_t src = 0, dst = 0;
    std::uint16_t id = 0;
    std::uint8_t proto = 0;
    std::int64_t first_t_ns = 0;
    std::uint32_t total = 0;         // 0 until the last fragment arrived
    std::vector<std::uint8_t> data;  // 65536 bytes
    std::vector<std::uint8_t> have;  // one flag per 8-byte unit
  };
  std::vector<Slot> slots_;
  std::int64_t timeout_ns_ = 0;
};

class PcapReader {
 public:
  /// Parses the global header of `file` (which must outlive the reader). Allocates the
  /// reassembly slots: call before the real-time phase. Returns false with error() set.
  bool open(std::span<const std::uint8_t> file);
  /// Next UDP datagram, skipping (and counting) everything else. kError: see error().
  /// No allocation after open(). O(record).
  ReadResult next(Datagram& out);

  [[nodiscard]] PcapError error() const { return error_; }
  [[nodiscard]] std::size_t error_offset() const { return error_offset_; }
  [[nodiscard]] const PcapCounters& counters() const { return counters_; }
  [[nodiscard]] std::uint32_t link_type() const { return link_type_; }

 private:
  bool parse_frame(std::span<const std::uint8_t> frame, bool frame_truncated, std::int64_t t_ns, Datagram& out);
  bool parse_udp(std::uint32_t src, std::uint32_t dst, std::span<const std::uint8_t> ip_payload, std::int64_t t_ns,
                 bool reassembled, Datagram& out);
  std::uint32_t rd32(const std::uint8_t* p) const;
  std::uint16_t rd16(const std::uint8_t* p) const;

  std::span<const std::uint8_t> file_;
  std::size_t pos_ = 0;
  bool swapped_ = false;
  bool nanosecond_ = false;
  std::uint32_t link_type_ = 0;
  PcapError error_ = PcapError::kNone;
  std::size_t error_offset_ = 0;
  PcapCounters counters_{};
  Ipv4Reassembler reassembler_;
};

/// Reader for files of concatenated fixed-size payloads (einride's recording.bin: 1206 bytes each).
class RawReader {
 public:
  void open(std::span<const std::uint8_t> file, std::size_t record_bytes) {
    file_ = file;
    record_bytes_ = record_bytes;
    pos_ = 0;
  }
  /// Next payload. kError when fewer than record_bytes remain (a truncated file) or record_bytes is
  /// zero; the remainder is then trailing_bytes(). No allocation, O(1).
  ReadResult next(std::span<const std::uint8_t>& out) {
    if (record_bytes_ == 0) {
      return ReadResult::kError;
    }
    if (pos_ == file_.size()) {
      return ReadResult::kEnd;
    }
    if (file_.size() - pos_ < record_bytes_) {
      return ReadResult::kError;
    }
    out = file_.subspan(pos_, record_bytes_);
    pos_ += record_bytes_;
    return ReadResult::kDatagram;
  }
  [[nodiscard]] std::size_t trailing_bytes() const { return file_.size() - pos_; }
  [[nodiscard]] std::size_t offset() const { return pos_; }

 private:
  std::span<const std::uint8_t> file_;
  std::size_t record_bytes_ = 0;
  std::size_t pos_ = 0;
};

/// Internet checksum of the UDP pseudo-header + datagram (RFC 768); 0 means it verifies.
std::uint16_t udp_checksum_residue(std::uint32_t src, std::uint32_t dst, std::span<const std::uint8_t> udp);

}  // namespace saflip::drivers::pcap
