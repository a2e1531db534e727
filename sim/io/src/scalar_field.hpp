#pragma once
// Numeric field types shared by the PLY and PCD readers, and a cursor over the header's lines.
// Private to saflip_sim_io.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace saflip::sim::detail {

enum class Scalar : std::uint8_t { kI8, kU8, kI16, kU16, kI32, kU32, kI64, kU64, kF32, kF64 };

std::size_t size_of(Scalar s);
/// PLY type names: char/int8, uchar/uint8, short/int16, ushort/uint16, int/int32, uint/uint32,
/// float/float32, double/float64.
std::optional<Scalar> ply_scalar(std::string_view name);
/// PCD TYPE (I, U, F) and SIZE (1, 2, 4, 8).
std::optional<Scalar> pcd_scalar(char type, std::size_t size);

/// Reads one value at p (size_of(s) bytes available), little or big endian, as double.
double load(const std::uint8_t* p, Scalar s, bool big_endian);

/// Parses one ASCII number token ("nan", "inf" accepted). False when the token is not a number.
bool parse_number(std::string_view token, double& out);
/// Splits on spaces and tabs.
std::vector<std::string_view> split(std::string_view line);

/// Reads lines from the front of a byte buffer (header parsing). Lines end at '\n'; a trailing
/// '\r' is dropped.
class LineCursor {
 public:
  explicit LineCursor(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  /// False at the end of the buffer.
  bool next(std::string_view& line);
  [[nodiscard]] std::size_t offset() const { return pos_; }
  [[nodiscard]] std::size_t line_number() const { return line_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

}  // namespace saflip::sim::detail
