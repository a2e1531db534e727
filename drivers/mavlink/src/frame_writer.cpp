#include <cstring>

#include "saflip/mavlink/crc.hpp"
#include "saflip/mavlink/frame.hpp"
#include "saflip/mavlink/sha256.hpp"

namespace saflip::drivers::mavlink {

void FrameWriter::set_signing(const SigningKey& key, std::uint8_t link_id) {
  key_ = key;
  link_id_ = link_id;
  signing_ = true;
}

std::size_t FrameWriter::write_payload(std::uint32_t msgid, std::uint8_t crc_extra,
                                       std::span<const std::uint8_t> payload, std::span<std::uint8_t> out,
                                       std::uint64_t signature_timestamp) {
  if (payload.size() > kMaxPayloadBytes || msgid > 0xFFFFFFU) {
    return 0;
  }
  // MAVLink 2 truncation: trailing zero bytes are not sent, but the first byte always is.
  std::size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) {
    --n;
  }
  const std::size_t total = kHeaderBytes + n + kChecksumBytes + (signing_ ? kSignatureBytes : 0);
  if (out.size() < total) {
    return 0;
  }
  std::uint8_t* p = out.data();
  p[0] = kMagicV2;
  p[1] = static_cast<std::uint8_t>(n);
  p[2] = signing_ ? kIncompatSigned : 0;
  p[3] = 0;
  p[4] = seq_++;
  p[5] = sysid_;
  p[6] = compid_;
  p[7] = static_cast<std::uint8_t>(msgid);
  p[8] = static_cast<std::uint8_t>(msgid >> 8U);
  p[9] = static_cast<std::uint8_t>(msgid >> 16U);
  if (n > 0) {
    std::memcpy(p + kHeaderBytes, payload.data(), n);
  }
  std::uint16_t crc = crc_accumulate(kCrcInit, std::span<const std::uint8_t>(p + 1, kHeaderBytes - 1 + n));
  crc = crc_accumulate(crc, crc_extra);
  p[kHeaderBytes + n] = static_cast<std::uint8_t>(crc);
  p[kHeaderBytes + n + 1] = static_cast<std::uint8_t>(crc >> 8U);
  if (signing_) {
    std::uint8_t* s = p + kHeaderBytes + n + kChecksumBytes;
    s[0] = link_id_;
    for (unsigned k = 0; k < 6; ++k) {
      s[1 + k] = static_cast<std::uint8_t>(signature_timestamp >> (8U * k));
    }
    Sha256 sha;
    sha.update(key_);
    sha.update(std::span<const std::uint8_t>(p, kHeaderBytes + n + kChecksumBytes + 7));
    const Sha256::Digest d = sha.finish();
    std::memcpy(s + 7, d.data(), 6);
  }
  return total;
}

std::uint64_t signing_timestamp_from_unix_ns(std::int64_t unix_ns) {
  constexpr std::int64_t kEpoch2015_ns = 1'420'070'400LL * 1'000'000'000LL;
  if (unix_ns <= kEpoch2015_ns) {
    return 0;
  }
  return static_cast<std::uint64_t>((unix_ns - kEpoch2015_ns) / 10'000);
}

}  // namespace saflip::drivers::mavlink
