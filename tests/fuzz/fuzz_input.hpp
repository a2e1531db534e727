#pragma once
// Splits a fuzzer input into length-prefixed packets: [u16 little-endian length][bytes] ...; a
// length running past the end takes what is left. The fuzzer then controls packet sizes as well
// as contents. No allocation.

#include <cstddef>
#include <cstdint>
#include <span>

namespace saflip::fuzz {

class PacketSplitter {
 public:
  explicit PacketSplitter(std::span<const std::uint8_t> data) : data_(data) {}
  bool next(std::span<const std::uint8_t>& out) {
    if (data_.size() < 2) {
      return false;
    }
    const std::size_t len = static_cast<std::size_t>(data_[0] | (data_[1] << 8));
    data_ = data_.subspan(2);
    const std::size_t n = len < data_.size() ? len : data_.size();
    out = data_.first(n);
    data_ = data_.subspan(n);
    return true;
  }

 private:
  std::span<const std::uint8_t> data_;
};

}  // namespace saflip::fuzz
