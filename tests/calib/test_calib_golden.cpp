// Golden: OpenCV's 13 "left" chessboard images (../shared/data/calib, no one on the team made
// them). saflip-calib's solve must match OpenCV's calibrateCamera on the very same corners - RMS
// within 1e-3 px, fx, fy, cx, cy within one of OpenCV's standard deviations - with OpenCV's
// model and flags, and must flag left02.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <string>

#include "saflip/calib/bundle.hpp"
#include "saflip/calib/corners.hpp"
#include "saflip/calib/quality.hpp"

namespace saflip::calib {
namespace {

std::vector<std::string> left_images() {
  std::vector<std::string> out;
  for (int i = 1; i <= 14; ++i) {
    if (i == 10) {
      continue;  // the set has no left10
    }
    char name[32];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    out.push_back(std::string(SAFLIP_SHARED_DATA) + "/calib/opencv-left/" + name);
  }
  return out;
}

const CornerSet& left_corners() {
  static const CornerSet set = [] {
    CornerSet s;
    DetectReport report;
    std::string error;
    const bool ok = detect_corners(left_images(), BoardSpec{9, 6, 0.025}, s, report, error);
    EXPECT_TRUE(ok) << error;
    return s;
  }();
  return set;
}

struct OpenCvResult {
  double rms = 0.0;
  cv::Mat K;
  cv::Mat dist;
  cv::Mat std_intrinsics;
};

OpenCvResult opencv_calibrate(const CornerSet& set, int flags) {
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  for (const ViewCorners& v : set.views) {
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p;
    for (int i = 0; i < set.board.corner_count(); ++i) {
      const Eigen::Vector3d P = set.board.corner_m(i);
      o.emplace_back(static_cast<float>(P.x()), static_cast<float>(P.y()), 0.0F);
      p.emplace_back(static_cast<float>(v.px[static_cast<std::size_t>(i)].x()),
                     static_cast<float>(v.px[static_cast<std::size_t>(i)].y()));
    }
    obj.push_back(o);
    img.push_back(p);
  }
  OpenCvResult r;
  r.K = cv::Mat::eye(3, 3, CV_64F);
  std::vector<cv::Mat> rv;
  std::vector<cv::Mat> tv;
  cv::Mat std_ext;
  cv::Mat per_view;
  r.rms = cv::calibrateCamera(obj, img, cv::Size(set.width_px, set.height_px), r.K, r.dist, rv, tv, r.std_intrinsics,
                              std_ext, per_view, flags);
  return r;
}

void expect_matches_opencv(const SolveOptions& opt, int cv_flags) {
  const CornerSet& set = left_corners();
  ASSERT_EQ(set.views.size(), 13U);
  SolveResult res;
  std::string error;
  ASSERT_TRUE(solve_intrinsics(set, opt, res, error)) << error;
  const OpenCvResult cv = opencv_calibrate(set, cv_flags);
  EXPECT_NEAR(res.rms_px, cv.rms, 1e-3);
  const double fx = cv.K.at<double>(0, 0);
  const double fy = cv.K.at<double>(1, 1);
  const double cx = cv.K.at<double>(0, 2);
  const double cy = cv.K.at<double>(1, 2);
  // With a fixed aspect ratio OpenCV reports the focal length's deviation on fy and 0 on fx.
  const auto sd = [&](int i) {
    const double s = cv.std_intrinsics.at<double>(i);
    return i == 0 && s == 0.0 ? cv.std_intrinsics.at<double>(1) : s;
  };
  EXPECT_NEAR(res.camera.fx, fx, sd(0));
  EXPECT_NEAR(res.camera.fy, fy, sd(1));
  EXPECT_NEAR(res.camera.cx, cx, sd(2));
  EXPECT_NEAR(res.camera.cy, cy, sd(3));
  // The solves converge to the same minimum: much closer than one standard deviation.
  EXPECT_NEAR(res.camera.fx, fx, 0.05);
  EXPECT_NEAR(res.camera.cx, cx, 0.05);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(res.camera.dist[static_cast<std::size_t>(i)], cv.dist.at<double>(i), 2e-3) << "coefficient " << i;
  }
  // Standard deviations: OpenCV's divide by (points - p), Ceres' by (residuals - p): the ratio
  // is sqrt((2n - p) / (n - p)) (calibration note, section 2).
  const double n = res.corners;
  const double p = res.free_parameters;
  const double ratio = std::sqrt((2 * n - p) / (n - p));
  EXPECT_NEAR(res.std_dev[0] * ratio, sd(0), 0.02 * sd(0));
  EXPECT_NEAR(res.std_dev[2] * ratio, sd(2), 0.02 * sd(2));
}

TEST(CalibGolden, GivenOpenCvLeftImages_WhenDetecting_ThenAllThirteenViewsHaveEveryCorner) {
  const CornerSet& set = left_corners();
  ASSERT_EQ(set.views.size(), 13U);
  EXPECT_EQ(set.width_px, 640);
  EXPECT_EQ(set.height_px, 480);
  for (const auto& v : set.views) {
    EXPECT_EQ(v.px.size(), 54U) << v.image;
  }
}

TEST(CalibGolden, GivenDefaultFlags_WhenSolving_ThenMatchesCalibrateCameraOnTheSameCorners) {
  expect_matches_opencv(SolveOptions{}, 0);
}

TEST(CalibGolden, GivenFixAspectRatio_WhenSolving_ThenMatchesCalibrateCameraOnTheSameCorners) {
  SolveOptions opt;
  opt.fix_aspect_ratio = true;
  expect_matches_opencv(opt, cv::CALIB_FIX_ASPECT_RATIO);
}

TEST(CalibGolden, GivenFixK3_WhenSolving_ThenMatchesCalibrateCameraOnTheSameCorners) {
  SolveOptions opt;
  opt.fix_k3 = true;
  expect_matches_opencv(opt, cv::CALIB_FIX_K3);
}

TEST(CalibGolden, GivenFixPrincipalPoint_WhenSolving_ThenMatchesCalibrateCameraAndHoldsTheCentre) {
  SolveOptions opt;
  opt.fix_principal_point = true;
  const CornerSet& set = left_corners();
  SolveResult res;
  std::string error;
  ASSERT_TRUE(solve_intrinsics(set, opt, res, error)) << error;
  EXPECT_DOUBLE_EQ(res.camera.cx, 319.5);
  EXPECT_DOUBLE_EQ(res.camera.cy, 239.5);
  // OpenCV holds the principal point of its initial camera matrix: give it the same centre.
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  for (const ViewCorners& v : set.views) {
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> pts;
    for (int i = 0; i < 54; ++i) {
      const Eigen::Vector3d P = set.board.corner_m(i);
      o.emplace_back(static_cast<float>(P.x()), static_cast<float>(P.y()), 0.0F);
      pts.emplace_back(static_cast<float>(v.px[static_cast<std::size_t>(i)].x()),
                       static_cast<float>(v.px[static_cast<std::size_t>(i)].y()));
    }
    obj.push_back(o);
    img.push_back(pts);
  }
  cv::Mat K = (cv::Mat_<double>(3, 3) << 500, 0, 319.5, 0, 500, 239.5, 0, 0, 1);
  cv::Mat dist;
  std::vector<cv::Mat> rv;
  std::vector<cv::Mat> tv;
  const double rms = cv::calibrateCamera(obj, img, cv::Size(640, 480), K, dist, rv, tv,
                                         cv::CALIB_FIX_PRINCIPAL_POINT | cv::CALIB_USE_INTRINSIC_GUESS);
  EXPECT_NEAR(res.rms_px, rms, 1e-3);
  EXPECT_NEAR(res.camera.fx, K.at<double>(0, 0), 0.05);
}

TEST(CalibGolden, GivenLeft02_WhenAssessing_ThenItIsTheOnlyOutlierAndRejectingItGivesTheNotesFigures) {
  const CornerSet& set = left_corners();
  SolveResult res;
  std::string error;
  ASSERT_TRUE(solve_intrinsics(set, SolveOptions{}, res, error)) << error;
  // The figures the calibration note and SOURCES.md measured with OpenCV.
  EXPECT_NEAR(res.rms_px, 0.408774, 1e-3);
  EXPECT_NEAR(res.camera.fx, 536.0742, 0.01);
  const Quality q = assess(set, SolveOptions{}, res, QualityOptions{});
  ASSERT_EQ(q.outlier_views.size(), 1U);
  const std::string& name = set.views[static_cast<std::size_t>(q.outlier_views[0])].image;
  EXPECT_NE(name.find("left02.jpg"), std::string::npos);
  EXPECT_NEAR(res.view_rms_px[static_cast<std::size_t>(q.outlier_views[0])], 1.22, 0.01);
  EXPECT_TRUE(q.failed.empty());
  const CornerSet kept = without_views(set, q.outlier_views);
  SolveResult res2;
  ASSERT_TRUE(solve_intrinsics(kept, SolveOptions{}, res2, error)) << error;
  EXPECT_NEAR(res2.rms_px, 0.2341, 1e-3);
  EXPECT_NEAR(res2.camera.fx, 534.13, 0.05);
}

TEST(CalibGolden, GivenCornersFile_WhenReadBack_ThenTheSolveIsIdentical) {
  const CornerSet& set = left_corners();
  const std::string path = ::testing::TempDir() + "saflip_calib_left_corners.csv";
  std::string error;
  ASSERT_TRUE(write_corners_file(path, set, error)) << error;
  CornerSet back;
  ASSERT_TRUE(read_corners_file(path, back, error)) << error;
  ASSERT_EQ(back.views.size(), set.views.size());
  EXPECT_EQ(back.board.cols, 9);
  EXPECT_EQ(back.width_px, 640);
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    EXPECT_EQ(back.views[i].image, set.views[i].image);
    for (std::size_t c = 0; c < 54; ++c) {
      EXPECT_EQ(back.views[i].px[c], set.views[i].px[c]);
    }
  }
  SolveResult a;
  SolveResult b;
  ASSERT_TRUE(solve_intrinsics(set, SolveOptions{}, a, error));
  ASSERT_TRUE(solve_intrinsics(back, SolveOptions{}, b, error));
  EXPECT_EQ(a.rms_px, b.rms_px);
  EXPECT_EQ(a.camera.fx, b.camera.fx);
}

TEST(CalibGolden, GivenFisheyeModel_WhenSolvingTheLeftImages_ThenItFitsAboutAsWellAsRadtan) {
  // A 62-degree lens is well inside the equidistant model's reach: its fit is near radtan's.
  SolveOptions opt;
  opt.model = camera::Model::kFisheye;
  opt.distortion_count = 4;
  SolveResult res;
  std::string error;
  ASSERT_TRUE(solve_intrinsics(left_corners(), opt, res, error)) << error;
  EXPECT_LT(res.rms_px, 0.45);
  EXPECT_NEAR(res.camera.cx, 342.4, 3.0);
}

}  // namespace
}  // namespace saflip::calib
