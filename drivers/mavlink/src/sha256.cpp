#include "saflip/mavlink/sha256.hpp"

namespace saflip::drivers::mavlink {
namespace {

// FIPS 180-4, 4.2.2: the first 32 bits of the fractional parts of the cube roots of the first
// 64 primes.
constexpr std::array<std::uint32_t, 64> kRound = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

constexpr std::uint32_t rotr(std::uint32_t x, unsigned n) {
  return (x >> n) | (x << (32U - n));
}

}  // namespace

void Sha256::reset() {
  // 5.3.3: the first 32 bits of the fractional parts of the square roots of the first 8 primes.
  h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  buf_len_ = 0;
  total_bytes_ = 0;
}

void Sha256::block(const std::uint8_t* p) {
  std::array<std::uint32_t, 64> w{};
  for (std::size_t t = 0; t < 16; ++t) {
    w[t] = (static_cast<std::uint32_t>(p[4 * t]) << 24U) | (static_cast<std::uint32_t>(p[4 * t + 1]) << 16U) |
           (static_cast<std::uint32_t>(p[4 * t + 2]) << 8U) | static_cast<std::uint32_t>(p[4 * t + 3]);
  }
  for (std::size_t t = 16; t < 64; ++t) {
    const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3U);
    const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10U);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  std::uint32_t a = h_[0];
  std::uint32_t b = h_[1];
  std::uint32_t c = h_[2];
  std::uint32_t d = h_[3];
  std::uint32_t e = h_[4];
  std::uint32_t f = h_[5];
  std::uint32_t g = h_[6];
  std::uint32_t h = h_[7];
  for (std::size_t t = 0; t < 64; ++t) {
    const std::uint32_t big_s1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
    const std::uint32_t ch = (e & f) ^ (~e & g);
    const std::uint32_t t1 = h + big_s1 + ch + kRound[t] + w[t];
    const std::uint32_t big_s0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
    const std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
    const std::uint32_t t2 = big_s0 + maj;
    h = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  h_[0] += a;
  h_[1] += b;
  h_[2] += c;
  h_[3] += d;
  h_[4] += e;
  h_[5] += f;
  h_[6] += g;
  h_[7] += h;
}

void Sha256::update(std::span<const std::uint8_t> bytes) {
  total_bytes_ += bytes.size();
  std::size_t i = 0;
  while (i < bytes.size()) {
    if (buf_len_ == 0 && bytes.size() - i >= buf_.size()) {
      block(bytes.data() + i);
      i += buf_.size();
      continue;
    }
    buf_[buf_len_++] = bytes[i++];
    if (buf_len_ == buf_.size()) {
      block(buf_.data());
      buf_len_ = 0;
    }
  }
}

Sha256::Digest Sha256::finish() {
  const std::uint64_t bits = total_bytes_ * 8U;
  // 5.1.1: a 1 bit, zeros to 56 mod 64 bytes, the message length in bits as 64-bit big-endian.
  buf_[buf_len_++] = 0x80;
  if (buf_len_ > 56) {
    while (buf_len_ < 64) {
      buf_[buf_len_++] = 0;
    }
    block(buf_.data());
    buf_len_ = 0;
  }
  while (buf_len_ < 56) {
    buf_[buf_len_++] = 0;
  }
  for (unsigned k = 0; k < 8; ++k) {
    buf_[56 + k] = static_cast<std::uint8_t>(bits >> (56U - 8U * k));
  }
  block(buf_.data());
  buf_len_ = 0;
  Digest out{};
  for (std::size_t k = 0; k < 8; ++k) {
    out[4 * k] = static_cast<std::uint8_t>(h_[k] >> 24U);
    out[4 * k + 1] = static_cast<std::uint8_t>(h_[k] >> 16U);
    out[4 * k + 2] = static_cast<std::uint8_t>(h_[k] >> 8U);
    out[4 * k + 3] = static_cast<std::uint8_t>(h_[k]);
  }
  return out;
}

Sha256::Digest Sha256::of(std::span<const std::uint8_t> bytes) {
  Sha256 s;
  s.update(bytes);
  return s.finish();
}

}  // namespace saflip::drivers::mavlink
