// The codec against frames node-mavlink made (../shared/data/mavlink/golden.json): every case's
// fields encode to exactly its bytes (payload truncation included) and its bytes decode back to
// exactly its fields and header.
#include <gtest/gtest.h>

#include "golden_json.hpp"
#include "saflip/mavlink/fields.hpp"
#include "saflip/mavlink/frame.hpp"

namespace mv = saflip::drivers::mavlink;
namespace g = saflip::test::mavlink;
using nlohmann::json;

namespace {

class MavlinkGolden : public ::testing::Test {
 protected:
  void SetUp() override { golden_ = g::load_golden(); }
  json golden_;
};

}  // namespace

TEST_F(MavlinkGolden, GivenTheGoldenFile_WhenRead_ThenItHoldsThirteenCasesOfElevenMessagesTheCodecKnows) {
  ASSERT_EQ(golden_["cases"].size(), 13U);
  ASSERT_EQ(golden_["crc_extra"].size(), 11U);
  for (const auto& [id, extra] : golden_["crc_extra"].items()) {
    const mv::MessageInfo* info = mv::message_info(static_cast<std::uint32_t>(std::stoul(id)));
    ASSERT_NE(info, nullptr) << id;
    EXPECT_EQ(info->crc_extra, extra.get<int>()) << info->name;
  }
}

TEST_F(MavlinkGolden, GivenEachCasesFields_WhenEncoded_ThenTheFrameIsByteForByteTheGoldenFrame) {
  for (const json& c : golden_["cases"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    const auto msgid = c["msgid"].get<std::uint32_t>();
    const mv::MessageInfo* info = mv::message_info(msgid);
    ASSERT_NE(info, nullptr);
    EXPECT_EQ(std::string(info->name), c["msgname"].get<std::string>());
    mv::FrameWriter w(c["sysid"].get<std::uint8_t>(), c["compid"].get<std::uint8_t>());
    w.set_next_seq(c["seq"].get<std::uint8_t>());
    mv::FrameBuffer buf{};
    std::size_t n = 0;
    std::size_t fields_set = 0;
    ASSERT_TRUE(mv::with_message_type(msgid, [&](auto& m) {
      mv::for_each_field(m, [&](const char* name, auto& field) {
        ASSERT_TRUE(c["fields"].contains(name)) << name;
        ASSERT_TRUE(g::set_field(field, c["fields"][name])) << name;
        ++fields_set;
      });
      n = w.write(m, buf);
    }));
    EXPECT_EQ(fields_set, c["fields"].size());  // every golden field is one the codec has
    EXPECT_EQ(g::to_hex(buf.data(), n), c["frame_hex"].get<std::string>());
  }
}

TEST_F(MavlinkGolden, GivenEachGoldenFrame_WhenParsed_ThenTheHeaderAndEveryFieldAreTheGoldenValues) {
  for (const json& c : golden_["cases"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    const auto bytes = g::from_hex(c["frame_hex"].get<std::string>());
    mv::Parser p;
    mv::Frame f;
    std::span<const std::uint8_t> in(bytes);
    ASSERT_EQ(p.parse(in, f), mv::ParseEvent::kFrame);
    EXPECT_TRUE(in.empty());
    EXPECT_EQ(p.parse(in, f), mv::ParseEvent::kNeedMore);
    EXPECT_EQ(f.msgid, c["msgid"].get<std::uint32_t>());
    EXPECT_EQ(f.sysid, c["sysid"].get<int>());
    EXPECT_EQ(f.compid, c["compid"].get<int>());
    EXPECT_EQ(f.seq, c["seq"].get<int>());
    EXPECT_EQ(f.len + 12U, bytes.size());
    EXPECT_FALSE(f.is_signed);
    std::size_t fields_checked = 0;
    ASSERT_TRUE(mv::visit_frame(f, [&](const auto& m) {
      mv::for_each_field(m, [&](const char* name, const auto& field) {
        ASSERT_TRUE(c["fields"].contains(name)) << name;
        EXPECT_TRUE(g::field_equals(field, c["fields"][name])) << name;
        ++fields_checked;
      });
    }));
    EXPECT_EQ(fields_checked, c["fields"].size());
    EXPECT_EQ(p.counters().frames, 1U);
    EXPECT_EQ(p.counters().dropped_total(), 0U);
  }
}

TEST_F(MavlinkGolden, GivenEveryGoldenFrameInOneDatagram_WhenParsed_ThenAllThirteenComeOutInOrder) {
  std::vector<std::uint8_t> all;
  std::vector<std::uint32_t> ids;
  for (const json& c : golden_["cases"]) {
    const auto b = g::from_hex(c["frame_hex"].get<std::string>());
    all.insert(all.end(), b.begin(), b.end());
    ids.push_back(c["msgid"].get<std::uint32_t>());
  }
  mv::Parser p;
  mv::Frame f;
  std::span<const std::uint8_t> in(all);
  std::vector<std::uint32_t> got;
  while (p.parse(in, f) != mv::ParseEvent::kNeedMore) {
    got.push_back(f.msgid);
  }
  EXPECT_FALSE(p.end_of_datagram());
  EXPECT_EQ(got, ids);
  EXPECT_EQ(p.counters().bytes, all.size());
}
