// `saflip sim calib-data` promises pairs whose detected corners scatter about corner_noise_px
// (issue 12's synthetic set: 0.2 px). Measured against the truth: each detected corner's distance
// from the true corner projected through the true camera and the true board pose.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "saflip/calib/corners.hpp"
#include "saflip/camera/camera_model.hpp"
#include "saflip/sim/calib_data/calib_pairs.hpp"

namespace {

namespace fs = std::filesystem;

Eigen::Matrix4d matrix(const YAML::Node& n) {
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) {
    T(i / 4, i % 4) = n["data"][i].as<double>();
  }
  return T;
}

// Each pose's RMS over its detected corners, in pixels, for one generated set.
std::vector<double> corner_rms_px(std::uint64_t seed, double corner_noise_px) {
  saflip::sim::CalibDataOptions opt;
  opt.output_dir = (fs::path(::testing::TempDir()) / ("saflip_calib_noise_" + std::to_string(seed))).string();
  fs::remove_all(opt.output_dir);
  opt.poses = 4;
  opt.seed = seed;
  opt.corner_noise_px = corner_noise_px;
  std::string error;
  EXPECT_TRUE(saflip::sim::write_calib_data(opt, error)) << error;
  const saflip::camera::Intrinsics cam = saflip::sim::calib_data_camera();
  const std::array<double, 4> k{cam.fx, cam.fy, cam.cx, cam.cy};
  const YAML::Node truth = YAML::LoadFile(opt.output_dir + "/truth.yaml");
  const Eigen::Matrix4d T_camera_lidar = matrix(truth["T_camera_lidar"]);
  saflip::calib::BoardSpec board;
  board.cols = opt.board.cols;
  board.rows = opt.board.rows;
  board.square_m = opt.board.square_m;
  std::vector<double> per_pose;
  for (const auto& pose : truth["poses"]) {
    const std::string name = pose["name"].as<std::string>();
    std::vector<Eigen::Vector2d> px;
    int w = 0;
    int h = 0;
    if (!saflip::calib::detect_in_image(opt.output_dir + "/" + name + ".png", board, px, w, h, error, true)) {
      ADD_FAILURE() << name << ": board not found " << error;
      continue;
    }
    const Eigen::Matrix4d T_camera_board = T_camera_lidar * matrix(pose["T_lidar_board"]);
    double pose_sum2 = 0.0;
    for (int r = 0; r < board.rows; ++r) {
      for (int c = 0; c < board.cols; ++c) {
        const Eigen::Vector4d p_board(c * board.square_m, r * board.square_m, 0.0, 1.0);
        const Eigen::Vector4d p = T_camera_board * p_board;
        double u = 0.0;
        double v = 0.0;
        EXPECT_TRUE(saflip::camera::project(cam.model, k.data(), cam.dist.data(), p.data(), u, v));
        const Eigen::Vector2d e = px[static_cast<std::size_t>(c + r * board.cols)] - Eigen::Vector2d(u, v);
        pose_sum2 += e.squaredNorm();
      }
    }
    per_pose.push_back(std::sqrt(pose_sum2 / board.corner_count()));
  }
  return per_pose;
}

double median(std::vector<double> v) {
  if (v.empty()) {
    return -1.0;
  }
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The median pose: a board drawn steeply tilted near the image's edge scatters more (0.66 px on
// one of seed 11's first four), as a real one would; the set's typical view is what the option sets.
TEST(CalibDataNoise, GivenTheDefaultCornerNoise_WhenDetected_ThenCornersScatterAboutPointTwoPixels) {
  for (const std::uint64_t seed : {11U, 12U}) {
    const std::vector<double> rms = corner_rms_px(seed, 0.2);
    std::printf("seed %llu: detected corners from the truth, RMS per pose:", static_cast<unsigned long long>(seed));
    for (const double r : rms) {
      std::printf(" %.3f", r);
    }
    std::printf(" px; median %.3f (asked 0.2)\n", median(rms));
    EXPECT_GT(median(rms), 0.15) << seed;
    EXPECT_LT(median(rms), 0.25) << seed;
  }
}

TEST(CalibDataNoise, GivenLessCornerNoise_WhenDetected_ThenLessScatter) {
  EXPECT_LT(median(corner_rms_px(13, 0.05)), 0.5 * median(corner_rms_px(13, 0.2)));
}

}  // namespace
