#pragma once
// MAVLink 2 framing (mavlink devguide, guide/serialization and guide/message_signing):
//   0xFD, len, incompat_flags, compat_flags, seq, sysid, compid, msgid (3 bytes LE), payload,
//   checksum (2 bytes LE), [signature 13 bytes when incompat bit 0x01: link id, 48-bit timestamp
//   in 10 us units since 2015-01-01, the first 48 bits of SHA-256(key, frame, link id, timestamp)].
//
// FrameWriter turns a message into a frame (sequence numbers, trailing-zero truncation, optional
// signing). Parser reads frames out of a byte stream: one call per UDP datagram (which may hold
// several frames) or per serial read (frames split anywhere); it checks everything, counts every
// drop by reason, and tracks sequence gaps per (sysid, compid) peer.
//
// Memory: everything lives inside the objects; no function here allocates or throws.
// Thread context: one thread per object.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "saflip/mavlink/messages.hpp"

namespace saflip::drivers::mavlink {

inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::uint8_t kIncompatSigned = 0x01;
inline constexpr std::size_t kHeaderBytes = 10;  // magic included
inline constexpr std::size_t kChecksumBytes = 2;
inline constexpr std::size_t kSignatureBytes = 13;
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + kChecksumBytes + kSignatureBytes;
using FrameBuffer = std::array<std::uint8_t, kMaxFrameBytes>;

/// A 32-byte signing secret shared with the autopilot (MAVLink SETUP_SIGNING).
using SigningKey = std::array<std::uint8_t, 32>;

/// A received frame that passed every check. payload is zero-filled past `len` (to 255), so
/// decode_payload() reads the message's full layout.
struct Frame {
  std::uint8_t len = 0;  // payload bytes on the wire
  std::uint8_t incompat_flags = 0;
  std::uint8_t compat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  PayloadBuffer payload{};
  bool is_signed = false;  // and the signature was verified
  std::uint8_t link_id = 0;
  std::uint64_t signature_timestamp = 0;  // 10 us units since 2015-01-01 00:00 UTC
  const MessageInfo* info = nullptr;      // the codec's entry for msgid (never null here)
};

/// Decodes `f` as message M when f.msgid is M's; false otherwise. No allocation, O(payload).
template <typename M>
[[nodiscard]] bool decode(const Frame& f, M& out) {
  if (f.msgid != M::kId) {
    return false;
  }
  decode_payload(f.payload, out);
  return true;
}

/// Builds frames from one (sysid, compid): sequence numbers count up per frame written.
class FrameWriter {
 public:
  FrameWriter() = default;
  FrameWriter(std::uint8_t sysid, std::uint8_t compid) : sysid_(sysid), compid_(compid) {}

  /// Signs every following frame with `key` and `link_id`; the timestamp is the one passed to
  /// write(). Without a key (the default) frames go out unsigned.
  void set_signing(const SigningKey& key, std::uint8_t link_id);
  void clear_signing() { signing_ = false; }

  /// Writes message `m` as a frame into `out`; returns its length (0 only when `out` is too
  /// small). `signature_timestamp` (10 us units since 2015-01-01) is used when signing; it must
  /// increase between frames for the receiver's replay check.
  template <typename M>
  std::size_t write(const M& m, std::span<std::uint8_t> out, std::uint64_t signature_timestamp = 0) {
    PayloadBuffer p{};
    const std::size_t n = encode_payload(m, p);
    return write_payload(M::kId, M::kCrcExtra, std::span<const std::uint8_t>(p.data(), n), out, signature_timestamp);
  }

  /// The generic form: any message id with its CRC_EXTRA and full (untruncated) payload.
  std::size_t write_payload(std::uint32_t msgid, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                            std::span<std::uint8_t> out, std::uint64_t signature_timestamp = 0);

  [[nodiscard]] std::uint8_t sysid() const { return sysid_; }
  [[nodiscard]] std::uint8_t compid() const { return compid_; }
  [[nodiscard]] std::uint8_t next_seq() const { return seq_; }
  void set_next_seq(std::uint8_t seq) { seq_ = seq; }

 private:
  std::uint8_t sysid_ = 1;
  std::uint8_t compid_ = kMavCompIdOnboardComputer;
  std::uint8_t seq_ = 0;
  bool signing_ = false;
  SigningKey key_{};
  std::uint8_t link_id_ = 0;
};

/// Why a frame (or bytes) did not make it.
enum class DropReason : std::uint8_t {
  kBadCrc,             // checksum mismatch (the parser resynchronises after the magic byte)
  kUnknownMessage,     // msgid the codec does not know: its CRC cannot be checked
  kUnknownIncompat,    // an incompat flag other than signing: the frame cannot be understood
  kSignedNoKey,        // signed, but no key is configured
  kBadSignature,       // signed, and the signature does not match the key
  kReplayedSignature,  // signed with a timestamp not newer than the last one from that link
  kMavlink1,           // a MAVLink 1 frame (0xFE): saflip speaks MAVLink 2 only
  kTruncated,          // a datagram ended inside a frame
  kCount
};
inline constexpr std::size_t kDropReasonCount = static_cast<std::size_t>(DropReason::kCount);
/// Stable snake_case name of a reason, for logs and JSON. O(1), static storage.
[[nodiscard]] const char* drop_reason_name(DropReason r);

/// Frames seen from one (sysid, compid), and how many their sequence numbers say were lost.
struct PeerSequence {
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint8_t last_seq = 0;
  std::uint64_t frames = 0;
  std::uint64_t lost = 0;  // sum of gaps: seq jumps of 1 + k count k lost frames
};

struct ParserCounters {
  std::uint64_t frames = 0;         // accepted
  std::uint64_t bytes = 0;          // fed in
  std::uint64_t garbage_bytes = 0;  // skipped while looking for a magic byte
  std::array<std::uint64_t, kDropReasonCount> dropped{};
  std::uint64_t seq_lost = 0;        // over all peers
  std::uint64_t peers_overflow = 0;  // frames from peers beyond the table (gaps not tracked)
  [[nodiscard]] std::uint64_t drops(DropReason r) const { return dropped[static_cast<std::size_t>(r)]; }
  [[nodiscard]] std::uint64_t dropped_total() const;
};

/// What parse() stopped on.
enum class ParseEvent : std::uint8_t {
  kNeedMore,  // the input is used up; feed more
  kFrame,     // `out` holds an accepted frame
  kDrop,      // a frame was dropped; last_drop() says why (and last_drop_header() what it was)
};

/// Header of the last dropped frame, for tools that show drops (msgid and ids may be garbage for
/// kBadCrc).
struct DropInfo {
  DropReason reason = DropReason::kBadCrc;
  std::uint8_t magic = 0;
  std::uint8_t len = 0;
  std::uint8_t incompat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
};

class Parser {
 public:
  static constexpr std::size_t kMaxPeers = 16;
  static constexpr std::size_t kMaxSigningLinks = 8;

  Parser() = default;
  /// Verifies signed frames with `key` (else they are dropped as kSignedNoKey). Start-up only.
  void set_signing_key(const SigningKey& key);
  // Unsigned frames are accepted with or without a key: signing is optional on a companion
  // link, and a key only makes the parser able to check the frames that are signed.

  /// Consumes bytes from the front of `input` until a frame is accepted or dropped, or the input
  /// is used up; `input` is advanced past what was consumed. Call again until it returns
  /// kNeedMore (bytes kept after a bad checksum may hold further frames). A frame with a bad
  /// checksum is resynchronised from the byte after its magic; other drops skip the whole frame.
  /// Signed frames: the signature and a timestamp newer than the last one of its (link, sysid,
  /// compid) are required (the first kMaxSigningLinks links are tracked; later ones are checked
  /// for the signature only). O(bytes consumed) (plus one SHA-256 per signed frame); no allocation.
  ParseEvent parse(std::span<const std::uint8_t>& input, Frame& out);

  /// A datagram ended: a frame begun in it cannot continue in the next one. Counts a partial
  /// frame as kTruncated and returns true when there was one. Serial streams never call this.
  bool end_of_datagram();
  /// Forgets a partial frame without counting it.
  void reset() { have_ = 0; }

  [[nodiscard]] const ParserCounters& counters() const { return counters_; }
  [[nodiscard]] std::span<const PeerSequence> peers() const { return {peers_.data(), peer_count_}; }
  [[nodiscard]] const DropInfo& last_drop() const { return last_drop_; }

 private:
  [[nodiscard]] std::size_t needed() const;
  ParseEvent finish(Frame& out);
  ParseEvent drop(DropReason why, std::size_t discard_bytes);
  void discard(std::size_t k);
  void track_sequence(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq);
  [[nodiscard]] bool signature_matches(std::size_t signed_bytes);
  [[nodiscard]] bool timestamp_is_new(std::uint8_t link_id, std::uint8_t sysid, std::uint8_t compid, std::uint64_t ts);

  FrameBuffer buf_{};
  std::size_t have_ = 0;  // bytes of the frame in progress in buf_ (buf_[0] is a magic byte)
  ParserCounters counters_{};
  std::array<PeerSequence, kMaxPeers> peers_{};
  std::size_t peer_count_ = 0;
  bool has_key_ = false;
  SigningKey key_{};
  struct SigningLink {
    std::uint8_t link_id = 0;
    std::uint8_t sysid = 0;
    std::uint8_t compid = 0;
    std::uint64_t last_timestamp = 0;
  };
  std::array<SigningLink, kMaxSigningLinks> links_{};
  std::size_t link_count_ = 0;
  DropInfo last_drop_{};
};

/// 10 us units since 2015-01-01 00:00 UTC for a CLOCK_REALTIME time in ns (signing timestamps).
[[nodiscard]] std::uint64_t signing_timestamp_from_unix_ns(std::int64_t unix_ns);

}  // namespace saflip::drivers::mavlink
