#include <algorithm>
#include <cstring>

#include "saflip/mavlink/crc.hpp"
#include "saflip/mavlink/frame.hpp"
#include "saflip/mavlink/sha256.hpp"

namespace saflip::drivers::mavlink {
namespace {

constexpr std::size_t kHeaderBytesV1 = 6;  // magic, len, seq, sysid, compid, msgid

bool is_magic(std::uint8_t b) {
  return b == kMagicV2 || b == kMagicV1;
}

}  // namespace

const char* drop_reason_name(DropReason r) {
  switch (r) {
    case DropReason::kBadCrc:
      return "bad_crc";
    case DropReason::kUnknownMessage:
      return "unknown_message";
    case DropReason::kUnknownIncompat:
      return "unknown_incompat_flags";
    case DropReason::kSignedNoKey:
      return "signed_no_key";
    case DropReason::kBadSignature:
      return "bad_signature";
    case DropReason::kReplayedSignature:
      return "replayed_signature";
    case DropReason::kMavlink1:
      return "mavlink1";
    case DropReason::kTruncated:
      return "truncated";
    case DropReason::kCount:
      break;
  }
  return "unknown";
}

std::uint64_t ParserCounters::dropped_total() const {
  std::uint64_t n = 0;
  for (const std::uint64_t d : dropped) {
    n += d;
  }
  return n;
}

void Parser::set_signing_key(const SigningKey& key) {
  key_ = key;
  has_key_ = true;
}

std::size_t Parser::needed() const {
  if (buf_[0] == kMagicV1) {
    return have_ < kHeaderBytesV1 ? kHeaderBytesV1 : kHeaderBytesV1 + buf_[1] + kChecksumBytes;
  }
  if (have_ < kHeaderBytes) {
    return kHeaderBytes;
  }
  return kHeaderBytes + buf_[1] + kChecksumBytes + ((buf_[2] & kIncompatSigned) != 0 ? kSignatureBytes : 0);
}

ParseEvent Parser::parse(std::span<const std::uint8_t>& input, Frame& out) {
  for (;;) {
    if (have_ == 0) {
      const auto it = std::find_if(input.begin(), input.end(), is_magic);
      const auto skipped = static_cast<std::size_t>(it - input.begin());
      counters_.garbage_bytes += skipped;
      counters_.bytes += skipped;
      input = input.subspan(skipped);
      if (input.empty()) {
        return ParseEvent::kNeedMore;
      }
      buf_[0] = input[0];
      have_ = 1;
      ++counters_.bytes;
      input = input.subspan(1);
    }
    const std::size_t need = needed();
    if (have_ < need) {
      if (input.empty()) {
        return ParseEvent::kNeedMore;
      }
      const std::size_t n = std::min(need - have_, input.size());
      std::memcpy(buf_.data() + have_, input.data(), n);
      have_ += n;
      counters_.bytes += n;
      input = input.subspan(n);
      continue;
    }
    return finish(out);
  }
}

bool Parser::end_of_datagram() {
  if (have_ == 0) {
    return false;
  }
  last_drop_ = DropInfo{DropReason::kTruncated, buf_[0], have_ > 1 ? buf_[1] : std::uint8_t{0}};
  ++counters_.dropped[static_cast<std::size_t>(DropReason::kTruncated)];
  have_ = 0;
  return true;
}

// Drops the first `k` buffered bytes, then everything up to the next magic byte (counted as
// garbage); what follows stays buffered for the next parse() call.
void Parser::discard(std::size_t k) {
  std::size_t from = std::min(k, have_);
  while (from < have_ && !is_magic(buf_[from])) {
    ++from;
    ++counters_.garbage_bytes;
  }
  if (from < have_) {
    std::memmove(buf_.data(), buf_.data() + from, have_ - from);
  }
  have_ -= from;
}

ParseEvent Parser::drop(DropReason why, std::size_t discard_bytes) {
  last_drop_ = DropInfo{why, buf_[0], buf_[1]};
  if (buf_[0] == kMagicV2) {
    last_drop_.incompat_flags = buf_[2];
    last_drop_.seq = buf_[4];
    last_drop_.sysid = buf_[5];
    last_drop_.compid = buf_[6];
    last_drop_.msgid = static_cast<std::uint32_t>(buf_[7]) | (static_cast<std::uint32_t>(buf_[8]) << 8U) |
                       (static_cast<std::uint32_t>(buf_[9]) << 16U);
  } else {
    last_drop_.seq = buf_[2];
    last_drop_.sysid = buf_[3];
    last_drop_.compid = buf_[4];
    last_drop_.msgid = buf_[5];
  }
  ++counters_.dropped[static_cast<std::size_t>(why)];
  discard(discard_bytes);
  return ParseEvent::kDrop;
}

ParseEvent Parser::finish(Frame& out) {
  const std::size_t total = needed();
  const std::uint8_t len = buf_[1];
  if (buf_[0] == kMagicV1) {
    // A MAVLink 1 frame of a known message with a bad checksum is line noise that happened to
    // hold 0xFE: resynchronise inside it rather than swallow what follows.
    const MessageInfo* info = message_info(buf_[5]);
    if (info != nullptr) {
      std::uint16_t crc = crc_accumulate(kCrcInit, std::span<const std::uint8_t>(buf_.data() + 1, 5U + len));
      crc = crc_accumulate(crc, info->crc_extra);
      const auto got = static_cast<std::uint16_t>(buf_[6U + len] | (buf_[7U + len] << 8U));
      if (crc != got) {
        return drop(DropReason::kBadCrc, 1);
      }
    }
    return drop(DropReason::kMavlink1, total);
  }
  const std::uint32_t msgid = static_cast<std::uint32_t>(buf_[7]) | (static_cast<std::uint32_t>(buf_[8]) << 8U) |
                              (static_cast<std::uint32_t>(buf_[9]) << 16U);
  const MessageInfo* info = message_info(msgid);
  if (info == nullptr) {
    return drop(DropReason::kUnknownMessage, total);
  }
  std::uint16_t crc = crc_accumulate(kCrcInit, std::span<const std::uint8_t>(buf_.data() + 1, kHeaderBytes - 1 + len));
  crc = crc_accumulate(crc, info->crc_extra);
  const auto got = static_cast<std::uint16_t>(buf_[kHeaderBytes + len] | (buf_[kHeaderBytes + len + 1] << 8U));
  if (crc != got) {
    return drop(DropReason::kBadCrc, 1);
  }
  const std::uint8_t incompat = buf_[2];
  if ((incompat & ~kIncompatSigned) != 0) {
    return drop(DropReason::kUnknownIncompat, total);
  }
  const bool is_signed = (incompat & kIncompatSigned) != 0;
  std::uint8_t link_id = 0;
  std::uint64_t timestamp = 0;
  if (is_signed) {
    if (!has_key_) {
      return drop(DropReason::kSignedNoKey, total);
    }
    const std::uint8_t* s = buf_.data() + kHeaderBytes + len + kChecksumBytes;
    link_id = s[0];
    for (unsigned k = 0; k < 6; ++k) {
      timestamp |= static_cast<std::uint64_t>(s[1 + k]) << (8U * k);
    }
    if (!signature_matches(kHeaderBytes + len + kChecksumBytes)) {
      return drop(DropReason::kBadSignature, total);
    }
    if (!timestamp_is_new(link_id, buf_[5], buf_[6], timestamp)) {
      return drop(DropReason::kReplayedSignature, total);
    }
  }
  out.len = len;
  out.incompat_flags = incompat;
  out.compat_flags = buf_[3];
  out.seq = buf_[4];
  out.sysid = buf_[5];
  out.compid = buf_[6];
  out.msgid = msgid;
  // Zero-fill: a sender strips trailing zeros, so the bytes it left out are zeros.
  std::memcpy(out.payload.data(), buf_.data() + kHeaderBytes, len);
  std::memset(out.payload.data() + len, 0, out.payload.size() - len);
  out.is_signed = is_signed;
  out.link_id = link_id;
  out.signature_timestamp = timestamp;
  out.info = info;
  track_sequence(out.sysid, out.compid, out.seq);
  ++counters_.frames;
  discard(total);
  return ParseEvent::kFrame;
}

bool Parser::signature_matches(std::size_t signed_bytes) {
  Sha256 sha;
  sha.update(key_);
  sha.update(std::span<const std::uint8_t>(buf_.data(), signed_bytes + 7));  // + link id + timestamp
  const Sha256::Digest d = sha.finish();
  return std::equal(d.begin(), d.begin() + 6, buf_.begin() + static_cast<std::ptrdiff_t>(signed_bytes + 7));
}

bool Parser::timestamp_is_new(std::uint8_t link_id, std::uint8_t sysid, std::uint8_t compid, std::uint64_t ts) {
  for (std::size_t i = 0; i < link_count_; ++i) {
    SigningLink& l = links_[i];
    if (l.link_id == link_id && l.sysid == sysid && l.compid == compid) {
      if (ts <= l.last_timestamp) {
        return false;
      }
      l.last_timestamp = ts;
      return true;
    }
  }
  if (link_count_ < links_.size()) {
    links_[link_count_++] = SigningLink{link_id, sysid, compid, ts};
  }
  return true;
}

void Parser::track_sequence(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq) {
  for (std::size_t i = 0; i < peer_count_; ++i) {
    PeerSequence& p = peers_[i];
    if (p.sysid == sysid && p.compid == compid) {
      const auto gap = static_cast<std::uint8_t>(seq - p.last_seq - 1U);
      p.lost += gap;
      counters_.seq_lost += gap;
      p.last_seq = seq;
      ++p.frames;
      return;
    }
  }
  if (peer_count_ == peers_.size()) {
    ++counters_.peers_overflow;
    return;
  }
  peers_[peer_count_++] = PeerSequence{sysid, compid, seq, 1, 0};
}

}  // namespace saflip::drivers::mavlink
