// saflip-calib end to end: the files it writes, the quality gates' exit code 1, and exit code 2
// with a message naming the file for every kind of bad input (issue 12).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "saflip/camera/camera_file.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr together
};

Result calib(const std::string& args) {
  const std::string cmd = std::string(SAFLIP_CALIB_CLI) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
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

std::string left(const std::string& name) {
  return std::string(SAFLIP_SHARED_DATA) + "/calib/opencv-left/" + name;
}

std::string work(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "saflip_calib_cli";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The 13 left images' corners, detected once per test process.
const std::string& left_corners() {
  static const std::string path = [] {
    const std::string p = work("left_corners.csv");
    const Result r = calib("intrinsics --images '" + left("*.jpg") + "' --corners " + p + " --output " +
                           work("detect.yaml") + " --quiet");
    EXPECT_EQ(r.code, 0) << r.out;
    return p;
  }();
  return path;
}

TEST(CalibCli, GivenLeftImages_WhenIntrinsics_ThenCameraFileReadsBackWithTheRawFovAndReportIsWritten) {
  const std::string cam = work("left.yaml");
  const std::string report = work("left.html");
  const Result r = calib("intrinsics --corners " + left_corners() + " --fix-k3 --output " + cam + " --report " +
                         report + " --camera-name left");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("outlier view"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("left02.jpg"), std::string::npos) << r.out;
  saflip::camera::CameraFile f;
  std::string error;
  ASSERT_TRUE(saflip::camera::read_camera_file(cam, f, error)) << error;
  EXPECT_EQ(f.camera_name, "left");
  EXPECT_NEAR(f.intrinsics.fx, 536.4626, 0.01);
  EXPECT_NEAR(f.rms_px, 0.409026, 1e-3);
  EXPECT_NEAR(saflip::camera::planner_fov(f).hfov_deg, 67.79, 0.02);
  const std::string yaml = slurp(cam);
  EXPECT_NE(yaml.find("status: ok"), std::string::npos);
  EXPECT_NE(yaml.find("hfov_pinhole_deg"), std::string::npos);
  EXPECT_NE(yaml.find("projection_std_px"), std::string::npos);
  const std::string html = slurp(report);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("left02.jpg"), std::string::npos);
}

TEST(CalibCli, GivenRejectOutliers_WhenIntrinsics_ThenLeft02IsDroppedAndTheRmsFalls) {
  const std::string cam = work("left_rejected.yaml");
  const Result r = calib("intrinsics --corners " + left_corners() + " --reject-outliers --output " + cam);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dropped outlier view: " + left("left02.jpg")), std::string::npos) << r.out;
  const std::string yaml = slurp(cam);
  EXPECT_NE(yaml.find("views_used: 12"), std::string::npos) << yaml;
  saflip::camera::CameraFile f;
  std::string error;
  ASSERT_TRUE(saflip::camera::read_camera_file(cam, f, error)) << error;
  EXPECT_NEAR(f.rms_px, 0.2341, 1e-3);
}

TEST(CalibCli, GivenAGateTheViewsCannotMeet_WhenIntrinsics_ThenFileMarkedFailedAndExitOne) {
  const std::string cam = work("left_failed.yaml");
  const Result r = calib("intrinsics --corners " + left_corners() + " --min-views 20 --output " + cam);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("13 views used, the gate is 20"), std::string::npos) << r.out;
  const std::string yaml = slurp(cam);
  EXPECT_NE(yaml.find("status: failed"), std::string::npos);
  EXPECT_NE(yaml.find("13 views used, the gate is 20"), std::string::npos);
  // A failed calibration never reaches a planner.
  saflip::camera::CameraFile f;
  std::string error;
  EXPECT_FALSE(saflip::camera::read_camera_file(cam, f, error));
  EXPECT_NE(error.find("saflip.status"), std::string::npos) << error;
}

TEST(CalibCli, GivenACalibration_WhenCheckedOnImages_ThenReprojectionErrorPerViewAndExitZero) {
  const std::string cam = work("left_check.yaml");
  ASSERT_EQ(calib("intrinsics --corners " + left_corners() + " --reject-outliers --quiet --output " + cam).code, 0);
  const Result r = calib("check --intrinsics " + cam + " --images " + left("left01.jpg") + " " + left("left02.jpg"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("on 2 views"), std::string::npos) << r.out;
  // left02 was not in the calibration: its error stays the largest.
  EXPECT_NE(r.out.find("left02.jpg"), std::string::npos) << r.out;
  const Result strict = calib("check --intrinsics " + cam + " --corners " + left_corners() + " --max-rms-px 0.1");
  EXPECT_EQ(strict.code, 1) << strict.out;
}

void expect_bad_input(const Result& r, const std::string& names) {
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(names), std::string::npos) << r.out;
}

TEST(CalibCli, GivenNoImages_WhenIntrinsics_ThenExitTwoNamingThePattern) {
  const std::string dir = work("empty_dir");
  fs::create_directories(dir);
  expect_bad_input(calib("intrinsics --images '" + dir + "/*.jpg' --output " + work("x.yaml")), dir + "/*.jpg");
  expect_bad_input(calib("intrinsics --images " + dir + " --output " + work("x.yaml")), dir);
}

TEST(CalibCli, GivenImagesWithoutABoard_WhenIntrinsics_ThenExitTwoNamingTheImages) {
  const std::string dir = work("blank");
  fs::create_directories(dir);
  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(128));
  ASSERT_TRUE(cv::imwrite(dir + "/a.png", grey));
  ASSERT_TRUE(cv::imwrite(dir + "/b.png", grey));
  expect_bad_input(calib("intrinsics --images " + dir + " --output " + work("x.yaml")), dir + "/a.png");
}

TEST(CalibCli, GivenTheWrongBoardSize_WhenIntrinsics_ThenExitTwoSayingNoImageShowsThatBoard) {
  const Result r = calib("intrinsics --images " + left("left01.jpg") + " " + left("left03.jpg") +
                         " --board 8x5 --output " + work("x.yaml"));
  expect_bad_input(r, "8x5 board");
  EXPECT_NE(r.out.find("left01.jpg"), std::string::npos) << r.out;
  expect_bad_input(calib("intrinsics --images " + left("left01.jpg") + " --board 9by6 --output " + work("x.yaml")),
                   "--board");
  expect_bad_input(calib("intrinsics --images " + left("left01.jpg") + " --board 7x7 --output " + work("x.yaml")),
                   "square board");
}

TEST(CalibCli, GivenAnUnreadableImage_WhenIntrinsics_ThenExitTwoNamingIt) {
  const std::string dir = work("unreadable");
  fs::create_directories(dir);
  std::ofstream(dir + "/broken.jpg") << "this is not a JPEG";
  expect_bad_input(calib("intrinsics --images '" + dir + "/*.jpg' --output " + work("x.yaml")), dir + "/broken.jpg");
}

TEST(CalibCli, GivenImagesOfDifferentSizes_WhenIntrinsics_ThenExitTwoNamingTheOddOne) {
  const std::string dir = work("sizes");
  fs::create_directories(dir);
  fs::copy_file(left("left01.jpg"), dir + "/a.jpg", fs::copy_options::overwrite_existing);
  ASSERT_TRUE(cv::imwrite(dir + "/b.png", cv::Mat(100, 100, CV_8UC1, cv::Scalar(0))));
  expect_bad_input(calib("intrinsics --images " + dir + " --output " + work("x.yaml")), dir + "/b.png");
}

TEST(CalibCli, GivenABadCornersFile_WhenIntrinsics_ThenExitTwoNamingTheFileAndLine) {
  const std::string bad = work("bad_corners.csv");
  std::ofstream(bad) << "# saflip-calib corners, version 1\n"
                        "# board_cols=9 board_rows=6 square_m=0.025 image_width=640 image_height=480\n"
                        "image,corner,u_px,v_px\n"
                        "a.jpg,0,10,20\n"
                        "a.jpg,2,10,20\n";
  expect_bad_input(calib("intrinsics --corners " + bad + " --output " + work("x.yaml")), bad + ":5");
  std::ofstream(bad) << "not a corners file\n";
  expect_bad_input(calib("intrinsics --corners " + bad + " --output " + work("x.yaml")), bad + ":1");
  expect_bad_input(calib("intrinsics --corners " + work("missing.csv") + " --output " + work("x.yaml")),
                   work("missing.csv"));
  expect_bad_input(calib("intrinsics --corners " + left_corners() + " --board 8x6 --output " + work("x.yaml")),
                   "--board says 8x6");
}

TEST(CalibCli, GivenBadFlags_WhenRun_ThenExitTwo) {
  expect_bad_input(calib("intrinsics --no-such-flag --output x.yaml"), "no-such-flag");
  expect_bad_input(calib("intrinsics --corners " + left_corners() + " --model kannala --output " + work("x.yaml")),
                   "--model");
  expect_bad_input(calib("intrinsics --output " + work("x.yaml")), "--images");
  expect_bad_input(calib("check --intrinsics " + work("missing.yaml") + " --corners " + left_corners()),
                   work("missing.yaml"));
}

}  // namespace
