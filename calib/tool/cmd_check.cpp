// `saflip-calib check`: the reprojection error of a calibration on images it was not made from -
// the honest figure (a calibration's own RMS flatters it).
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "saflip/calib/bundle.hpp"
#include "saflip/calib/corners.hpp"
#include "saflip/camera/camera_file.hpp"

namespace saflip::calib::tool {
namespace {

struct CheckArgs {
  std::string intrinsics;
  std::vector<std::string> images;
  std::string corners;
  std::string board = "9x6";
  double square_m = 0.025;
  double max_rms_px = 1.0;
};

int run(const CheckArgs& a) {
  const char* who = "saflip-calib check: ";
  std::string error;
  camera::CameraFile cam;
  BoardSpec board;
  if (!camera::read_camera_file(a.intrinsics, cam, error) || !parse_board(a.board, a.square_m, board, error)) {
    std::cerr << who << error << "\n";
    return kExitBadInput;
  }
  CornerSet set;
  if (!a.images.empty()) {
    std::vector<std::string> files;
    DetectReport report;
    if (!expand_images(a.images, files, error) || !detect_corners(files, board, set, report, error)) {
      std::cerr << who << error << "\n";
      return kExitBadInput;
    }
  } else if (!a.corners.empty()) {
    if (!read_corners_file(a.corners, set, error)) {
      std::cerr << who << error << "\n";
      return kExitBadInput;
    }
  } else {
    std::cerr << who << "give --images or --corners\n";
    return kExitBadInput;
  }
  if (set.width_px != cam.intrinsics.width_px || set.height_px != cam.intrinsics.height_px) {
    std::cerr << who << set.views.front().image << ": image is " << set.width_px << "x" << set.height_px << ", "
              << a.intrinsics << " is for " << cam.intrinsics.width_px << "x" << cam.intrinsics.height_px << "\n";
    return kExitBadInput;
  }
  SolveResult res;
  if (!reproject_with_camera(set, cam.intrinsics, res, error)) {
    std::cerr << who << error << "\n";
    return kExitBadInput;
  }
  std::printf("saflip-calib check: %s on %zu views: RMS %.4f px (gate %.3f px)\n", a.intrinsics.c_str(),
              set.views.size(), res.rms_px, a.max_rms_px);
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    std::printf("  %-40s %.4f px\n", set.views[i].image.c_str(), res.view_rms_px[i]);
  }
  if (!(res.rms_px <= a.max_rms_px)) {
    std::cerr << who << "FAILED: RMS " << res.rms_px << " px on fresh images exceeds " << a.max_rms_px << " px\n";
    return kExitGateFailed;
  }
  return 0;
}

}  // namespace

void add_check_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CheckArgs>();
  auto* cmd = app.add_subcommand("check", "Reprojection error of a camera file on images it was not made from");
  cmd->add_option("--intrinsics", args->intrinsics, "Camera file (saflip-calib intrinsics' output)")->required();
  cmd->add_option("--images", args->images, "Images: glob patterns, directories or files");
  cmd->add_option("--corners", args->corners, "Corners file instead of images");
  cmd->add_option("--board", args->board, "Inner corners COLSxROWS")->capture_default_str();
  cmd->add_option("--square-m", args->square_m, "Square side (m)")->capture_default_str();
  cmd->add_option("--max-rms-px", args->max_rms_px, "Gate: RMS on these images")->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace saflip::calib::tool
