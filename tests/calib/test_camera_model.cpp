// The camera models (projection and its inverse, both FOV definitions) against OpenCV's, and the
// camera-file reader on good and bad files.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "saflip/camera/camera_file.hpp"
#include "saflip/camera/camera_model.hpp"

namespace saflip::camera {
namespace {

// The FIX_K3 calibration of OpenCV's left images (calibration note, table in section 1).
Intrinsics left_fix_k3() {
  Intrinsics c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx = 536.4626;
  c.fy = 536.4149;
  c.cx = 342.3687;
  c.cy = 235.5490;
  c.dist = {-0.27864, 0.06717, 0.001824, -0.000343, 0.0};
  return c;
}

Intrinsics wide_fisheye() {
  Intrinsics c;
  c.model = Model::kFisheye;
  c.width_px = 1280;
  c.height_px = 960;
  c.fx = 400.0;
  c.fy = 401.0;
  c.cx = 641.0;
  c.cy = 478.0;
  c.dist = {-0.02, 0.004, -0.001, 0.0002, 0.0};
  return c;
}

bool project(const Intrinsics& c, const std::array<double, 3>& p, double& u, double& v) {
  const double k[4] = {c.fx, c.fy, c.cx, c.cy};
  return project(c.model, k, c.dist.data(), p.data(), u, v);
}

TEST(CameraModel, GivenRadtanCamera_WhenProjecting_ThenAgreesWithOpenCvProjectPoints) {
  const Intrinsics c = left_fix_k3();
  const std::vector<cv::Point3d> pts = {{0.1, -0.05, 1.0}, {-0.3, 0.2, 0.9}, {0.0, 0.0, 2.0}, {0.5, 0.4, 1.2}};
  std::vector<cv::Point2d> img;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]);
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, img);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double u = 0;
    double v = 0;
    ASSERT_TRUE(project(c, {pts[i].x, pts[i].y, pts[i].z}, u, v));
    EXPECT_NEAR(u, img[i].x, 1e-9);
    EXPECT_NEAR(v, img[i].y, 1e-9);
  }
}

TEST(CameraModel, GivenFisheyeCamera_WhenProjecting_ThenAgreesWithOpenCvFisheye) {
  const Intrinsics c = wide_fisheye();
  const std::vector<cv::Point3d> pts = {{0.1, -0.05, 1.0}, {-1.3, 0.7, 0.9}, {0.0, 0.001, 2.0}, {2.5, 1.4, 1.0}};
  std::vector<cv::Point2d> img;
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec4d D(c.dist[0], c.dist[1], c.dist[2], c.dist[3]);
  cv::fisheye::projectPoints(pts, img, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double u = 0;
    double v = 0;
    ASSERT_TRUE(project(c, {pts[i].x, pts[i].y, pts[i].z}, u, v));
    EXPECT_NEAR(u, img[i].x, 1e-7);
    EXPECT_NEAR(v, img[i].y, 1e-7);
  }
}

TEST(CameraModel, GivenEitherModel_WhenUnprojectingAnyPixel_ThenProjectingTheRayGivesThePixelBack) {
  std::mt19937 rng(7);
  for (const Intrinsics& c : {left_fix_k3(), wide_fisheye()}) {
    std::uniform_real_distribution<double> u(-0.5, c.width_px - 0.5);
    std::uniform_real_distribution<double> v(-0.5, c.height_px - 0.5);
    for (int i = 0; i < 500; ++i) {
      const double u0 = u(rng);
      const double v0 = v(rng);
      std::array<double, 3> ray{};
      ASSERT_TRUE(unproject(c, u0, v0, ray)) << to_string(c.model) << " " << u0 << ", " << v0;
      EXPECT_NEAR(ray[0] * ray[0] + ray[1] * ray[1] + ray[2] * ray[2], 1.0, 1e-12);
      double u1 = 0;
      double v1 = 0;
      ASSERT_TRUE(project(c, ray, u1, v1));
      EXPECT_NEAR(u1, u0, 1e-6);
      EXPECT_NEAR(v1, v0, 1e-6);
    }
  }
}

TEST(CameraModel, GivenStrongBarrelDistortion_WhenComputingFov_ThenRawFovIsTheNotesAndWiderThanPinhole) {
  const FieldOfView f = field_of_view(left_fix_k3());
  ASSERT_TRUE(f.raw_valid);
  // Calibration note section 1: pinhole 61.63 x 48.21, raw through the distortion 67.79 x 50.88.
  EXPECT_NEAR(f.hfov_pinhole_deg, 61.63, 0.01);
  EXPECT_NEAR(f.vfov_pinhole_deg, 48.21, 0.01);
  EXPECT_NEAR(f.hfov_raw_deg, 67.79, 0.02);
  EXPECT_NEAR(f.vfov_raw_deg, 50.88, 0.02);
}

TEST(CameraModel, GivenDistortionThatFoldsBack_WhenUnprojectingTheEdge_ThenRefusedAndRawFovInvalid) {
  Intrinsics c = left_fix_k3();
  c.dist = {-1.5, 0.0, 0.0, 0.0, 0.0};  // r_d = r (1 - 1.5 r^2) peaks at r_d = 0.27, inside the image
  std::array<double, 3> ray{};
  EXPECT_FALSE(unproject(c, -0.5, c.cy, ray));
  EXPECT_FALSE(field_of_view(c).raw_valid);
}

constexpr const char* kGoodFile = R"(image_width: 640
image_height: 480
camera_name: left
camera_matrix: {rows: 3, cols: 3, data: [536.4626, 0, 342.3687, 0, 536.4149, 235.549, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [-0.27864, 0.06717, 0.001824, -0.000343, 0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [536.4626, 0, 342.3687, 0, 0, 536.4149, 235.549, 0, 0, 0, 1, 0]}
saflip: {version: 1, status: ok, rms_px: 0.409}
)";

TEST(CameraFile, GivenRosCameraInfo_WhenParsing_ThenIntrinsicsAndBothFovsAndThePlannersChoice) {
  CameraFile f;
  std::string error;
  ASSERT_TRUE(parse_camera_file(kGoodFile, "cam.yaml", f, error)) << error;
  EXPECT_EQ(f.camera_name, "left");
  EXPECT_EQ(f.intrinsics.width_px, 640);
  EXPECT_DOUBLE_EQ(f.intrinsics.fx, 536.4626);
  EXPECT_DOUBLE_EQ(f.intrinsics.cy, 235.549);
  EXPECT_DOUBLE_EQ(f.intrinsics.dist[1], 0.06717);
  EXPECT_TRUE(f.has_saflip_section);
  EXPECT_DOUBLE_EQ(f.rms_px, 0.409);
  const PlannerFov p = planner_fov(f);
  EXPECT_TRUE(p.used_raw);
  EXPECT_NEAR(p.hfov_deg, 67.79, 0.02);
  EXPECT_NEAR(p.vfov_deg, 50.88, 0.02);
}

TEST(CameraFile, GivenEquidistantModel_WhenParsing_ThenFisheyeWithFourCoefficients) {
  const std::string text = R"(image_width: 1280
image_height: 960
camera_matrix: {rows: 3, cols: 3, data: [400, 0, 641, 0, 401, 478, 0, 0, 1]}
distortion_model: equidistant
distortion_coefficients: {rows: 1, cols: 4, data: [-0.02, 0.004, -0.001, 0.0002]}
)";
  CameraFile f;
  std::string error;
  ASSERT_TRUE(parse_camera_file(text, "fish.yaml", f, error)) << error;
  EXPECT_EQ(f.intrinsics.model, Model::kFisheye);
  EXPECT_DOUBLE_EQ(f.intrinsics.dist[3], 0.0002);
  EXPECT_GT(f.fov.hfov_raw_deg, 100.0);
}

void expect_refused(const std::string& text, const std::string& key_or_words) {
  CameraFile f;
  std::string error;
  EXPECT_FALSE(parse_camera_file(text, "bad.yaml", f, error));
  EXPECT_NE(error.find("bad.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find(key_or_words), std::string::npos) << error;
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kGoodFile;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(CameraFile, GivenBadFiles_WhenParsing_ThenEachIsRefusedNamingTheFileAndKey) {
  expect_refused(replaced("image_width: 640\n", ""), "image_width");
  expect_refused(replaced("image_width: 640", "image_width: -3"), "image_width");
  expect_refused(replaced("data: [536.4626, 0, 342.3687, 0, 536.4149, 235.549, 0, 0, 1]", "data: [1, 2]"),
                 "camera_matrix.data");
  expect_refused(replaced("536.4626, 0, 342.3687, 0, 536.4149", "-536.4626, 0, 342.3687, 0, 536.4149"),
                 "camera_matrix");
  expect_refused(replaced("plumb_bob", "rational_polynomial"), "distortion_model");
  expect_refused(replaced("cols: 5, data: [-0.27864", "cols: 3, data: [-0.27864"), "distortion_coefficients");
  expect_refused(replaced("status: ok", "status: failed"), "saflip.status");
  expect_refused(replaced("camera_name", "camera_nmae"), "camera_nmae");
  expect_refused("image_width: [640\n", "not valid YAML");
  CameraFile f;
  std::string error;
  EXPECT_FALSE(read_camera_file("/nonexistent/cam.yaml", f, error));
  EXPECT_NE(error.find("/nonexistent/cam.yaml"), std::string::npos);
}

}  // namespace
}  // namespace saflip::camera
