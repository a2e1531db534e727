#pragma once
// DSDL (UAVCAN v0) bit packing: fields are unaligned, bits fill each byte MSB first, and a scalar
// is its little-endian bytes with a partial last byte left-shifted by 8 - (n mod 8)
// (notes/can-dronecan.md, "DSDL serialization"). Writer and reader work on caller buffers, never
// allocate, and never go past the buffer: an overrun sets a sticky flag instead. O(n bits) per call;
// any thread (no shared state).

#include <cstddef>
#include <cstdint>
#include <span>

namespace saflip::drivers::can::dronecan {

class BitWriter {
 public:
  explicit BitWriter(std::span<std::uint8_t> buf) : buf_(buf) {}

  /// Appends the low `bits` (1..64) of `value`. Signed values pass their two's complement.
  void put_unsigned(std::uint64_t value, unsigned bits);
  void put_signed(std::int64_t value, unsigned bits) { put_unsigned(static_cast<std::uint64_t>(value), bits); }
  /// float32 as its IEEE bits.
  void put_f32(float value);
  /// float16 field (saturated, pydronecan rules).
  void put_f16(float value);

  [[nodiscard]] std::size_t bit_length() const { return bit_pos_; }
  /// Bytes used (the last byte zero-padded).
  [[nodiscard]] std::size_t byte_length() const { return (bit_pos_ + 7) / 8; }
  [[nodiscard]] bool overflow() const { return overflow_; }

 private:
  std::span<std::uint8_t> buf_;
  std::size_t bit_pos_ = 0;
  bool overflow_ = false;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> buf) : buf_(buf) {}

  /// Reads `bits` (1..64); 0 and a sticky underflow flag when the buffer is exhausted.
  [[nodiscard]] std::uint64_t get_unsigned(unsigned bits);
  /// Reads and sign-extends.
  [[nodiscard]] std::int64_t get_signed(unsigned bits);
  [[nodiscard]] float get_f32();
  [[nodiscard]] float get_f16();

  [[nodiscard]] std::size_t bits_left() const { return buf_.size() * 8 > bit_pos_ ? buf_.size() * 8 - bit_pos_ : 0; }
  [[nodiscard]] bool underflow() const { return underflow_; }

 private:
  std::span<const std::uint8_t> buf_;
  std::size_t bit_pos_ = 0;
  bool underflow_ = false;
};

}  // namespace saflip::drivers::can::dronecan
