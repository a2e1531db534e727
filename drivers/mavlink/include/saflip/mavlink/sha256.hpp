#pragma once
// SHA-256 (FIPS 180-4), small and self-contained, for MAVLink 2 message signing: the flight code
// may not link a crypto library, and signing needs only the first 48 bits of one digest per frame.
// Tested against the FIPS 180 example vectors. Pure, no allocation, O(bytes), any thread; one
// Sha256 object per digest in progress.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace saflip::drivers::mavlink {

class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;

  Sha256() { reset(); }
  void reset();
  void update(std::span<const std::uint8_t> bytes);
  /// Pads, finishes and returns the digest; the object must be reset() before it is used again.
  [[nodiscard]] Digest finish();

  /// One-shot digest of `bytes`.
  [[nodiscard]] static Digest of(std::span<const std::uint8_t> bytes);

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_{};
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_bytes_ = 0;
};

}  // namespace saflip::drivers::mavlink
