#include "scalar_field.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace saflip::sim::detail {
namespace {

template <typename T>
T read_as(const std::uint8_t* p, bool big_endian) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (big_endian) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
      const std::uint8_t t = b[i];
      b[i] = b[sizeof(T) - 1 - i];
      b[sizeof(T) - 1 - i] = t;
    }
  }
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

}  // namespace

std::size_t size_of(Scalar s) {
  switch (s) {
    case Scalar::kI8:
    case Scalar::kU8:
      return 1;
    case Scalar::kI16:
    case Scalar::kU16:
      return 2;
    case Scalar::kI32:
    case Scalar::kU32:
    case Scalar::kF32:
      return 4;
    case Scalar::kI64:
    case Scalar::kU64:
    case Scalar::kF64:
      return 8;
  }
  return 0;
}

std::optional<Scalar> ply_scalar(std::string_view n) {
  if (n == "char" || n == "int8") {
    return Scalar::kI8;
  }
  if (n == "uchar" || n == "uint8") {
    return Scalar::kU8;
  }
  if (n == "short" || n == "int16") {
    return Scalar::kI16;
  }
  if (n == "ushort" || n == "uint16") {
    return Scalar::kU16;
  }
  if (n == "int" || n == "int32") {
    return Scalar::kI32;
  }
  if (n == "uint" || n == "uint32") {
    return Scalar::kU32;
  }
  if (n == "float" || n == "float32") {
    return Scalar::kF32;
  }
  if (n == "double" || n == "float64") {
    return Scalar::kF64;
  }
  return std::nullopt;
}

std::optional<Scalar> pcd_scalar(char type, std::size_t size) {
  switch (type) {
    case 'I':
      return size == 1   ? std::optional(Scalar::kI8)
             : size == 2 ? std::optional(Scalar::kI16)
             : size == 4 ? std::optional(Scalar::kI32)
             : size == 8 ? std::optional(Scalar::kI64)
                         : std::nullopt;
    case 'U':
      return size == 1   ? std::optional(Scalar::kU8)
             : size == 2 ? std::optional(Scalar::kU16)
             : size == 4 ? std::optional(Scalar::kU32)
             : size == 8 ? std::optional(Scalar::kU64)
                         : std::nullopt;
    case 'F':
      return size == 4 ? std::optional(Scalar::kF32) : size == 8 ? std::optional(Scalar::kF64) : std::nullopt;
    default:
      return std::nullopt;
  }
}

double load(const std::uint8_t* p, Scalar s, bool big_endian) {
  switch (s) {
    case Scalar::kI8:
      return static_cast<double>(read_as<std::int8_t>(p, big_endian));
    case Scalar::kU8:
      return static_cast<double>(read_as<std::uint8_t>(p, big_endian));
    case Scalar::kI16:
      return static_cast<double>(read_as<std::int16_t>(p, big_endian));
    case Scalar::kU16:
      return static_cast<double>(read_as<std::uint16_t>(p, big_endian));
    case Scalar::kI32:
      return static_cast<double>(read_as<std::int32_t>(p, big_endian));
    case Scalar::kU32:
      return static_cast<double>(read_as<std::uint32_t>(p, big_endian));
    case Scalar::kI64:
      return static_cast<double>(read_as<std::int64_t>(p, big_endian));
    case Scalar::kU64:
      return static_cast<double>(read_as<std::uint64_t>(p, big_endian));
    case Scalar::kF32:
      return static_cast<double>(read_as<float>(p, big_endian));
    case Scalar::kF64:
      return read_as<double>(p, big_endian);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

bool parse_number(std::string_view t, double& out) {
  if (t.empty()) {
    return false;
  }
  std::string_view body = t;
  const bool negative = body.front() == '-';
  if (negative || body.front() == '+') {
    body.remove_prefix(1);
  }
  // from_chars accepts "nan"/"inf" case-sensitively only in some spellings; PCL writes "nan".
  if (body == "nan" || body == "NaN" || body == "NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (body == "inf" || body == "Inf" || body == "INF") {
    out = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  const char* first = t.data() + (t.front() == '+' ? 1 : 0);
  const char* last = t.data() + t.size();
  const auto r = std::from_chars(first, last, out);
  return r.ec == std::errc() && r.ptr == last;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) {
      ++i;
    }
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') {
      ++i;
    }
    if (i > start) {
      out.push_back(line.substr(start, i - start));
    }
  }
  return out;
}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= bytes_.size()) {
    return false;
  }
  const auto* begin = reinterpret_cast<const char*>(bytes_.data()) + pos_;
  const std::size_t left = bytes_.size() - pos_;
  const void* nl = std::memchr(begin, '\n', left);
  const std::size_t len = nl != nullptr ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : left;
  pos_ += len + (nl != nullptr ? 1 : 0);
  ++line_;
  line = std::string_view(begin, len);
  if (!line.empty() && line.back() == '\r') {
    line.remove_suffix(1);
  }
  return true;
}

}  // namespace saflip::sim::detail
