#include "saflip/pcap/pcap_reader.hpp"

#include <algorithm>

namespace saflip::drivers::pcap {
namespace {

constexpr std::size_t kGlobalHeader = 24;
constexpr std::size_t kRecordHeader = 16;
constexpr std::uint32_t kMaxRecord = 256 * 1024;
constexpr std::size_t kMaxDatagram = 65536;

std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}

std::uint32_t sum16(std::span<const std::uint8_t> d, std::uint32_t acc) {
  std::size_t i = 0;
  for (; i + 1 < d.size(); i += 2) {
    acc += be16(d.data() + i);
  }
  if (i < d.size()) {
    acc += static_cast<std::uint32_t>(d[i]) << 8;
  }
  return acc;
}

std::uint16_t fold(std::uint32_t acc) {
  while ((acc >> 16) != 0) {
    acc = (acc & 0xFFFFU) + (acc >> 16);
  }
  return static_cast<std::uint16_t>(~acc & 0xFFFFU);
}

}  // namespace

const char* to_string(PcapError e) {
  switch (e) {
    case PcapError::kNone:
      return "no error";
    case PcapError::kBadMagic:
      return "not a classic pcap file (bad magic number)";
    case PcapError::kTruncatedHeader:
      return "truncated pcap global header";
    case PcapError::kUnsupportedLinkType:
      return "unsupported link type (expected Ethernet, raw IPv4 or Linux cooked)";
    case PcapError::kTruncatedRecord:
      return "truncated pcap record";
    case PcapError::kRecordTooLarge:
      return "pcap record larger than 256 KiB";
  }
  return "unknown error";
}

std::uint16_t udp_checksum_residue(std::uint32_t src, std::uint32_t dst, std::span<const std::uint8_t> udp) {
  std::uint32_t acc =
      (src >> 16) + (src & 0xFFFFU) + (dst >> 16) + (dst & 0xFFFFU) + 17U + static_cast<std::uint32_t>(udp.size());
  return fold(sum16(udp, acc));
}

// --- reassembly ----------------------------------------------------------------------------

bool Ipv4Reassembler::init(std::size_t slots, std::int64_t timeout_ns) {
  if (slots == 0) {
    return false;
  }
  timeout_ns_ = timeout_ns;
  if (slots_.size() == slots) {
    for (Slot& s : slots_) {
      s.used = false;  // reopening a reader: keep the buffers
    }
    return true;
  }
  slots_.assign(slots, Slot{});
  for (Slot& s : slots_) {
    s.data.assign(kMaxDatagram, 0);
    s.have.assign(kMaxDatagram / 8, 0);
  }
  timeout_ns_ = timeout_ns;
  return true;
}

std::span<const std::uint8_t> Ipv4Reassembler::add(std::uint32_t src, std::uint32_t dst, std::uint16_t id,
                                                   std::uint8_t proto, std::uint32_t offset_bytes, bool more,
                                                   std::span<const std::uint8_t> data, std::int64_t t_ns,
                                                   PcapCounters& counters) {
  ++counters.fragments;
  const std::size_t end = offset_bytes + data.size();
  // Every fragment but the last carries a multiple of 8 bytes (RFC 791).
  if (slots_.empty() || end > kMaxDatagram - 1 || data.empty() || (more && data.size() % 8 != 0)) {
    ++counters.fragments_bad;
    return {};
  }
  Slot* slot = nullptr;
  Slot* free_slot = nullptr;
  Slot* oldest = &slots_[0];
  for (Slot& s : slots_) {
    if (s.used && s.src == src && s.dst == dst && s.id == id && s.proto == proto) {
      slot = &s;
      break;
    }
    if (!s.used && free_slot == nullptr) {
      free_slot = &s;
    }
    if (s.used && (!oldest->used || s.first_t_ns < oldest->first_t_ns)) {
      oldest = &s;
    }
  }
  if (slot != nullptr && t_ns - slot->first_t_ns > timeout_ns_) {
    ++counters.fragment_timeouts;
    slot->used = false;
    free_slot = slot;
    slot = nullptr;
  }
  if (slot == nullptr) {
    if (free_slot == nullptr) {
      ++counters.fragment_evictions;
      free_slot = oldest;
    }
    slot = free_slot;
    slot->used = true;
    slot->src = src;
    slot->dst = dst;
    slot->id = id;
    slot->proto = proto;
    slot->first_t_ns = t_ns;
    slot->total = 0;
    std::fill(slot->have.begin(), slot->have.end(), std::uint8_t{0});
  }
  if (!more) {
    if (slot->total != 0 && slot->total != end) {
      ++counters.fragments_bad;
      slot->used = false;
      return {};
    }
    slot->total = static_cast<std::uint32_t>(end);
  } else if (slot->total != 0 && end > slot->total) {
    ++counters.fragments_bad;
    slot->used = false;
    return {};
  }
  const std::size_t first_unit = offset_bytes / 8;
  const std::size_t last_unit = (end + 7) / 8;
  bool overlap = false;
  for (std::size_t u = first_unit; u < last_unit; ++u) {
    overlap = overlap || slot->have[u] != 0;
    slot->have[u] = 1;
  }
  if (overlap) {
    ++counters.fragment_overlaps;  // newer data wins, as in the BSD stacks
  }
  std::copy(data.begin(), data.end(), slot->data.begin() + static_cast<std::ptrdiff_t>(offset_bytes));
  if (slot->total == 0) {
    return {};
  }
  const std::size_t units = (slot->total + 7) / 8;
  for (std::size_t u = 0; u < units; ++u) {
    if (slot->have[u] == 0) {
      return {};
    }
  }
  slot->used = false;
  ++counters.reassembled;
  return {slot->data.data(), slot->total};
}

// --- pcap ------------------------------------------------------------------------------------

std::uint32_t PcapReader::rd32(const std::uint8_t* p) const {
  const std::uint32_t v = be32(p);
  return swapped_ ? v : __builtin_bswap32(v);  // file order: little-endian unless swapped_
}
std::uint16_t PcapReader::rd16(const std::uint8_t* p) const {
  const std::uint16_t v = be16(p);
  return swapped_ ? v : __builtin_bswap16(v);
}

bool PcapReader::open(std::span<const std::uint8_t> file) {
  file_ = file;
  pos_ = 0;
  counters_ = {};
  error_ = PcapError::kNone;
  if (file.size() < kGlobalHeader) {
    error_ = PcapError::kTruncatedHeader;
    return false;
  }
  const std::uint32_t magic_le = static_cast<std::uint32_t>(file[0]) | (static_cast<std::uint32_t>(file[1]) << 8) |
                                 (static_cast<std::uint32_t>(file[2]) << 16) |
                                 (static_cast<std::uint32_t>(file[3]) << 24);
  // swapped_ = the file is big-endian.
  if (magic_le == 0xA1B2C3D4U || magic_le == 0xA1B23C4DU) {
    swapped_ = false;
    nanosecond_ = magic_le == 0xA1B23C4DU;
  } else if (magic_le == 0xD4C3B2A1U || magic_le == 0x4D3CB2A1U) {
    swapped_ = true;
    nanosecond_ = magic_le == 0x4D3CB2A1U;
  } else {
    error_ = PcapError::kBadMagic;
    return false;
  }
  link_type_ = rd32(file.data() + 20) & 0x0FFFFFFFU;  // upper bits: FCS info
  if (link_type_ != 1 && link_type_ != 101 && link_type_ != 228 && link_type_ != 113) {
    error_ = PcapError::kUnsupportedLinkType;
    return false;
  }
  pos_ = kGlobalHeader;
  return reassembler_.init();
}

ReadResult PcapReader::next(Datagram& out) {
  if (error_ != PcapError::kNone) {
    return ReadResult::kError;
  }
  while (pos_ < file_.size()) {
    if (file_.size() - pos_ < kRecordHeader) {
      error_ = PcapError::kTruncatedRecord;
      error_offset_ = pos_;
      return ReadResult::kError;
    }
    const std::uint8_t* h = file_.data() + pos_;
    const std::uint32_t sec = rd32(h);
    const std::uint32_t frac = rd32(h + 4);
    const std::uint32_t incl = rd32(h + 8);
    const std::uint32_t orig = rd32(h + 12);
    if (incl > kMaxRecord) {
      error_ = PcapError::kRecordTooLarge;
      error_offset_ = pos_;
      return ReadResult::kError;
    }
    if (file_.size() - pos_ - kRecordHeader < incl) {
      error_ = PcapError::kTruncatedRecord;
      error_offset_ = pos_;
      return ReadResult::kError;
    }
    const std::span<const std::uint8_t> frame = file_.subspan(pos_ + kRecordHeader, incl);
    pos_ += kRecordHeader + incl;
    ++counters_.records;
    const std::int64_t t_ns =
        static_cast<std::int64_t>(sec) * 1'000'000'000LL + static_cast<std::int64_t>(frac) * (nanosecond_ ? 1 : 1000);
    if (parse_frame(frame, orig > incl, t_ns, out)) {
      ++counters_.datagrams;
      return ReadResult::kDatagram;
    }
  }
  return ReadResult::kEnd;
}

bool PcapReader::parse_frame(std::span<const std::uint8_t> frame, bool frame_truncated, std::int64_t t_ns,
                             Datagram& out) {
  std::size_t off = 0;
  if (link_type_ == 1) {
    if (frame.size() < 14) {
      ++counters_.not_ipv4;
      return false;
    }
    std::uint16_t type = be16(frame.data() + 12);
    off = 14;
    for (int tags = 0; (type == 0x8100 || type == 0x88A8) && tags < 2; ++tags) {
      if (frame.size() < off + 4) {
        ++counters_.not_ipv4;
        return false;
      }
      type = be16(frame.data() + off + 2);
      off += 4;
    }
    if (type != 0x0800) {
      ++counters_.not_ipv4;
      return false;
    }
  } else if (link_type_ == 113) {
    if (frame.size() < 16 || be16(frame.data() + 14) != 0x0800) {
      ++counters_.not_ipv4;
      return false;
    }
    off = 16;
  }
  const std::span<const std::uint8_t> ip = frame.subspan(off);
  if (ip.size() < 20 || (ip[0] >> 4) != 4) {
    ++counters_.not_ipv4;
    return false;
  }
  const std::size_t ihl = static_cast<std::size_t>(ip[0] & 0x0F) * 4;
  if (ihl < 20 || ip.size() < ihl || fold(sum16(ip.first(ihl), 0)) != 0) {
    ++counters_.bad_ip_header;
    return false;
  }
  const std::size_t total = be16(ip.data() + 2);
  if (total < ihl) {
    ++counters_.bad_ip_header;
    return false;
  }
  std::size_t avail = ip.size() - ihl;
  if (total <= ip.size()) {
    avail = total - ihl;  // drop Ethernet padding
  } else if (frame_truncated) {
    ++counters_.truncated_frames;
    return false;
  } else {
    ++counters_.ip_length_exceeds_frame;
  }
  const std::uint8_t proto = ip[9];
  const std::uint32_t src = be32(ip.data() + 12);
  const std::uint32_t dst = be32(ip.data() + 16);
  const std::uint16_t flags_frag = be16(ip.data() + 6);
  const bool more = (flags_frag & 0x2000U) != 0;
  const std::uint32_t frag_off = static_cast<std::uint32_t>(flags_frag & 0x1FFFU) * 8U;
  const std::span<const std::uint8_t> body = ip.subspan(ihl, avail);
  if (more || frag_off != 0) {
    if (total > ip.size()) {
      ++counters_.fragments_bad;  // a fragment's length must be exact: nothing to reassemble
      return false;
    }
    const std::span<const std::uint8_t> whole =
        reassembler_.add(src, dst, be16(ip.data() + 4), proto, frag_off, more, body, t_ns, counters_);
    if (whole.empty()) {
      return false;
    }
    if (proto != 17) {
      ++counters_.not_udp;
      return false;
    }
    return parse_udp(src, dst, whole, t_ns, true, out);
  }
  if (proto != 17) {
    ++counters_.not_udp;
    return false;
  }
  return parse_udp(src, dst, body, t_ns, false, out);
}

bool PcapReader::parse_udp(std::uint32_t src, std::uint32_t dst, std::span<const std::uint8_t> ip_payload,
                           std::int64_t t_ns, bool reassembled, Datagram& out) {
  if (ip_payload.size() < 8) {
    ++counters_.bad_udp_length;
    return false;
  }
  const std::size_t len = be16(ip_payload.data() + 4);
  if (len < 8 || len > ip_payload.size()) {
    ++counters_.bad_udp_length;
    return false;
  }
  const std::span<const std::uint8_t> udp = ip_payload.first(len);
  if (be16(udp.data() + 6) != 0 && udp_checksum_residue(src, dst, udp) != 0) {
    ++counters_.udp_checksum_errors;
    return false;
  }
  out.t_ns = t_ns;
  out.src_ip = src;
  out.dst_ip = dst;
  out.src_port = be16(udp.data());
  out.dst_port = be16(udp.data() + 2);
  out.payload = udp.subspan(8);
  out.reassembled = reassembled;
  return true;
}

}  // namespace saflip::drivers::pcap
