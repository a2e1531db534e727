// saflip-calib lidar-camera on pairs from `saflip sim calib-data` (known truth): accuracy, the
// refusal of degenerate poses, and exit code 2 naming the file for each bad input (issue 12).
// The 20-seed consistency run is DISABLED_ here (minutes under sanitizers); run it with
//   build/release/tests/calib/test_lidar_camera --gtest_also_run_disabled_tests --gtest_filter='*TwentySeeds*'
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "saflip/camera/extrinsics_file.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;
};

Result run(const std::string& cmd_line) {
  Result r;
  FILE* p = popen((cmd_line + " 2>&1").c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) {
    r.out.append(buf.data(), n);
  }
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string work(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "saflip_lidar_camera" / name;
  return dir.string();
}

Result sim_data(const std::string& dir, const std::string& extra) {
  fs::remove_all(dir);
  return run(std::string(SAFLIP_CLI) + " sim calib-data --output " + dir + " " + extra);
}

Result lidar_camera(const std::string& dir, const std::string& out) {
  return run(std::string(SAFLIP_CALIB_CLI) + " lidar-camera --intrinsics " + dir + "/camera.yaml --board 8x6 " +
             "--square-m 0.1 --pairs " + dir + " --output " + out);
}

Eigen::Matrix4d matrix(const YAML::Node& n) {
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) {
    T(i / 4, i % 4) = n["data"][i].as<double>();
  }
  return T;
}

struct Errors {
  Eigen::Vector3d rot_deg;  // rotation vector of R_est R_true^T, degrees
  Eigen::Vector3d trans_m;
  Eigen::Vector3d rot_std_deg;
  Eigen::Vector3d trans_std_m;
};

Errors compare(const std::string& dir, const std::string& out) {
  const YAML::Node truth = YAML::LoadFile(dir + "/truth.yaml");
  const YAML::Node est = YAML::LoadFile(out);
  const Eigen::Matrix4d Tt = matrix(truth["T_camera_lidar"]);
  const Eigen::Matrix4d Te = matrix(est["T_camera_lidar"]);
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(Te.topLeftCorner<3, 3>() * Tt.topLeftCorner<3, 3>().transpose()));
  Errors e;
  e.rot_deg = aa.angle() * aa.axis() * 180.0 / M_PI;
  e.trans_m = Te.topRightCorner<3, 1>() - Tt.topRightCorner<3, 1>();
  for (int i = 0; i < 3; ++i) {
    e.rot_std_deg(i) = est["std_dev"]["rotation_deg"][i].as<double>();
    e.trans_std_m(i) = est["std_dev"]["translation_m"][i].as<double>();
  }
  return e;
}

TEST(LidarCamera, GivenTwelveSimulatedPoses_WhenCalibrated_ThenWithinAThirdOfADegreeAndOneCentimetre) {
  const std::string dir = work("seed1");
  const Result g = sim_data(dir, "--poses 12 --seed 1");
  ASSERT_EQ(g.code, 0) << g.out;
  const std::string out = work("seed1.yaml");
  const Result r = lidar_camera(dir, out);
  ASSERT_EQ(r.code, 0) << r.out;
  const Errors e = compare(dir, out);
  std::printf("seed 1: rotation error %.3f deg, translation error %.4f m; reported 1 sigma %.3f deg, %.4f m\n",
              e.rot_deg.norm(), e.trans_m.norm(), e.rot_std_deg.norm(), e.trans_std_m.norm());
  EXPECT_LT(e.rot_deg.norm(), 0.3);
  EXPECT_LT(e.trans_m.norm(), 0.01);
  const YAML::Node est = YAML::LoadFile(out);
  EXPECT_EQ(est["pairs"].size(), 12U);
  EXPECT_EQ(est["T_camera_lidar"]["rows"].as<int>(), 4);
  // What the firmware reads back (rt_loop/camera) is what the tool wrote.
  saflip::camera::ExtrinsicsFile read;
  std::string error;
  ASSERT_TRUE(saflip::camera::read_extrinsics_file(out, read, error)) << error;
  EXPECT_TRUE(read.T_camera_lidar.matrix().isApprox(matrix(est["T_camera_lidar"]), 1e-9));
  EXPECT_FALSE(read.has_T_base_lidar);
}

TEST(LidarCamera, GivenParallelBoards_WhenCalibrated_ThenRefusedAsDegenerate) {
  const std::string dir = work("parallel");
  ASSERT_EQ(sim_data(dir, "--poses 5 --seed 3 --fixed-attitude").code, 0);
  const Result r = lidar_camera(dir, work("parallel.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("non-parallel"), std::string::npos) << r.out;
}

TEST(LidarCamera, GivenTwoPoses_WhenCalibrated_ThenRefusedForFewerThanThree) {
  const std::string dir = work("two");
  ASSERT_EQ(sim_data(dir, "--poses 2 --seed 4").code, 0);
  const Result r = lidar_camera(dir, work("two.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("fewer than three"), std::string::npos) << r.out;
}

TEST(LidarCamera, GivenBadPairs_WhenCalibrated_ThenExitTwoNamingTheFile) {
  const std::string dir = work("bad");
  ASSERT_EQ(sim_data(dir, "--poses 3 --seed 5").code, 0);
  // A scan with no plane of the board's size.
  {
    std::ofstream pcd(dir + "/pose01.pcd");
    pcd << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 200\nHEIGHT 1\nPOINTS 200\nDATA "
           "ascii\n";
    unsigned s = 1;
    for (int i = 0; i < 200; ++i) {
      s = s * 1103515245U + 12345U;
      const double x = 1.0 + (s % 1000) * 0.004;
      s = s * 1103515245U + 12345U;
      const double y = -2.0 + (s % 1000) * 0.004;
      s = s * 1103515245U + 12345U;
      const double z = -1.0 + (s % 1000) * 0.002;
      pcd << x << " " << y << " " << z << "\n";
    }
  }
  Result r = lidar_camera(dir, work("bad.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(dir + "/pose01.pcd"), std::string::npos) << r.out;
  // A mismatched pair: an image without its scan.
  fs::remove(dir + "/pose01.pcd");
  r = lidar_camera(dir, work("bad.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(dir + "/pose01.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mismatched"), std::string::npos) << r.out;
  // No board in any image: the wrong board size.
  fs::remove(dir + "/pose01.png");
  r = run(std::string(SAFLIP_CALIB_CLI) + " lidar-camera --intrinsics " + dir + "/camera.yaml --board 7x5 --pairs " +
          dir + " --output " + work("bad.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("7x5 board"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(dir + "/pose00.png"), std::string::npos) << r.out;
  // A missing camera file.
  r = run(std::string(SAFLIP_CALIB_CLI) + " lidar-camera --intrinsics " + dir + "/none.yaml --pairs " + dir +
          " --output " + work("bad.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(dir + "/none.yaml"), std::string::npos) << r.out;
}

TEST(LidarCamera, DISABLED_GivenTwentySeeds_WhenCalibrated_ThenErrorsMeetTheBarAndMatchTheReportedSigma) {
  Eigen::Vector3d sq_rot = Eigen::Vector3d::Zero();
  Eigen::Vector3d sq_t = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_rot_std = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_t_std = Eigen::Vector3d::Zero();
  double worst_rot = 0.0;
  double worst_t = 0.0;
  const int seeds = 20;
  for (int s = 1; s <= seeds; ++s) {
    const std::string dir = work("seeds/" + std::to_string(s));
    ASSERT_EQ(sim_data(dir, "--poses 12 --seed " + std::to_string(s)).code, 0);
    const std::string out = dir + ".yaml";
    const Result r = lidar_camera(dir, out);
    ASSERT_EQ(r.code, 0) << r.out;
    const Errors e = compare(dir, out);
    sq_rot += e.rot_deg.cwiseAbs2();
    sq_t += e.trans_m.cwiseAbs2();
    sum_rot_std += e.rot_std_deg;
    sum_t_std += e.trans_std_m;
    worst_rot = std::max(worst_rot, e.rot_deg.norm());
    worst_t = std::max(worst_t, e.trans_m.norm());
    std::printf("seed %2d: rotation %.3f deg, translation %.4f m\n", s, e.rot_deg.norm(), e.trans_m.norm());
  }
  const Eigen::Vector3d rmse_rot = (sq_rot / seeds).cwiseSqrt();
  const Eigen::Vector3d rmse_t = (sq_t / seeds).cwiseSqrt();
  const Eigen::Vector3d mean_rot_std = sum_rot_std / seeds;
  const Eigen::Vector3d mean_t_std = sum_t_std / seeds;
  std::printf("worst: %.3f deg, %.4f m\n", worst_rot, worst_t);
  for (int i = 0; i < 3; ++i) {
    std::printf("axis %d: rotation RMSE %.4f deg vs reported %.4f; translation RMSE %.5f m vs reported %.5f\n", i,
                rmse_rot(i), mean_rot_std(i), rmse_t(i), mean_t_std(i));
    // Consistent: the reported sigma within a factor of 2.5 of the real scatter either way.
    EXPECT_LT(rmse_rot(i), 2.5 * mean_rot_std(i));
    EXPECT_GT(rmse_rot(i), mean_rot_std(i) / 2.5);
    EXPECT_LT(rmse_t(i), 2.5 * mean_t_std(i));
    EXPECT_GT(rmse_t(i), mean_t_std(i) / 2.5);
  }
  EXPECT_LT(worst_rot, 0.3);
  EXPECT_LT(worst_t, 0.01);
}

}  // namespace
