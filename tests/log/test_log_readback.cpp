// flight.mcap read back with the official MCAP reader (@mcap/core, installed from the npm
// registry by the test fixture): both its stream reader (CRCs validated) and its indexed reader
// must accept the file and find every channel, schema and message the simulator wrote.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "log_fixture.hpp"
#include "node_reader.hpp"

namespace saflip::rt::log {
namespace {

test::RunResult run_reader(const std::string& mcap) {
  return test::run_node_reader(SAFLIP_MCAP_READER_SCRIPT, mcap);
}

std::string temp_file(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(McapReadBack, GivenASimulatedFlightLogWhenReadByTheOfficialReaderThenChannelsSchemasAndCountsMatch) {
  const std::string path = temp_file("saflip_test_readback.mcap");
  std::string error;
  const test::ExpectedCounts n;
  ASSERT_TRUE(test::write_sample_flight(path, error, n)) << error;
  const test::RunResult r = run_reader(path);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);

  const std::map<std::string, std::string> expected_schema = {
      {"/vehicle/pose", "foxglove.PoseInFrame"},      {"/vehicle/pose_estimate", "foxglove.PoseInFrame"},
      {"/planner/reference", "foxglove.PoseInFrame"}, {"/planner/horizon", "foxglove.PosesInFrame"},
      {"/lidar/points", "foxglove.PointCloud"},       {"/mission/landmarks", "foxglove.SceneUpdate"},
      {"/mission/captures", "foxglove.SceneUpdate"},  {"/mission/events", "foxglove.Log"}};
  std::map<std::string, std::string> found;
  for (const auto& ch : j["channels"]) {
    EXPECT_EQ(ch["messageEncoding"], "json");
    EXPECT_EQ(ch["schemaEncoding"], "jsonschema");
    EXPECT_EQ(ch["schemaTitle"], ch["schemaName"]);
    found[ch["topic"].get<std::string>()] = ch["schemaName"].get<std::string>();
  }
  EXPECT_EQ(found, expected_schema);

  const auto& c = j["counts"];
  EXPECT_EQ(c["/vehicle/pose"], n.poses);
  EXPECT_EQ(c["/vehicle/pose_estimate"], n.estimates);
  EXPECT_EQ(c["/planner/reference"], n.references);
  EXPECT_EQ(c["/planner/horizon"], n.horizons);
  EXPECT_EQ(c["/lidar/points"], n.scans);
  EXPECT_EQ(c["/mission/landmarks"], n.landmarks);
  EXPECT_EQ(c["/mission/captures"], n.captures);
  EXPECT_EQ(c["/mission/events"], n.events);
  EXPECT_EQ(j["streamMessages"], n.total());
  EXPECT_EQ(j["statistics"]["messageCount"], n.total());
  EXPECT_EQ(j["statistics"]["channelCount"], 8);
  EXPECT_GT(j["chunkCount"].get<int>(), 1);
  EXPECT_EQ(j["statistics"]["chunkCount"], j["chunkCount"]);
  EXPECT_TRUE(j["ordered"].get<bool>());

  // Decoded content: the first pose, the horizon's length, the cloud's point count, the labels.
  const auto& first = j["first"];
  EXPECT_DOUBLE_EQ(first["/vehicle/pose"]["pose"]["position"]["y"].get<double>(), -20.0);
  EXPECT_EQ(first["/vehicle/pose"]["frame_id"], "map");
  EXPECT_EQ(first["/planner/horizon"]["poses"].size(), 5U);
  EXPECT_EQ(first["/lidar/points"]["data"].get<std::string>().size(), 100U * 12U / 3U * 4U);  // 100 finite points
  EXPECT_EQ(first["/mission/landmarks"]["entities"].size(), 3U);
  EXPECT_EQ(first["/mission/landmarks"]["entities"][1]["id"], "W2");
  EXPECT_EQ(first["/mission/events"]["message"], "IDLE -> TRANSIT: test");
  std::filesystem::remove(path);
}

TEST(McapReadBack, GivenATruncatedFileWhenReadByTheOfficialReaderThenItIsRejected) {
  const std::string path = temp_file("saflip_test_truncated.mcap");
  std::string error;
  ASSERT_TRUE(test::write_sample_flight(path, error)) << error;
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 20);  // footer cut off
  const test::RunResult r = run_reader(path);
  EXPECT_NE(r.status, 0) << r.out;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace saflip::rt::log
