// Sim missions may name a camera file instead of typing planner.hfov_deg / vfov_deg (issue 12):
// the planner then flies the raw image's FOV, through the distortion.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "saflip/camera/camera_file.hpp"
#include "saflip/sim/run/sim_mission.hpp"

namespace {

constexpr const char* kCamera = R"(image_width: 640
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [536.4626, 0, 342.3687, 0, 536.4149, 235.549, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [-0.27864, 0.06717, 0.001824, -0.000343, 0]}
)";

std::string demo_without_fov() {
  std::string y = saflip::sim::demo_mission_yaml();
  for (const std::string key : {"hfov_deg: 69.4, ", "vfov_deg: 45, "}) {
    const std::size_t at = y.find(key);
    EXPECT_NE(at, std::string::npos) << key;
    y.erase(at, key.size());
  }
  return y;
}

TEST(CameraMission, GivenACameraFile_WhenLoadingAMission_ThenThePlannerFliesTheRawFov) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/mission_cam.yaml") << kCamera;
  saflip::sim::SimMission m;
  std::string error;
  ASSERT_TRUE(saflip::sim::parse_sim_mission(demo_without_fov() + "camera: {file: mission_cam.yaml}\n", "m.yaml", dir,
                                             m, error))
      << error;
  EXPECT_NEAR(m.mission.params.view.hfov_rad * 180.0 / M_PI, 67.79, 0.02);
  EXPECT_NEAR(m.mission.params.view.vfov_rad * 180.0 / M_PI, 50.88, 0.02);
}

TEST(CameraMission, GivenACameraFileAndTypedFov_WhenLoading_ThenRefusedNamingTheKey) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/mission_cam.yaml") << kCamera;
  saflip::sim::SimMission m;
  std::string error;
  EXPECT_FALSE(saflip::sim::parse_sim_mission(saflip::sim::demo_mission_yaml() + "camera: {file: mission_cam.yaml}\n",
                                              "m.yaml", dir, m, error));
  EXPECT_NE(error.find("camera.file"), std::string::npos) << error;
  EXPECT_FALSE(
      saflip::sim::parse_sim_mission(demo_without_fov() + "camera: {file: missing.yaml}\n", "m.yaml", dir, m, error));
  EXPECT_NE(error.find("missing.yaml"), std::string::npos) << error;
}

}  // namespace
