// DSDL bit packing, float16, CRC and the transport's framing rules (notes/can-dronecan.md).
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "saflip/dronecan/bit_codec.hpp"
#include "saflip/dronecan/crc.hpp"
#include "saflip/dronecan/float16.hpp"
#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/transport.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace dc = saflip::drivers::can::dronecan;

TEST(DsdlBits, GivenSpecMixedFieldVector_WhenPacked_ThenBytesAreDAEF7C00) {
  std::array<std::uint8_t, 4> buf{0xFF, 0xFF, 0xFF, 0xFF};
  dc::BitWriter w(buf);
  w.put_unsigned(0xEDA, 12);
  w.put_signed(-1, 3);
  w.put_signed(-5, 4);
  w.put_signed(-1, 2);
  w.put_unsigned(8, 4);
  w.put_unsigned(0, 7);  // pad to the byte
  ASSERT_FALSE(w.overflow());
  EXPECT_EQ(buf, (std::array<std::uint8_t, 4>{0xDA, 0xEF, 0x7C, 0x00}));

  dc::BitReader r(buf);
  EXPECT_EQ(r.get_unsigned(12), 0xEDAU);
  EXPECT_EQ(r.get_signed(3), -1);
  EXPECT_EQ(r.get_signed(4), -5);
  EXPECT_EQ(r.get_signed(2), -1);
  EXPECT_EQ(r.get_unsigned(4), 8U);
  EXPECT_FALSE(r.underflow());
}

TEST(DsdlBits, GivenFullBuffer_WhenWritingOrReadingPastTheEnd_ThenFlagsSetAndNothingOverrun) {
  std::array<std::uint8_t, 3> storage{0, 0, 0xAB};
  dc::BitWriter w(std::span(storage.data(), 2));
  w.put_unsigned(0xFFFF, 16);
  EXPECT_FALSE(w.overflow());
  w.put_unsigned(1, 1);
  EXPECT_TRUE(w.overflow());
  EXPECT_EQ(storage[2], 0xAB);
  dc::BitReader r(std::span<const std::uint8_t>(storage.data(), 1));
  (void)r.get_unsigned(8);
  EXPECT_FALSE(r.underflow());
  EXPECT_EQ(r.get_unsigned(1), 0U);
  EXPECT_TRUE(r.underflow());
}

TEST(Float16, GivenTiesAndNaN_WhenConverted_ThenRoundsAwayFromZeroAndNaNIs7FFF) {
  EXPECT_EQ(dc::f16_from_f32(1.0F + std::ldexp(1.0F, -11)), 0x3C01);
  EXPECT_EQ(dc::f16_from_f32(2049.0F), 0x6801);
  EXPECT_EQ(dc::f16_from_f32(std::numeric_limits<float>::quiet_NaN()), 0x7FFF);
  EXPECT_EQ(dc::f16_from_f32(70000.0F), 0x7C00);
  EXPECT_EQ(dc::f16_from_f32_saturated(70000.0F), 0x7BFF);
  EXPECT_EQ(dc::f16_from_f32_saturated(-std::numeric_limits<float>::infinity()), 0xFBFF);
  EXPECT_EQ(dc::f16_from_f32(-1e-9F), 0x8000);
  EXPECT_TRUE(std::isnan(dc::f32_from_f16(0x7E01)));
  EXPECT_EQ(dc::f32_from_f16(0x7BFF), 65504.0F);
}

TEST(DroneCanCrc, GivenCheckString_WhenComputed_Then29B1) {
  const std::array<std::uint8_t, 9> s{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(dc::crc16_add(dc::kCrcInit, s), 0x29B1);
  EXPECT_EQ(dc::crc_seed(dc::RawImu::kSignature), 0x4E3E);
}

TEST(DroneCanId, GivenIdLayouts_WhenParsed_ThenFieldsRoundTrip) {
  EXPECT_EQ(dc::message_can_id(16, 341, 127), 0x1001557FU);
  const dc::CanId m = dc::parse_can_id(0x0803EB0AU);
  EXPECT_EQ(m.kind, dc::FrameKind::kMessage);
  EXPECT_EQ(m.priority, 8);
  EXPECT_EQ(m.data_type_id, 1003);
  EXPECT_EQ(m.source_node_id, 10);
  // Service: type 1 (GetNodeInfo), request, destination 42, source 10.
  const dc::CanId s = dc::parse_can_id((16U << 24U) | (1U << 16U) | (1U << 15U) | (42U << 8U) | 0x80U | 10U);
  EXPECT_EQ(s.kind, dc::FrameKind::kService);
  EXPECT_EQ(s.data_type_id, 1);
  EXPECT_TRUE(s.request);
  EXPECT_EQ(s.dest_node_id, 42);
  EXPECT_EQ(dc::parse_can_id(0x1001FF00U).kind, dc::FrameKind::kAnonymous);
  const dc::TailByte t = dc::decode_tail(dc::encode_tail({false, true, true, 31}));
  EXPECT_FALSE(t.start);
  EXPECT_TRUE(t.end);
  EXPECT_TRUE(t.toggle);
  EXPECT_EQ(t.transfer_id, 31);
}

TEST(DroneCanTransport, GivenBadHeaderOrSmallOutput_WhenEncoding_ThenNoFrames) {
  std::array<std::uint8_t, 47> payload{};
  std::array<saflip::hal::CanFrame, 7> frames{};
  EXPECT_EQ(dc::encode_message_transfer({8, 1003, 10, 0}, 0x4E3E, payload, frames), 7U);
  EXPECT_EQ(dc::encode_message_transfer({8, 1003, 10, 0}, 0x4E3E, payload, std::span(frames.data(), 6)), 0U);
  EXPECT_EQ(dc::encode_message_transfer({8, 1003, 0, 0}, 0x4E3E, payload, frames), 0U);    // node 0
  EXPECT_EQ(dc::encode_message_transfer({8, 1003, 10, 32}, 0x4E3E, payload, frames), 0U);  // tid
  EXPECT_EQ(dc::encode_message_transfer({32, 1003, 10, 0}, 0x4E3E, payload, frames), 0U);  // prio
}

TEST(DroneCanMessages, GivenWrongShapes_WhenDecoding_ThenRejected) {
  std::array<std::uint8_t, 130> buf{};
  dc::NodeStatus ns;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(buf.data(), 6), ns));
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(buf.data(), 8), ns));
  dc::RawImu imu;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(buf.data(), 46), imu));   // too short
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(buf.data(), 48), imu));   // half an element
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(buf.data(), 121), imu));  // too long
  EXPECT_TRUE(dc::decode(std::span<const std::uint8_t>(buf.data(), 119), imu));
  EXPECT_EQ(imu.covariance_len, 36);
  dc::AhrsSolution sol;
  buf[15] = 0x0F;  // orientation covariance length 15 > 9
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(buf.data(), 60), sol));
  dc::NodeStatus bad;
  bad.health = 4;
  EXPECT_EQ(dc::encode(bad, buf), 0U);
}

TEST(DroneCanMessages, GivenRawImu_WhenEncodedAndDecoded_ThenNoAllocation) {
  dc::RawImu in;
  in.rate_gyro_latest = {0.1F, -0.2F, 0.3F};
  in.covariance_len = 6;
  std::array<std::uint8_t, dc::RawImu::kMaxBytes> buf{};
  dc::RawImu out;
  const auto run = [&] { return dc::encode(in, buf) == 59 && dc::decode(std::span(buf.data(), 59), out); };
  ASSERT_TRUE(run());
  saflip::test::AllocGuard guard;
  const bool ok = run();
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  EXPECT_TRUE(ok);
  EXPECT_EQ(out.covariance_len, 6);
}
