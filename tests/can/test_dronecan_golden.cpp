// Golden vectors from pydronecan (../shared/data/dronecan/golden.json): every case must encode to
// exactly its frames and its frames must decode back to pydronecan's decoded fields.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "golden_cases.hpp"
#include "saflip/dronecan/crc.hpp"
#include "saflip/dronecan/float16.hpp"
#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/reassembler.hpp"
#include "saflip/dronecan/transport.hpp"

namespace dc = saflip::drivers::can::dronecan;
using nlohmann::json;
using saflip::test::can::from_hex;
using saflip::test::can::golden;
using saflip::test::can::golden_frames;
using saflip::test::can::to_hex;

namespace {

template <std::size_t N>
std::size_t fill(const json& arr, std::array<float, N>& out) {
  EXPECT_LE(arr.size(), N);
  std::size_t i = 0;
  for (const auto& v : arr) {
    if (i < N) {
      out[i++] = static_cast<float>(v.get<double>());
    }
  }
  return i;
}

// Exact float equality that also tells -0.0 from +0.0.
template <std::size_t N>
void expect_same(const json& arr, const std::array<float, N>& got, std::size_t n, const char* what) {
  ASSERT_EQ(arr.size(), n) << what;
  for (std::size_t i = 0; i < n; ++i) {
    const auto want = static_cast<float>(arr[i].get<double>());
    EXPECT_EQ(std::bit_cast<std::uint32_t>(got[i]), std::bit_cast<std::uint32_t>(want))
        << what << "[" << i << "] got " << got[i] << " want " << want;
  }
}

void from_json(const json& f, dc::NodeStatus& m) {
  m.uptime_sec = f.at("uptime_sec").get<std::uint32_t>();
  m.health = f.at("health").get<std::uint8_t>();
  m.mode = f.at("mode").get<std::uint8_t>();
  m.sub_mode = f.at("sub_mode").get<std::uint8_t>();
  m.vendor_specific_status_code = f.at("vendor_specific_status_code").get<std::uint16_t>();
}

void from_json(const json& f, dc::RawImu& m) {
  m.timestamp_usec = f.at("timestamp").at("usec").get<std::uint64_t>();
  m.integration_interval = static_cast<float>(f.at("integration_interval").get<double>());
  fill(f.at("rate_gyro_latest"), m.rate_gyro_latest);
  fill(f.at("rate_gyro_integral"), m.rate_gyro_integral);
  fill(f.at("accelerometer_latest"), m.accelerometer_latest);
  fill(f.at("accelerometer_integral"), m.accelerometer_integral);
  m.covariance_len = static_cast<std::uint8_t>(fill(f.at("covariance"), m.covariance));
}

void from_json(const json& f, dc::AhrsSolution& m) {
  m.timestamp_usec = f.at("timestamp").at("usec").get<std::uint64_t>();
  fill(f.at("orientation_xyzw"), m.orientation_xyzw);
  fill(f.at("angular_velocity"), m.angular_velocity);
  fill(f.at("linear_acceleration"), m.linear_acceleration);
  const auto cov = [&f](const char* key, dc::AhrsSolution::Covariance& c) {
    c.len = static_cast<std::uint8_t>(fill(f.at(key), c.values));
  };
  cov("orientation_covariance", m.orientation_covariance);
  cov("angular_velocity_covariance", m.angular_velocity_covariance);
  cov("linear_acceleration_covariance", m.linear_acceleration_covariance);
}

void expect_decoded(const json& d, const dc::NodeStatus& m) {
  EXPECT_EQ(m.uptime_sec, d.at("uptime_sec").get<std::uint32_t>());
  EXPECT_EQ(m.health, d.at("health").get<int>());
  EXPECT_EQ(m.mode, d.at("mode").get<int>());
  EXPECT_EQ(m.sub_mode, d.at("sub_mode").get<int>());
  EXPECT_EQ(m.vendor_specific_status_code, d.at("vendor_specific_status_code").get<int>());
}

void expect_decoded(const json& d, const dc::RawImu& m) {
  EXPECT_EQ(m.timestamp_usec, d.at("timestamp").at("usec").get<std::uint64_t>());
  EXPECT_EQ(std::bit_cast<std::uint32_t>(m.integration_interval),
            std::bit_cast<std::uint32_t>(static_cast<float>(d.at("integration_interval").get<double>())));
  expect_same(d.at("rate_gyro_latest"), m.rate_gyro_latest, 3, "rate_gyro_latest");
  expect_same(d.at("rate_gyro_integral"), m.rate_gyro_integral, 3, "rate_gyro_integral");
  expect_same(d.at("accelerometer_latest"), m.accelerometer_latest, 3, "accelerometer_latest");
  expect_same(d.at("accelerometer_integral"), m.accelerometer_integral, 3, "accelerometer_integral");
  expect_same(d.at("covariance"), m.covariance, m.covariance_len, "covariance");
}

void expect_decoded(const json& d, const dc::AhrsSolution& m) {
  EXPECT_EQ(m.timestamp_usec, d.at("timestamp").at("usec").get<std::uint64_t>());
  expect_same(d.at("orientation_xyzw"), m.orientation_xyzw, 4, "orientation_xyzw");
  expect_same(d.at("angular_velocity"), m.angular_velocity, 3, "angular_velocity");
  expect_same(d.at("linear_acceleration"), m.linear_acceleration, 3, "linear_acceleration");
  expect_same(d.at("orientation_covariance"), m.orientation_covariance.values, m.orientation_covariance.len,
              "orientation_covariance");
  expect_same(d.at("angular_velocity_covariance"), m.angular_velocity_covariance.values,
              m.angular_velocity_covariance.len, "angular_velocity_covariance");
  expect_same(d.at("linear_acceleration_covariance"), m.linear_acceleration_covariance.values,
              m.linear_acceleration_covariance.len, "linear_acceleration_covariance");
}

template <typename Msg>
void check_case(const json& c) {
  SCOPED_TRACE(c.at("name").get<std::string>());
  EXPECT_EQ(c.at("data_type_id").get<int>(), Msg::kId);
  EXPECT_EQ(std::stoull(c.at("signature").get<std::string>(), nullptr, 16), Msg::kSignature);
  const auto seed = static_cast<std::uint16_t>(std::stoul(c.at("crc_seed_hex").get<std::string>(), nullptr, 16));
  EXPECT_EQ(dc::crc_seed(Msg::kSignature), seed);

  // Encode: fields -> payload -> frames, byte for byte.
  Msg in;
  from_json(c.at("fields"), in);
  std::array<std::uint8_t, dc::Reassembler::kMaxPayload> payload{};
  const std::size_t len = dc::encode(in, payload);
  ASSERT_EQ(len, c.at("payload_len").get<std::size_t>());
  EXPECT_EQ(to_hex(payload.data(), len), c.at("payload_hex").get<std::string>());
  std::array<saflip::hal::CanFrame, 40> frames{};
  const dc::MessageHeader header{c.at("priority").get<std::uint8_t>(), Msg::kId,
                                 c.at("source_node_id").get<std::uint8_t>(), c.at("transfer_id").get<std::uint8_t>()};
  const std::size_t n = dc::encode_message_transfer(header, seed, std::span(payload.data(), len), frames);
  const auto& want = c.at("frames");
  ASSERT_EQ(n, want.size());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(frames[i].extended);
    EXPECT_EQ(frames[i].id, std::stoul(want[i].at("id_hex").get<std::string>(), nullptr, 16)) << "frame " << i;
    EXPECT_EQ(to_hex(frames[i].data.data(), frames[i].len), want[i].at("data_hex").get<std::string>()) << "frame " << i;
  }

  // Decode: pydronecan's frames -> reassembly -> fields.
  dc::Reassembler rx;
  ASSERT_TRUE(rx.add_type(dc::type_info<Msg>()));
  const auto golden = golden_frames(c);
  dc::RxTransfer t;
  std::size_t completed = 0;
  for (std::size_t i = 0; i < golden.size(); ++i) {
    if (rx.accept(golden[i], t)) {
      ++completed;
      EXPECT_EQ(i + 1, golden.size()) << "completed before the last frame";
    }
  }
  ASSERT_EQ(completed, 1U);
  EXPECT_EQ(rx.dropped_total(), 0U);
  EXPECT_EQ(t.data_type_id, Msg::kId);
  EXPECT_EQ(t.source_node_id, c.at("source_node_id").get<int>());
  EXPECT_EQ(t.priority, c.at("priority").get<int>());
  EXPECT_EQ(t.transfer_id, c.at("transfer_id").get<int>());
  EXPECT_EQ(to_hex(t.payload.data(), t.payload.size()), c.at("payload_hex").get<std::string>());
  Msg out;
  ASSERT_TRUE(dc::decode(t.payload, out));
  expect_decoded(c.at("decoded"), out);
}

}  // namespace

TEST(DroneCanGolden, GivenEveryGoldenCase_WhenEncodedAndDecoded_ThenFramesAndFieldsMatchPydronecan) {
  const auto& cases = golden().at("cases");
  ASSERT_EQ(cases.size(), 9U);
  std::size_t checked = 0;
  for (const auto& c : cases) {
    const auto type = c.at("type").get<std::string>();
    if (type == "uavcan.protocol.NodeStatus") {
      check_case<dc::NodeStatus>(c);
    } else if (type == "uavcan.equipment.ahrs.RawIMU") {
      check_case<dc::RawImu>(c);
    } else if (type == "uavcan.equipment.ahrs.Solution") {
      check_case<dc::AhrsSolution>(c);
    } else {
      ADD_FAILURE() << "unexpected type " << type;
      continue;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 9U);
}

TEST(DroneCanGolden, GivenCrcSection_WhenComputed_ThenCheckValueSeedsAndTransferCrcsMatch) {
  const auto& crc = golden().at("crc");
  const auto check_in = from_hex(crc.at("check").at("input_hex").get<std::string>());
  EXPECT_EQ(dc::crc16_add(dc::kCrcInit, check_in), 0x29B1);
  for (const auto& s : crc.at("type_seeds")) {
    EXPECT_EQ(dc::crc_seed(std::stoull(s.at("signature").get<std::string>(), nullptr, 16)),
              std::stoul(s.at("seed_hex").get<std::string>(), nullptr, 16));
  }
  const auto& examples = crc.at("transfer_crc_examples");
  ASSERT_FALSE(examples.empty());
  for (const auto& e : examples) {
    const auto seed = static_cast<std::uint16_t>(std::stoul(e.at("seed_hex").get<std::string>(), nullptr, 16));
    EXPECT_EQ(dc::crc16_add(seed, from_hex(e.at("payload_hex").get<std::string>())),
              std::stoul(e.at("crc_hex").get<std::string>(), nullptr, 16))
        << e.at("case");
  }
}

TEST(DroneCanGolden, GivenFloat16EncodeTable_WhenConverted_ThenRawAndSaturatedColumnsMatch) {
  const auto& rows = golden().at("float16").at("encode");
  ASSERT_GE(rows.size(), 29U);
  for (const auto& r : rows) {
    const auto bits = static_cast<std::uint32_t>(std::stoul(r.at("f32_hex").get<std::string>(), nullptr, 16));
    const float v = std::bit_cast<float>(bits);
    EXPECT_EQ(dc::f16_from_f32(v), std::stoul(r.at("f16_hex").get<std::string>(), nullptr, 16)) << r.at("label");
    EXPECT_EQ(dc::f16_from_f32_saturated(v),
              std::stoul(r.at("f16_hex_saturated_field").get<std::string>(), nullptr, 16))
        << r.at("label");
  }
}

TEST(DroneCanGolden, GivenFloat16DecodeTable_WhenWidened_ThenFloat32BitsMatch) {
  const auto& rows = golden().at("float16").at("decode");
  ASSERT_GE(rows.size(), 16U);
  for (const auto& r : rows) {
    const auto half = static_cast<std::uint16_t>(std::stoul(r.at("f16_hex").get<std::string>(), nullptr, 16));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(dc::f32_from_f16(half)),
              std::stoul(r.at("f32_hex").get<std::string>(), nullptr, 16))
        << r.at("f16_hex");
  }
}
