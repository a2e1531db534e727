// The extrinsics file saflip-calib lidar-camera writes, as saflip-fw reads it (rt_loop/camera):
// rigid 4 x 4 transforms only, the three transforms consistent, every refusal naming file, line
// and key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "saflip/camera/extrinsics_file.hpp"

namespace {

using saflip::camera::ExtrinsicsFile;
using saflip::camera::parse_extrinsics_file;

// The LiDAR 5 cm ahead, 15 cm up, pitched 10 deg; the camera body at (0.12, 0, -0.08) pitched
// 15 deg; T_camera_lidar = inverse(T_base_camera) * T_base_lidar (tests/fw/data/extrinsics.yaml).
constexpr const char* kCameraLidar =
    "T_camera_lidar: {rows: 4, cols: 4, data: [0, -1, 0, 0, -0.08715574275, 0, -0.9961946981, -0.2040456069, "
    "0.9961946981, 0, -0.08715574275, -0.1271431882, 0, 0, 0, 1]}\n";
constexpr const char* kBaseCamera =
    "T_base_camera: {rows: 4, cols: 4, data: [0, -0.2588190451, 0.9659258263, 0.12, -1, 0, 0, 0, 0, "
    "-0.9659258263, -0.2588190451, -0.08, 0, 0, 0, 1]}\n";
constexpr const char* kBaseLidar =
    "T_base_lidar: {rows: 4, cols: 4, data: [0.984807753, 0, 0.1736481777, 0.05, 0, 1, 0, 0, -0.1736481777, 0, "
    "0.984807753, 0.15, 0, 0, 0, 1]}\n";

std::string doc(const std::string& body) {
  return "version: 1\n" + body;
}

TEST(ExtrinsicsFile, GivenTheToolsOutputWithAMount_ThenAllThreeTransformsRead) {
  ExtrinsicsFile e;
  std::string error;
  ASSERT_TRUE(parse_extrinsics_file(doc(std::string(kCameraLidar) + kBaseCamera + kBaseLidar +
                                        "std_dev: {rotation_deg: [0.02, 0.02, 0.03]}\nrms_m: 0.01\n"),
                                    "e.yaml", e, error))
      << error;
  ASSERT_TRUE(e.has_T_base_lidar);
  ASSERT_TRUE(e.has_T_base_camera);
  EXPECT_NEAR(e.T_base_lidar.translation().x(), 0.05, 1e-12);
  EXPECT_NEAR(e.T_base_lidar.translation().z(), 0.15, 1e-12);
  // A point 10 m ahead of the LiDAR lands ahead of the camera: +z in OpenCV's optical frame.
  const Eigen::Vector3d p_camera = e.T_camera_lidar * Eigen::Vector3d(10, 0, 0);
  EXPECT_GT(p_camera.z(), 9.0);
}

TEST(ExtrinsicsFile, GivenOnlyTCameraLidar_ThenReadWithoutTheBaseTransforms) {
  ExtrinsicsFile e;
  std::string error;
  ASSERT_TRUE(parse_extrinsics_file(doc(kCameraLidar), "e.yaml", e, error)) << error;
  EXPECT_FALSE(e.has_T_base_lidar);
  EXPECT_FALSE(e.has_T_base_camera);
}

struct Bad {
  const char* what;
  std::string text;
  std::string needle;
};

class ExtrinsicsFileBad : public ::testing::TestWithParam<Bad> {};

TEST_P(ExtrinsicsFileBad, GivenABadFile_ThenRefusedNamingFileLineAndKey) {
  ExtrinsicsFile e;
  std::string error;
  EXPECT_FALSE(parse_extrinsics_file(GetParam().text, "e.yaml", e, error)) << GetParam().what;
  EXPECT_NE(error.find(GetParam().needle), std::string::npos) << GetParam().what << ": " << error;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ExtrinsicsFileBad,
    ::testing::Values(
        Bad{"no version", kCameraLidar, "e.yaml:1: key 'version': missing"},
        Bad{"no T_camera_lidar", "version: 1\nrms_m: 0.01\n", "e.yaml:1: key 'T_camera_lidar': missing"},
        Bad{"3 x 3", doc("T_camera_lidar: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"),
            "e.yaml:2: key 'T_camera_lidar.rows'"},
        Bad{"scaled",
            doc("T_camera_lidar: {rows: 4, cols: 4, data: [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1]}\n"),
            "e.yaml:2: key 'T_camera_lidar': expected a rigid transform"},
        Bad{"reflection",
            doc("T_camera_lidar: {rows: 4, cols: 4, data: [-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}\n"),
            "det +1"},
        Bad{"projective row",
            doc("T_camera_lidar: {rows: 4, cols: 4, data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]}\n"),
            "last row 0 0 0 1"},
        Bad{"not a number",
            doc("T_camera_lidar: {rows: 4, cols: 4, data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, x]}\n"),
            "T_camera_lidar.data[15]"},
        Bad{"base_lidar without base_camera", doc(std::string(kCameraLidar) + kBaseLidar),
            "e.yaml:1: key 'T_base_camera': missing"},
        Bad{"inconsistent",
            doc(std::string(kCameraLidar) + kBaseCamera +
                "T_base_lidar: {rows: 4, cols: 4, data: [1, 0, 0, 0.05, 0, 1, 0, 0, 0, 0, 1, 0.15, 0, 0, 0, 1]}\n"),
            "key 'T_base_lidar': expected T_base_camera * T_camera_lidar"},
        Bad{"unknown key", doc(std::string(kCameraLidar) + "T_lidar_camera: 1\n"), "e.yaml:3: key 'T_lidar_camera'"},
        Bad{"not a map", "[1, 2]\n", "expected the map saflip-calib lidar-camera writes"},
        Bad{"broken YAML", "version: 1\nT_camera_lidar: {rows: 4\n", "e.yaml"}));

TEST(ExtrinsicsFile, GivenNoFile_ThenRefusedNamingIt) {
  ExtrinsicsFile e;
  std::string error;
  EXPECT_FALSE(saflip::camera::read_extrinsics_file("/nonexistent/extrinsics.yaml", e, error));
  EXPECT_NE(error.find("/nonexistent/extrinsics.yaml: cannot open"), std::string::npos) << error;
}

}  // namespace
