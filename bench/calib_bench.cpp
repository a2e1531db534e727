// BM_CalibSolve/<solver>: the intrinsics solve on OpenCV's 13 left images' corners (detected once,
// outside the timing), saflip-calib's Zhang + Ceres bundle adjustment beside OpenCV's
// calibrateCamera on the very same corners, default model and flags (DESIGN 9: same RMS to 1e-3
// px, no slower). calibrateCamera is only the baseline; the product never calls it. The counter
// rms_px shows both reach the same minimum.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <string>

#include "saflip/calib/bundle.hpp"
#include "saflip/calib/corners.hpp"

namespace {

namespace c = saflip::calib;

const c::CornerSet& left_corners() {
  static const c::CornerSet set = [] {
    std::vector<std::string> images;
    for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
      char name[32];
      std::snprintf(name, sizeof name, "left%02d.jpg", i);
      images.push_back(std::string(SAFLIP_SHARED_DATA) + "/calib/opencv-left/" + name);
    }
    c::CornerSet s;
    c::DetectReport report;
    std::string error;
    if (!c::detect_corners(images, c::BoardSpec{9, 6, 0.025}, s, report, error)) {
      std::fprintf(stderr, "calib_bench: %s\n", error.c_str());
    }
    return s;
  }();
  return set;
}

void BM_CalibSolve_saflip(benchmark::State& state) {
  const c::CornerSet& set = left_corners();
  if (set.views.empty()) {
    state.SkipWithError("OpenCV's left images not found under SAFLIP_SHARED_DATA");
    return;
  }
  c::SolveResult res;
  std::string error;
  for (auto _ : state) {
    if (!c::solve_intrinsics(set, c::SolveOptions{}, res, error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::ClobberMemory();  // the solve writes res; DoNotOptimize on a double member misreads it with GCC
  }
  state.counters["rms_px"] = res.rms_px;
  state.counters["fx"] = res.camera.fx;
}

void BM_CalibSolve_opencv(benchmark::State& state) {
  const c::CornerSet& set = left_corners();
  if (set.views.empty()) {
    state.SkipWithError("OpenCV's left images not found under SAFLIP_SHARED_DATA");
    return;
  }
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  for (const c::ViewCorners& v : set.views) {
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p;
    for (int i = 0; i < set.board.corner_count(); ++i) {
      const Eigen::Vector3d P = set.board.corner_m(i);
      o.emplace_back(static_cast<float>(P.x()), static_cast<float>(P.y()), 0.0F);
      p.emplace_back(static_cast<float>(v.px[static_cast<std::size_t>(i)].x()),
                     static_cast<float>(v.px[static_cast<std::size_t>(i)].y()));
    }
    obj.push_back(std::move(o));
    img.push_back(std::move(p));
  }
  double rms = 0.0;
  cv::Mat K;
  for (auto _ : state) {
    cv::Mat dist;
    std::vector<cv::Mat> rv;
    std::vector<cv::Mat> tv;
    K = cv::Mat::eye(3, 3, CV_64F);
    // The overload with standard deviations: saflip's solve computes its covariance too.
    cv::Mat std_intrinsics;
    cv::Mat std_extrinsics;
    cv::Mat per_view;
    rms = cv::calibrateCamera(obj, img, cv::Size(set.width_px, set.height_px), K, dist, rv, tv, std_intrinsics,
                              std_extrinsics, per_view, 0);
    benchmark::DoNotOptimize(rms);
  }
  state.counters["rms_px"] = rms;
  state.counters["fx"] = K.at<double>(0, 0);
}

BENCHMARK(BM_CalibSolve_saflip)->Name("BM_CalibSolve/saflip")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CalibSolve_opencv)->Name("BM_CalibSolve/opencv")->Unit(benchmark::kMillisecond);

}  // namespace
