// Synthetic truth: chessboards rendered (anti-aliased, blurred, noisy) through a known camera like
// the one calibrated from OpenCV's left images, some views tilted, then detected and solved as any
// integrator's images would be. Issue 12's bar: focal length within 0.1 %, principal point within
// 0.5 px.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "saflip/calib/bundle.hpp"
#include "saflip/calib/corners.hpp"
#include "saflip/calib/quality.hpp"
#include "saflip/sim/calib_data/board_image.hpp"

namespace saflip::calib {
namespace {

camera::Intrinsics truth_camera() {
  camera::Intrinsics c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx = 536.46;
  c.fy = 536.41;
  c.cx = 342.37;
  c.cy = 235.55;
  c.dist = {-0.2786, 0.0672, 0.0018, -0.0003, 0.0};
  return c;
}

Eigen::Isometry3d pose(double rx_deg, double ry_deg, double rz_deg, const Eigen::Vector3d& centre_camera) {
  const double d = M_PI / 180.0;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rz_deg * d, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(ry_deg * d, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rx_deg * d, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  // Place the board's centre (between its inner corners) at `centre_camera`.
  const Eigen::Vector3d mid(4 * 0.025, 2.5 * 0.025, 0.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = centre_camera - R * mid;
  return T;
}

TEST(IntrinsicsSynthetic, GivenRenderedBoardsThroughAKnownCamera_WhenCalibrated_ThenFocalAndCentreAreRecovered) {
  const camera::Intrinsics truth = truth_camera();
  sim::RayGrid rays;
  ASSERT_TRUE(rays.build(truth));
  const sim::BoardTarget target{9, 6, 0.025, 0.02};
  // Tilted about both axes, the board reaching into every part of the image.
  const std::vector<Eigen::Isometry3d> poses = {
      pose(0, 0, 0, {0.0, 0.0, 0.40}),           pose(30, 0, 0, {0.0, 0.05, 0.42}),
      pose(-30, 0, 5, {0.0, -0.05, 0.42}),       pose(0, 35, 0, {0.06, 0.0, 0.42}),
      pose(0, -35, -5, {-0.06, 0.0, 0.42}),      pose(20, 25, 10, {0.09, 0.07, 0.45}),
      pose(-20, -25, -10, {-0.09, -0.07, 0.45}), pose(25, -20, 3, {-0.1, 0.07, 0.45}),
      pose(-25, 20, -3, {0.1, -0.07, 0.45}),     pose(10, 10, 90, {0.0, 0.0, 0.36}),
  };
  const std::string dir = ::testing::TempDir() + "saflip_intrinsics_synthetic";
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    sim::RenderOptions ro;
    ro.seed = 100 + i;
    std::vector<std::uint8_t> grey;
    sim::render_board(rays, target, poses[i], ro, grey);
    files.push_back(dir + "/view" + std::to_string(10 + i) + ".png");
    std::string error;
    ASSERT_TRUE(sim::write_png_grey(files.back(), truth.width_px, truth.height_px, grey, error)) << error;
  }
  CornerSet set;
  DetectReport report;
  std::string error;
  ASSERT_TRUE(detect_corners(files, BoardSpec{9, 6, 0.025}, set, report, error)) << error;
  EXPECT_TRUE(report.no_board.empty()) << report.no_board.front();
  ASSERT_GE(set.views.size(), 9U);
  SolveOptions opt;  // OpenCV's default model: 5 coefficients
  SolveResult res;
  ASSERT_TRUE(solve_intrinsics(set, opt, res, error)) << error;
  std::printf(
      "synthetic: %zu views, RMS %.4f px, fx error %.4f %%, fy error %.4f %%, cx error %.3f px, cy error "
      "%.3f px\n",
      set.views.size(), res.rms_px, 100.0 * (res.camera.fx - truth.fx) / truth.fx,
      100.0 * (res.camera.fy - truth.fy) / truth.fy, res.camera.cx - truth.cx, res.camera.cy - truth.cy);
  EXPECT_LT(res.rms_px, 0.2);
  EXPECT_NEAR(res.camera.fx, truth.fx, 1e-3 * truth.fx);
  EXPECT_NEAR(res.camera.fy, truth.fy, 1e-3 * truth.fy);
  EXPECT_NEAR(res.camera.cx, truth.cx, 0.5);
  EXPECT_NEAR(res.camera.cy, truth.cy, 0.5);
  // The raw FOV the planner takes, through the distortion.
  EXPECT_NEAR(camera::field_of_view(res.camera).hfov_raw_deg, camera::field_of_view(truth).hfov_raw_deg, 0.1);
  const Quality q = assess(set, opt, res, QualityOptions{});
  EXPECT_TRUE(q.outlier_views.empty());
  EXPECT_GE(q.tilted_views, 8);
}

}  // namespace
}  // namespace saflip::calib
