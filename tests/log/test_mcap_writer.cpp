// MCAP writer and Foxglove JSON: CRC and base64 against published check values, the schemas'
// shape, and the file's structure walked record by record (magic, Header, chunks with their
// CRCs, Data End CRC, summary offsets, footer CRC).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "log_fixture.hpp"
#include "saflip/rt/log/foxglove.hpp"
#include "saflip/rt/log/mcap_writer.hpp"

namespace saflip::rt::log {
namespace {

std::uint64_t le(const std::vector<std::uint8_t>& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) {
    v = (v << 8U) | b.at(at + static_cast<std::size_t>(i));
  }
  return v;
}

std::vector<std::uint8_t> read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::string temp_file(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(Crc32, GivenTheStandardCheckStringThenTheCrcIsCbf43926) {
  const std::string s = "123456789";
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  EXPECT_EQ(crc32_update(0, bytes), 0xCBF43926U);
  // Continuing a CRC equals one pass over the concatenation.
  EXPECT_EQ(crc32_update(crc32_update(0, bytes.first(4)), bytes.subspan(4)), 0xCBF43926U);
}

TEST(Base64, GivenTheRfc4648TestVectorsThenTheEncodingsMatch) {
  const std::map<std::string, std::string> vectors = {{"", ""},
                                                      {"f", "Zg=="},
                                                      {"fo", "Zm8="},
                                                      {"foo", "Zm9v"},
                                                      {"foob", "Zm9vYg=="},
                                                      {"fooba", "Zm9vYmE="},
                                                      {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : vectors) {
    EXPECT_EQ(foxglove::base64({reinterpret_cast<const std::uint8_t*>(in.data()), in.size()}), out) << in;
  }
}

TEST(FoxgloveSchemas, GivenEverySchemaThenItIsJsonTitledByItsNameAndBytesAreBase64) {
  using foxglove::Schema;
  for (Schema s :
       {Schema::kPoseInFrame, Schema::kPosesInFrame, Schema::kPointCloud, Schema::kSceneUpdate, Schema::kLog}) {
    const auto j = nlohmann::json::parse(foxglove::schema_text(s));
    EXPECT_EQ(j["title"], foxglove::schema_name(s));
    EXPECT_EQ(j["type"], "object");
  }
  const auto cloud = nlohmann::json::parse(foxglove::schema_text(Schema::kPointCloud));
  EXPECT_EQ(cloud["properties"]["data"]["contentEncoding"], "base64");
  const auto scene = nlohmann::json::parse(foxglove::schema_text(Schema::kSceneUpdate));
  EXPECT_EQ(scene["properties"]["entities"]["items"]["properties"]["spheres"]["items"]["title"],
            "foxglove.SpherePrimitive");
}

TEST(FoxgloveMessages, GivenAPointCloudWithNoReturnsThenOnlyFinitePointsArePackedAsFloat32) {
  const std::vector<Eigen::Vector3f> pts = {{1, 2, 3}, {std::nanf(""), 0, 0}, {4, 5, 6}};
  const auto j = foxglove::point_cloud(1'500'000'000, "map", pts);
  EXPECT_EQ(j["timestamp"]["sec"], 1);
  EXPECT_EQ(j["timestamp"]["nsec"], 500'000'000);
  EXPECT_EQ(j["point_stride"], 12);
  EXPECT_EQ(j["data"].get<std::string>().size(), 32U);  // 24 bytes -> 32 base64 characters
  float first[3];
  const float expected[3] = {1, 2, 3};
  std::memcpy(first, expected, sizeof first);
  EXPECT_EQ(j["data"].get<std::string>().substr(0, 16),
            foxglove::base64({reinterpret_cast<const std::uint8_t*>(first), 12}));
}

TEST(McapWriter, GivenASampleFlightWhenWalkedRecordByRecordThenEveryLengthAndCrcIsConsistent) {
  const std::string path = temp_file("saflip_test_walk.mcap");
  std::string error;
  const test::ExpectedCounts n;
  ASSERT_TRUE(test::write_sample_flight(path, error, n)) << error;
  const auto b = read_all(path);
  const std::uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
  ASSERT_GT(b.size(), 16U);
  ASSERT_EQ(std::memcmp(b.data(), magic, 8), 0);
  ASSERT_EQ(std::memcmp(b.data() + b.size() - 8, magic, 8), 0);
  std::map<int, int> ops;
  std::size_t at = 8;
  std::size_t data_end_at = 0;
  std::uint64_t messages_in_chunks = 0;
  while (at < b.size() - 8) {
    const int op = b[at];
    const std::uint64_t len = le(b, at + 1, 8);
    ASSERT_LE(at + 9 + len, b.size() - 8) << "record at " << at;
    ++ops[op];
    if (op == 0x06) {  // chunk: records CRC, and the messages inside
      const std::size_t body = at + 9;
      const std::uint64_t size = le(b, body + 16, 8);
      const auto crc = static_cast<std::uint32_t>(le(b, body + 24, 4));
      const std::uint64_t comp_len = le(b, body + 28, 4);
      const std::size_t records = body + 32 + comp_len + 8;
      EXPECT_EQ(le(b, body + 32 + comp_len, 8), size);
      EXPECT_EQ(crc32_update(0, {b.data() + records, size}), crc);
      for (std::size_t r = records; r < records + size; r += 9 + le(b, r + 1, 8)) {
        messages_in_chunks += b[r] == 0x05 ? 1U : 0U;
      }
    }
    if (op == 0x0F) {
      data_end_at = at;
      EXPECT_EQ(le(b, at + 9, 4), crc32_update(0, {b.data(), at}));
    }
    if (op == 0x02) {
      const std::uint64_t summary_start = le(b, at + 9, 8);
      EXPECT_GT(summary_start, data_end_at);
      EXPECT_EQ(le(b, at + 25, 4), crc32_update(0, {b.data() + summary_start, at + 25 - summary_start}));
    }
    at += 9 + len;
  }
  EXPECT_EQ(at, b.size() - 8);
  EXPECT_EQ(ops[0x01], 1);
  EXPECT_EQ(ops[0x02], 1);
  EXPECT_EQ(ops[0x0F], 1);
  EXPECT_EQ(ops[0x0B], 1);
  EXPECT_EQ(ops[0x05], 0);  // every message is inside a chunk
  EXPECT_EQ(messages_in_chunks, static_cast<std::uint64_t>(n.total()));
  EXPECT_EQ(ops[0x03], 5);  // schemas: once in the summary (the chunk copies are inside chunks)
  EXPECT_EQ(ops[0x04], 8);
  EXPECT_EQ(ops[0x08], ops[0x06]);  // one chunk index per chunk
  std::filesystem::remove(path);
}

TEST(McapWriter, GivenAClosedOrUnopenedWriterThenMessagesAreRefusedAndCounted) {
  McapWriter w;
  EXPECT_EQ(w.add_schema("s", "jsonschema", "{}"), 0);
  EXPECT_FALSE(w.write(0, 1, 1, "{}"));
  EXPECT_EQ(w.refused_messages(), 1U);
  std::string error;
  EXPECT_FALSE(w.open("/nonexistent/dir/x.mcap", error));
  EXPECT_NE(error.find("/nonexistent/dir/x.mcap"), std::string::npos);
  const std::string path = temp_file("saflip_test_refuse.mcap");
  ASSERT_TRUE(w.open(path, error)) << error;
  const std::uint16_t s = w.add_schema("s", "jsonschema", "{}");
  const std::uint16_t c = w.add_channel(s, "/t", "json");
  EXPECT_EQ(w.add_channel(99, "/bad", "json"), 0xFFFF);
  EXPECT_FALSE(w.write(static_cast<std::uint16_t>(c + 1), 1, 1, "{}"));
  EXPECT_TRUE(w.write(c, 1, 1, "{}"));
  ASSERT_TRUE(w.close(error)) << error;
  EXPECT_FALSE(w.write(c, 2, 2, "{}"));
  EXPECT_EQ(w.message_count(), 1U);
  std::filesystem::remove(path);
}

TEST(McapWriter, GivenMessagesSpanningMoreThanTheChunkDurationThenEachChunkHoldsAtMostThatMuchLogTime) {
  const std::string path = temp_file("saflip_test_duration.mcap");
  McapWriter w;
  McapWriter::Options options;
  options.chunk_size = 1U << 30U;           // never by size
  options.chunk_duration_ns = 100'000'000;  // 100 ms
  std::string error;
  ASSERT_TRUE(w.open(path, options, error)) << error;
  const std::uint16_t c = w.add_channel(w.add_schema("s", "jsonschema", "{}"), "/t", "json");
  for (std::uint64_t i = 0; i < 50; ++i) {  // 10 ms apart: 0.49 s of log time
    ASSERT_TRUE(w.write(c, i * 10'000'000, i * 10'000'000, "{}"));
  }
  // A chunk closes at the message that makes it span 100 ms: 11 messages each, 4 complete.
  EXPECT_EQ(w.chunk_count(), 4U);
  ASSERT_TRUE(w.flush());  // the open chunk (6 messages) goes out now, not at close
  EXPECT_EQ(w.chunk_count(), 5U);
  EXPECT_TRUE(w.flush());  // nothing open: no empty chunk
  EXPECT_EQ(w.chunk_count(), 5U);
  ASSERT_TRUE(w.close(error)) << error;
  EXPECT_FALSE(w.flush());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace saflip::rt::log
