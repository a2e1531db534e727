// Point-cloud readers for `saflip plan`: every supported encoding reads the same points, and every
// malformed file is a message naming the file, never a crash or garbage.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>

#include "cloud_files.hpp"
#include "saflip/sim/point_cloud_io.hpp"

namespace saflip {
namespace {

std::vector<Eigen::Vector3f> sample() {
  return {{1.5F, -2.25F, 3.0F}, {-4.0F, 5.5F, -6.125F}, {7.0F, 8.0F, std::numeric_limits<float>::quiet_NaN()}};
}

sim::PointCloud parse_ok(const std::string& bytes) {
  sim::PointCloud c;
  std::string error;
  const std::span<const std::uint8_t> b(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  const bool ok = sim::detect_cloud_format(b) == sim::CloudFormat::kPly ? sim::parse_ply(b, "f", c, error)
                                                                        : sim::parse_pcd(b, "f", c, error);
  EXPECT_TRUE(ok) << error;
  return c;
}

std::string parse_error(const std::string& bytes, bool ply) {
  sim::PointCloud c;
  std::string error;
  const std::span<const std::uint8_t> b(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  const bool ok = ply ? sim::parse_ply(b, "bad.file", c, error) : sim::parse_pcd(b, "bad.file", c, error);
  EXPECT_FALSE(ok);
  EXPECT_EQ(error.rfind("bad.file", 0), 0U) << error;
  return error;
}

std::string parse_error(const std::string& bytes) {
  return parse_error(bytes, true);
}

void expect_sample(const sim::PointCloud& c) {
  const auto s = sample();
  ASSERT_EQ(c.points.size(), s.size());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(c.points[i], s[i]) << i;
  }
  EXPECT_EQ(c.points[2].x(), 7.0F);
  EXPECT_TRUE(std::isnan(c.points[2].z()));
  EXPECT_EQ(c.non_finite, 1U);
}

TEST(PointCloudIo, GivenEachEncoding_WhenReading_ThenTheSamePointsInOrder) {
  expect_sample(parse_ok(test::ply_ascii(sample())));
  expect_sample(parse_ok(test::ply_binary(sample(), false)));
  expect_sample(parse_ok(test::ply_binary(sample(), true)));
  expect_sample(parse_ok(test::pcd_ascii(sample())));
  expect_sample(parse_ok(test::pcd_binary(sample())));
}

TEST(PointCloudIo, GivenAMeshPly_WhenReading_ThenOnlyTheVerticesAreKept) {
  const std::string mesh =
      "ply\r\nformat ascii 1.0\r\nelement material 1\r\nproperty list uchar int ids\r\nelement vertex 3\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nend_header\r\n2 9 9\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n";
  const sim::PointCloud c = parse_ok(mesh);
  ASSERT_EQ(c.points.size(), 3U);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(1, 0, 0));
}

TEST(PointCloudIo, GivenAnOrganisedPcd_WhenReading_ThenWidthAndHeightAreKept) {
  const std::string pcd =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nDATA ascii\n1 0 0\n2 0 0\n3 0 0\nnan nan "
      "nan\n";
  const sim::PointCloud c = parse_ok(pcd);
  EXPECT_EQ(c.width, 2U);
  EXPECT_EQ(c.height, 2U);
  EXPECT_EQ(c.points.size(), 4U);
  EXPECT_EQ(c.non_finite, 1U);
}

TEST(PointCloudIo, GivenMalformedPly_WhenReading_ThenTheMessageSaysWhat) {
  const std::string good = test::ply_binary(sample(), false);
  EXPECT_NE(parse_error(good.substr(0, good.size() - 3), true).find("ends early"), std::string::npos);
  std::string ascii = test::ply_ascii(sample());
  EXPECT_NE(parse_error(ascii.substr(0, ascii.rfind("7 7"))).find("truncated"), std::string::npos);
  EXPECT_NE(parse_error(
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", true)
                .find("no scalar property 'z'"),
            std::string::npos);
  EXPECT_NE(parse_error("plx\n", true).find("not a PLY file"), std::string::npos);
  EXPECT_NE(parse_error("ply\nformat binary_middle_endian 1.0\nend_header\n", true).find("unknown format"),
            std::string::npos);
  EXPECT_NE(parse_error(
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n", true)
                .find("no end_header"),
            std::string::npos);
  EXPECT_NE(parse_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n1 2 abc\n",
                        true)
                .find("got 'abc'"),
            std::string::npos);
  EXPECT_NE(parse_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n1 2 3 4\n",
                        true)
                .find("more than element 'vertex' has"),
            std::string::npos);
  EXPECT_NE(parse_error("ply\nformat ascii 1.0\nelement face 1\nend_header\n", true).find("no 'element vertex'"),
            std::string::npos);
  EXPECT_NE(parse_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", true)
                .find("unknown property type"),
            std::string::npos);
}

TEST(PointCloudIo, GivenAHeaderClaimingBillionsOfPoints_WhenReading_ThenRefusedWithoutAllocatingThem) {
  // 4e9 vertices of 12 bytes over an empty body: the reader must compare with the bytes present.
  EXPECT_NE(parse_error("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n",
                        true)
                .find("at most"),
            std::string::npos);
  EXPECT_NE(parse_error("ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\nabc",
                        true)
                .find("ends early"),
            std::string::npos);
  EXPECT_NE(
      parse_error("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nHEIGHT 1\nDATA binary\n", false)
          .find("truncated"),
      std::string::npos);
  // An element with no properties and a huge count takes no bytes and no time.
  const sim::PointCloud c = parse_ok(
      "ply\nformat binary_little_endian 1.0\nelement nothing 18000000000000000000\n"
      "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_TRUE(c.points.empty());
}

TEST(PointCloudIo, GivenMalformedPcd_WhenReading_ThenTheMessageSaysWhat) {
  const std::string head = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n";
  EXPECT_NE(parse_error(head, false).find("no DATA"), std::string::npos);
  EXPECT_NE(parse_error(head + "DATA binary_compressed\n", false).find("expected ascii or binary"), std::string::npos);
  EXPECT_NE(parse_error(head + "POINTS 3\nDATA ascii\n1 2 3\n", false).find("WIDTH x HEIGHT"), std::string::npos);
  EXPECT_NE(parse_error(head + "DATA ascii\n1 2 3\n", false).find("truncated"), std::string::npos);
  EXPECT_NE(parse_error(head + "DATA ascii\n1 2 3\n1 2\n", false).find("expected 3 values, got 2"), std::string::npos);
  EXPECT_NE(parse_error(head + "DATA ascii\n1 2 3\n1 2 z\n", false).find("got 'z'"), std::string::npos);
  EXPECT_NE(parse_error(head + "DATA binary\n" + std::string(20, '\0'), false).find("truncated"), std::string::npos);
  EXPECT_NE(parse_error("VERSION .7\nFIELDS x y w\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", false)
                .find("no single-valued field 'z'"),
            std::string::npos);
  EXPECT_NE(parse_error("VERSION .7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", false)
                .find("one value per field"),
            std::string::npos);
  EXPECT_NE(parse_error("VERSION .7\nFIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", false)
                .find("F needs 4 or 8"),
            std::string::npos);
  EXPECT_NE(parse_error("VERSION .7\nFIELDS x y z\nCOLOUR 1\n", false).find("unknown header keyword"),
            std::string::npos);
}

TEST(PointCloudIo, GivenFiles_WhenReadingByPath_ThenFormatComesFromTheContent) {
  const test::TempDir dir;
  const std::string ply = dir.file("cloud.dat");
  test::write_bytes(ply, test::pcd_binary(sample()));  // a PCD with a misleading name
  sim::PointCloud c;
  std::string error;
  ASSERT_TRUE(sim::read_point_cloud(ply, c, error)) << error;
  expect_sample(c);
  test::write_bytes(dir.file("x.ply"), "hello\n");
  EXPECT_FALSE(sim::read_point_cloud(dir.file("x.ply"), c, error));
  EXPECT_NE(error.find("not a point cloud"), std::string::npos) << error;
  EXPECT_FALSE(sim::read_point_cloud(dir.file("missing.ply"), c, error));
  EXPECT_EQ(error, dir.file("missing.ply") + ": cannot open the file");
}

}  // namespace
}  // namespace saflip
