// The inspection camera's rendered images and the capture set COLMAP reads (sim/render), and the
// pieces `saflip sim reconstruct` scores with (sim/reconstruct).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include "saflip/sim/reconstruct/cloud_score.hpp"
#include "saflip/sim/reconstruct/colmap_model.hpp"
#include "saflip/sim/reconstruct/process.hpp"
#include "saflip/sim/reconstruct/reconstruct.hpp"
#include "saflip/sim/render/capture_set.hpp"
#include "saflip/sim/render/png_io.hpp"
#include "saflip/sim/render/renderer.hpp"
#include "saflip/sim/world/scenes.hpp"

namespace saflip::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::unique_ptr<World> plane_world() {
  PlaneWallParams p;
  p.width_m = 80.0;
  p.height_m = 30.0;
  p.ground_depth_m = 40.0;
  p.resolution_m = 5.0;
  std::string error;
  auto w = World::create(make_plane_wall(p), error);
  EXPECT_TRUE(w) << error;
  return w;
}

// The wall is the plane y = 0 seen from y < 0; a vehicle 20 m in front looks along +y.
core::ViewPose facing_wall(double x_m, double z_m) {
  return core::ViewPose{Eigen::Vector3d(x_m, -20.0, z_m), 90.0 * kDeg};
}

double luminance_std(const Image& im) {
  double s = 0.0;
  double s2 = 0.0;
  const auto n = static_cast<double>(im.width) * im.height;
  for (std::size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
    const double y = 0.3 * im.rgb[i] + 0.59 * im.rgb[i + 1] + 0.11 * im.rgb[i + 2];
    s += y;
    s2 += y * y;
  }
  return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
}

TEST(Intrinsics, GivenTheFieldOfViewWhenMadeThenTheImageEdgesAreAtHalfTheAngles) {
  const Intrinsics k = Intrinsics::from_fov(69.4 * kDeg, 45.0 * kDeg, 1280, 960);
  const Eigen::Vector3d right = k.ray({1280.0, 480.0});
  const Eigen::Vector3d top = k.ray({640.0, 0.0});
  EXPECT_NEAR(std::atan2(right.x(), right.z()), 34.7 * kDeg, 1e-9);
  EXPECT_NEAR(std::atan2(-top.y(), top.z()), 22.5 * kDeg, 1e-9);
}

TEST(Intrinsics, GivenDistortionWhenARayIsProjectedBackThenItLandsOnItsPixel) {
  Intrinsics radtan = Intrinsics::from_fov(70.0 * kDeg, 55.0 * kDeg, 1280, 960);
  radtan.model = DistortionModel::kRadTan;
  radtan.d = {-0.28, 0.07, 0.0008, -0.0005, 0.0};
  Intrinsics fisheye = Intrinsics::from_fov(100.0 * kDeg, 80.0 * kDeg, 1280, 960);
  fisheye.model = DistortionModel::kEquidistant;
  fisheye.d = {0.02, -0.01, 0.003, -0.0005, 0.0};
  for (const Intrinsics* k : {&radtan, &fisheye}) {
    for (double u = 0.0; u <= 1280.0; u += 160.0) {
      for (double v = 0.0; v <= 960.0; v += 120.0) {
        const Eigen::Vector2d back = k->project(k->ray({u, v}));
        EXPECT_NEAR(back.x(), u, 1e-6) << "model " << static_cast<int>(k->model) << " at " << u << "," << v;
        EXPECT_NEAR(back.y(), v, 1e-6);
      }
    }
  }
}

TEST(Intrinsics, GivenABadCameraWhenCheckedThenItSaysWhy) {
  Intrinsics k = Intrinsics::from_fov(60.0 * kDeg, 45.0 * kDeg, 4, 960);
  std::string error;
  EXPECT_FALSE(k.valid(error));
  EXPECT_NE(error.find("image size"), std::string::npos);
  k = Intrinsics::from_fov(60.0 * kDeg, 45.0 * kDeg, 640, 480);
  k.fx = std::nan("");
  EXPECT_FALSE(k.valid(error));
}

TEST(RockTexture, GivenNeighbouringStrataWhenSampledThenTheirColoursDiffer) {
  TextureParams t;
  const Eigen::Vector3d a = surface_albedo(t, {0.0, 0.0, 1.0}, SurfaceKind::kFace, 10.0);
  const Eigen::Vector3d b = surface_albedo(t, {0.0, 0.0, 9.0}, SurfaceKind::kFace, 10.0);
  const Eigen::Vector3d g = surface_albedo(t, {0.0, 0.0, 1.0}, SurfaceKind::kGround, 10.0);
  EXPECT_GT((a - b).norm(), 0.01);
  EXPECT_GT((a - g).norm(), 0.01);
}

TEST(RockTexture, GivenAFinerPixelWhenSampledThenTheTextureHasMoreDetail) {
  // Band-limited: detail below the pixel's footprint is left out, detail above it is kept.
  TextureParams t;
  auto spread = [&](double footprint) {
    double s = 0.0;
    double s2 = 0.0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      const double v = surface_albedo(t, {0.013 * i, 0.0, 4.0}, SurfaceKind::kFace, footprint).x();
      s += v;
      s2 += v * v;
    }
    return std::sqrt(s2 / n - (s / n) * (s / n));
  };
  EXPECT_GT(spread(0.01), 1.5 * spread(2.0));
}

TEST(RockTexture, GivenPointsOneLatticeCellApartWhenSampledThenNoiseDoesNotRepeat) {
  int same = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(0.37 + i, 1.91, -0.42);
    if (std::abs(gradient_noise(p, 5) - gradient_noise(p + Eigen::Vector3d(1.0, 0.0, 0.0), 5)) < 1e-9) {
      ++same;
    }
    EXPECT_LE(std::abs(gradient_noise(p, 5)), 1.6);
  }
  EXPECT_EQ(same, 0);
}

TEST(Render, GivenTheWallInFrontWhenRenderedThenTheImageIsTexturedAndTheSkyIsAbove) {
  auto world = plane_world();
  const Intrinsics k = Intrinsics::from_fov(69.4 * kDeg, 45.0 * kDeg, 160, 120);
  WorkerPool pool(1);
  Image im;
  std::string error;
  const CameraPose cam = CameraPose::from_view(facing_wall(0.0, 10.0), 0.0);
  ASSERT_TRUE(render(*world, k, cam, cam, RenderOptions{}, pool, im, error)) << error;
  ASSERT_EQ(im.rgb.size(), 160U * 120U * 3U);
  EXPECT_GT(luminance_std(im), 8.0);
  // Looking up at 60 degrees over the wall's top (30 m) from 20 m out: sky.
  core::ViewPose high = facing_wall(0.0, 45.0);
  const CameraPose up = CameraPose::from_view(high, 0.0);
  Image sky;
  RenderOptions o;
  o.noise_sigma = 0.0;
  ASSERT_TRUE(render(*world, k, up, up, o, pool, sky, error));
  const std::size_t top_left = 0;
  EXPECT_GT(sky.rgb[top_left + 2], sky.rgb[top_left]);  // bluish
}

TEST(Render, GivenOneOrTwoThreadsWhenRenderedThenTheBytesAreTheSame) {
  auto world = plane_world();
  const Intrinsics k = Intrinsics::from_fov(69.4 * kDeg, 45.0 * kDeg, 96, 72);
  const CameraPose cam = CameraPose::from_view(facing_wall(3.0, 8.0), 0.0);
  WorkerPool one(1);
  WorkerPool two(2);
  Image a;
  Image b;
  std::string error;
  ASSERT_TRUE(render(*world, k, cam, cam, RenderOptions{}, one, a, error));
  ASSERT_TRUE(render(*world, k, cam, cam, RenderOptions{}, two, b, error));
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(Render, GivenMotionDuringTheExposureWhenRenderedThenTheImageIsSmoother) {
  auto world = plane_world();
  const Intrinsics k = Intrinsics::from_fov(69.4 * kDeg, 45.0 * kDeg, 160, 120);
  const CameraPose still = CameraPose::from_view(facing_wall(0.0, 10.0), 0.0);
  const CameraPose moved = CameraPose::from_view(facing_wall(1.5, 10.0), 0.0);
  WorkerPool pool(1);
  RenderOptions o;
  o.noise_sigma = 0.0;
  Image sharp;
  Image blurred;
  std::string error;
  ASSERT_TRUE(render(*world, k, still, still, o, pool, sharp, error));
  o.blur_steps = 8;
  ASSERT_TRUE(render(*world, k, still, moved, o, pool, blurred, error));
  auto gradient_energy = [](const Image& im) {
    double e = 0.0;
    for (int y = 0; y < im.height; ++y) {
      for (int x = 1; x < im.width; ++x) {
        const auto i = static_cast<std::size_t>((y * im.width + x) * 3);
        const double d = static_cast<double>(im.rgb[i]) - static_cast<double>(im.rgb[i - 3]);
        e += d * d;
      }
    }
    return e;
  };
  EXPECT_LT(gradient_energy(blurred), 0.8 * gradient_energy(sharp));
}

TEST(CaptureSet, GivenACaptureWhenItsColmapPoseProjectsAWallPointThenThePixelSeesThatPoint) {
  // The pose written to images.txt and the renderer agree: the pixel a world point projects to
  // through COLMAP's world-to-camera pose is the pixel whose ray hits that point.
  auto world = plane_world();
  const Intrinsics k = Intrinsics::from_fov(69.4 * kDeg, 45.0 * kDeg, 640, 480);
  const CameraPose cam = CameraPose::from_view(core::ViewPose{{2.0, -18.0, 9.0}, 80.0 * kDeg}, 5.0 * kDeg);
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
  colmap_pose(cam, q, t);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.0, 0.0, 9.0), Eigen::Vector3d(6.0, 0.0, 4.0), Eigen::Vector3d(-5.0, 0.0, 13.0)}) {
    const Eigen::Vector3d pc = q * p + t;
    ASSERT_GT(pc.z(), 0.0);
    const Eigen::Vector2d uv = k.project(pc);
    const Eigen::Vector3d dir = cam.R_map_cam * k.ray(uv);
    Ray r;
    r.origin_m = cam.C_map_m.cast<float>();
    r.direction = dir.cast<float>();
    const RayHit h = world->cast(r);
    ASSERT_TRUE(h.hit());
    const Eigen::Vector3d hit = cam.C_map_m + dir * static_cast<double>(h.distance);
    EXPECT_LT((hit - p).norm(), 1e-3) << p.transpose();
  }
}

TEST(CaptureSet, GivenTwoCapturesWhenWrittenThenColmapReadsTheSamePosesBack) {
  auto world = plane_world();
  const std::string dir = std::string(SAFLIP_TEST_OUTPUT_DIR) + "/capture_set";
  std::filesystem::remove_all(dir);
  std::vector<CaptureView> views(2);
  views[0].pose = facing_wall(-2.0, 10.0);
  views[1].pose = facing_wall(2.0, 10.0);
  CaptureSetOptions o;
  o.camera = Intrinsics::from_fov(69.4 * kDeg, 45.0 * kDeg, 64, 48);
  WorkerPool pool(1);
  std::string error;
  const std::vector<SurfaceSample> roi{{Eigen::Vector3d(0.0, 0.0, 5.0), Eigen::Vector3d(0.0, -1.0, 0.0)}};
  ASSERT_TRUE(write_capture_set(dir, *world, views, roi, o, pool, error)) << error;
  ColmapModel m;
  ASSERT_TRUE(read_colmap_model(dir + "/colmap", m, error)) << error;
  ASSERT_EQ(m.images.size(), 2U);
  EXPECT_EQ(m.images[1].name, "capture_0002.png");
  EXPECT_LT((m.images[1].centre() - views[1].pose.p_map_m).norm(), 1e-6);
  ASSERT_EQ(m.camera_lines.size(), 1U);
  EXPECT_EQ(m.camera_lines[0].rfind("1 PINHOLE 64 48 ", 0), 0U);
  Image back;
  ASSERT_TRUE(read_png(dir + "/images/capture_0001.png", back, error)) << error;
  EXPECT_EQ(back.width, 64);
  EXPECT_EQ(back.height, 48);
  EXPECT_TRUE(std::filesystem::exists(dir + "/truth/mesh.ply"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/truth/roi_points.ply"));
}

TEST(CaptureSet, GivenAnUnwritableFolderWhenWrittenThenTheMessageNamesIt) {
  auto world = plane_world();
  CaptureSetOptions o;
  o.camera = Intrinsics::from_fov(69.4 * kDeg, 45.0 * kDeg, 64, 48);
  WorkerPool pool(1);
  std::string error;
  const std::string file = std::string(SAFLIP_TEST_OUTPUT_DIR) + "/not_a_folder";
  std::ofstream(file) << "x";
  EXPECT_FALSE(write_capture_set(file + "/sub", *world, {}, {}, o, pool, error));
  EXPECT_NE(error.find("not_a_folder"), std::string::npos) << error;
}

TEST(CloudScore, GivenPointsAtKnownOffsetsFromTheWallWhenScoredThenTheDistancesAreThoseOffsets) {
  auto world = plane_world();
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 100; ++i) {
    cloud.emplace_back(-10.0 + 0.2 * i, i < 90 ? -0.1 : -1.0, 8.0);  // 90 at 0.1 m, 10 at 1 m
  }
  std::vector<SurfaceSample> roi;
  for (int i = 0; i < 40; ++i) {
    roi.push_back({Eigen::Vector3d(-20.0 + i, 0.0, 8.0), Eigen::Vector3d(0.0, -1.0, 0.0)});
  }
  const CloudScore s = score_cloud(*world, cloud, roi, 0.5);
  EXPECT_NEAR(s.c2m_mean_m, 0.9 * 0.1 + 0.1 * 1.0, 1e-4);
  EXPECT_NEAR(s.c2m_median_m, 0.1, 1e-4);
  EXPECT_NEAR(s.c2m_p95_m, 1.0, 1e-4);
  // Samples from x = -10 to 9 (20 of 40) have a point within 0.5 m (the 0.1 m ones reach x = 7.8,
  // the 1 m ones are too far off the wall to count): x = -10..8 -> 19 samples.
  EXPECT_NEAR(s.roi_coverage, 19.0 / 40.0, 1e-9);
}

TEST(CloudScore, GivenCamerasMovedByASimilarityWhenAlignedThenTheTransformIsRecovered) {
  std::vector<Eigen::Vector3d> truth{{0, 0, 0}, {10, 0, 0}, {10, 0, 5}, {0, 1, 5}, {5, 2, 2}};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  std::vector<Eigen::Vector3d> model;
  for (const auto& p : truth) {
    model.push_back(0.25 * (q * p) + Eigen::Vector3d(3, -2, 1));
  }
  CameraAlignment a;
  ASSERT_TRUE(align_cameras(model, truth, a));
  EXPECT_NEAR(a.scale, 4.0, 1e-9);
  EXPECT_LT(a.position_error_max_m, 1e-9);
  EXPECT_FALSE(align_cameras(std::span(model).first(2), std::span(truth).first(2), a));
}

TEST(Reconstruct, GivenEachStagesProgressLineWhenCheckedThenItIsShown) {
  // One line per stage as COLMAP 3.8 prints it; the sequential matcher's runs for most of a large
  // mission's reconstruction (24 minutes of 80 captures on two busy cores).
  for (const char* line : {"Processed file [1/80]", "Matching block [1/2, 1/2]", "Matching image [1/80] in 26.154s",
                           "Registering image #39 (13)", "Triangulating image #5 (4)"}) {
    EXPECT_TRUE(is_colmap_progress_line(line)) << line;
  }
  EXPECT_FALSE(is_colmap_progress_line("  Features:       9354"));
  EXPECT_FALSE(is_colmap_progress_line("Elapsed time: 24.058 [minutes]"));
}

TEST(Process, GivenAProgramWhenRunThenItsExitCodeAndOutputAreKept) {
  const std::string log = std::string(SAFLIP_TEST_OUTPUT_DIR) + "/process.log";
  std::filesystem::remove(log);
  std::vector<std::string> lines;
  std::string error;
  const ProcessResult r = run_process(
      {"sh", "-c", "echo first; echo second >&2; exit 3"}, log, [&](const std::string& l) { lines.push_back(l); },
      error);
  ASSERT_TRUE(r.started) << error;
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(lines, (std::vector<std::string>{"first", "second"}));
  // Each line is in the log by the time it is reported, not only when the program exits: a
  // stage's log can be followed while COLMAP runs for minutes. (The lines are sums, so that the
  // command written at the top of the log does not contain them.)
  std::vector<bool> in_log;
  const ProcessResult slow = run_process(
      {"sh", "-c", "echo $((20 + 22)); sleep 0.2; echo $((50 + 8))"}, log,
      [&](const std::string& l) {
        std::ifstream in(log);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        in_log.push_back(text.find(l) != std::string::npos);
      },
      error);
  ASSERT_TRUE(slow.started) << error;
  EXPECT_EQ(in_log, (std::vector<bool>{true, true}));
  const ProcessResult missing = run_process({"saflip-no-such-program"}, log, {}, error);
  EXPECT_FALSE(missing.started);
  EXPECT_NE(error.find("saflip-no-such-program"), std::string::npos);
}

}  // namespace
}  // namespace saflip::sim
