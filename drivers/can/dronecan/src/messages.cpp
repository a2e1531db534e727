#include "saflip/dronecan/messages.hpp"

#include "saflip/dronecan/bit_codec.hpp"

namespace saflip::drivers::can::dronecan {
namespace {

constexpr std::uint64_t kUint56Mask = (std::uint64_t{1} << 56U) - 1U;

template <std::size_t N>
void put_f16s(BitWriter& w, const std::array<float, N>& v, std::size_t n = N) {
  for (std::size_t i = 0; i < n; ++i) {
    w.put_f16(v[i]);
  }
}

template <std::size_t N>
void put_f32s(BitWriter& w, const std::array<float, N>& v) {
  for (const float x : v) {
    w.put_f32(x);
  }
}

template <std::size_t N>
void get_f16s(BitReader& r, std::array<float, N>& v, std::size_t n = N) {
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = r.get_f16();
  }
}

template <std::size_t N>
void get_f32s(BitReader& r, std::array<float, N>& v) {
  for (float& x : v) {
    x = r.get_f32();
  }
}

std::size_t finish(const BitWriter& w) {
  return w.overflow() ? 0 : w.byte_length();
}

// Solution's non-tail covariance: void4, uint4 length, elements.
bool get_prefixed_cov(BitReader& r, AhrsSolution::Covariance& c) {
  (void)r.get_unsigned(4);
  const auto len = r.get_unsigned(4);
  if (len > AhrsSolution::kMaxCovariance) {
    return false;
  }
  c.len = static_cast<std::uint8_t>(len);
  get_f16s(r, c.values, c.len);
  return !r.underflow();
}

// Tail array of float16: the length is whatever is left, in whole elements.
template <std::size_t N>
bool get_tail_f16(BitReader& r, std::array<float, N>& v, std::uint8_t& len) {
  const std::size_t left = r.bits_left();
  if (left % 16 != 0 || left / 16 > N) {
    return false;
  }
  len = static_cast<std::uint8_t>(left / 16);
  get_f16s(r, v, len);
  return !r.underflow();
}

}  // namespace

std::size_t encode(const NodeStatus& m, std::span<std::uint8_t> out) {
  if (m.health > 3 || m.mode > 7 || m.sub_mode > 7) {
    return 0;
  }
  BitWriter w(out);
  w.put_unsigned(m.uptime_sec, 32);
  w.put_unsigned(m.health, 2);
  w.put_unsigned(m.mode, 3);
  w.put_unsigned(m.sub_mode, 3);
  w.put_unsigned(m.vendor_specific_status_code, 16);
  return finish(w);
}

bool decode(std::span<const std::uint8_t> payload, NodeStatus& m) {
  if (payload.size() != NodeStatus::kMaxBytes) {
    return false;
  }
  BitReader r(payload);
  m.uptime_sec = static_cast<std::uint32_t>(r.get_unsigned(32));
  m.health = static_cast<std::uint8_t>(r.get_unsigned(2));
  m.mode = static_cast<std::uint8_t>(r.get_unsigned(3));
  m.sub_mode = static_cast<std::uint8_t>(r.get_unsigned(3));
  m.vendor_specific_status_code = static_cast<std::uint16_t>(r.get_unsigned(16));
  return !r.underflow();
}

std::size_t encode(const RawImu& m, std::span<std::uint8_t> out) {
  if (m.covariance_len > RawImu::kMaxCovariance) {
    return 0;
  }
  BitWriter w(out);
  w.put_unsigned(m.timestamp_usec & kUint56Mask, 56);
  w.put_f32(m.integration_interval);
  put_f16s(w, m.rate_gyro_latest);
  put_f32s(w, m.rate_gyro_integral);
  put_f16s(w, m.accelerometer_latest);
  put_f32s(w, m.accelerometer_integral);
  put_f16s(w, m.covariance, m.covariance_len);  // tail array: no length prefix
  return finish(w);
}

bool decode(std::span<const std::uint8_t> payload, RawImu& m) {
  if (payload.size() > RawImu::kMaxBytes) {
    return false;
  }
  BitReader r(payload);
  m.timestamp_usec = r.get_unsigned(56);
  m.integration_interval = r.get_f32();
  get_f16s(r, m.rate_gyro_latest);
  get_f32s(r, m.rate_gyro_integral);
  get_f16s(r, m.accelerometer_latest);
  get_f32s(r, m.accelerometer_integral);
  if (r.underflow()) {
    return false;
  }
  return get_tail_f16(r, m.covariance, m.covariance_len);
}

std::size_t encode(const AhrsSolution& m, std::span<std::uint8_t> out) {
  const auto cov_ok = [](const AhrsSolution::Covariance& c) { return c.len <= AhrsSolution::kMaxCovariance; };
  if (!cov_ok(m.orientation_covariance) || !cov_ok(m.angular_velocity_covariance) ||
      !cov_ok(m.linear_acceleration_covariance)) {
    return 0;
  }
  BitWriter w(out);
  const auto put_prefixed = [&w](const AhrsSolution::Covariance& c) {
    w.put_unsigned(0, 4);  // void4
    w.put_unsigned(c.len, 4);
    put_f16s(w, c.values, c.len);
  };
  w.put_unsigned(m.timestamp_usec & kUint56Mask, 56);
  put_f16s(w, m.orientation_xyzw);
  put_prefixed(m.orientation_covariance);
  put_f16s(w, m.angular_velocity);
  put_prefixed(m.angular_velocity_covariance);
  put_f16s(w, m.linear_acceleration);
  put_f16s(w, m.linear_acceleration_covariance.values, m.linear_acceleration_covariance.len);
  return finish(w);
}

bool decode(std::span<const std::uint8_t> payload, AhrsSolution& m) {
  if (payload.size() > AhrsSolution::kMaxBytes) {
    return false;
  }
  BitReader r(payload);
  m.timestamp_usec = r.get_unsigned(56);
  get_f16s(r, m.orientation_xyzw);
  if (!get_prefixed_cov(r, m.orientation_covariance)) {
    return false;
  }
  get_f16s(r, m.angular_velocity);
  if (!get_prefixed_cov(r, m.angular_velocity_covariance)) {
    return false;
  }
  get_f16s(r, m.linear_acceleration);
  if (r.underflow()) {
    return false;
  }
  return get_tail_f16(r, m.linear_acceleration_covariance.values, m.linear_acceleration_covariance.len);
}

}  // namespace saflip::drivers::can::dronecan
