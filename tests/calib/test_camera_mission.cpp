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
  // Rendering uses the same lens: distortion and all, the pixel origin moved to the renderer's.
  ASSERT_TRUE(m.sim.camera.has_value());
  EXPECT_EQ(m.sim.camera->width, 640);
  EXPECT_EQ(m.sim.camera->model, saflip::sim::DistortionModel::kRadTan);
  EXPECT_DOUBLE_EQ(m.sim.camera->cx, 342.3687 + 0.5);
  EXPECT_DOUBLE_EQ(m.sim.camera->d[0], -0.27864);
  // The renderer projects as the camera file's model does, half a pixel over (its origin is the
  // top-left pixel's corner), across the image out to its corners.
  saflip::camera::CameraFile file;
  ASSERT_TRUE(saflip::camera::parse_camera_file(kCamera, "cam.yaml", file, error)) << error;
  const auto& k = file.intrinsics;
  const std::array<double, 4> kk{k.fx, k.fy, k.cx, k.cy};
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.55, 0.42, 1),
                                   Eigen::Vector3d(-0.6, 0.1, 1), Eigen::Vector3d(0.3, -0.45, 1)}) {
    double u = 0.0;
    double v = 0.0;
    ASSERT_TRUE(saflip::camera::project(k.model, kk.data(), k.dist.data(), p.data(), u, v));
    const Eigen::Vector2d uv = m.sim.camera->project(p);
    EXPECT_NEAR(uv.x(), u + 0.5, 1e-9) << p.transpose();
    EXPECT_NEAR(uv.y(), v + 0.5, 1e-9) << p.transpose();
  }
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

// The demo mission with its lidar line replaced.
std::string demo_with_lidar(const std::string& lidar_line) {
  std::string y = saflip::sim::demo_mission_yaml();
  const std::size_t at = y.find("\nlidar:");
  EXPECT_NE(at, std::string::npos);
  const std::size_t end = y.find('\n', at + 1);
  return y.replace(at + 1, end - at - 1, lidar_line);
}

TEST(CameraMission, GivenAnExtrinsicsFile_WhenLoadingAMission_ThenTheLidarMountIsItsTBaseLidar) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/mission_ext.yaml")
      << "version: 1\n"
         "T_camera_lidar: {rows: 4, cols: 4, data: [0, -1, 0, 0, -0.08715574275, 0, -0.9961946981, -0.2040456069, "
         "0.9961946981, 0, -0.08715574275, -0.1271431882, 0, 0, 0, 1]}\n"
         "T_base_camera: {rows: 4, cols: 4, data: [0, -0.2588190451, 0.9659258263, 0.12, -1, 0, 0, 0, 0, "
         "-0.9659258263, -0.2588190451, -0.08, 0, 0, 0, 1]}\n"
         "T_base_lidar: {rows: 4, cols: 4, data: [0.984807753, 0, 0.1736481777, 0.05, 0, 1, 0, 0, -0.1736481777, 0, "
         "0.984807753, 0.15, 0, 0, 0, 1]}\n";
  saflip::sim::SimMission m;
  std::string error;
  ASSERT_TRUE(saflip::sim::parse_sim_mission(demo_with_lidar("lidar: {extrinsics_file: mission_ext.yaml}"), "m.yaml",
                                             dir, m, error))
      << error;
  EXPECT_NEAR(m.lidar.mount_m.x(), 0.05, 1e-9);
  EXPECT_NEAR(m.lidar.mount_m.z(), 0.15, 1e-9);
  EXPECT_NEAR(m.lidar.mount_rpy_rad.y() * 180.0 / M_PI, 10.0, 1e-6);
  EXPECT_NEAR(m.lidar.mount_rpy_rad.x(), 0.0, 1e-9);
  EXPECT_NEAR(m.lidar.mount_rpy_rad.z(), 0.0, 1e-9);
  EXPECT_FALSE(saflip::sim::parse_sim_mission(
      demo_with_lidar("lidar: {extrinsics_file: mission_ext.yaml, mount_m: [0, 0, 0]}"), "m.yaml", dir, m, error));
  EXPECT_NE(error.find("lidar.extrinsics_file"), std::string::npos) << error;
}

}  // namespace
