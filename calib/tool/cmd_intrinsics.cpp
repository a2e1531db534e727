// `saflip-calib intrinsics`: detect (or read) the corners, solve, judge, write the camera file
// (and optionally the corners file and report.html).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "saflip/calib/bundle.hpp"
#include "saflip/calib/camera_writer.hpp"
#include "saflip/calib/corners.hpp"
#include "saflip/calib/quality.hpp"
#include "saflip/camera/camera_model.hpp"

namespace saflip::calib::tool {
namespace {

struct IntrinsicsArgs {
  std::vector<std::string> images;
  std::string corners;
  std::string board = "9x6";
  double square_m = 0.025;
  std::string model = "pinhole-radtan5";
  bool fix_aspect_ratio = false;
  bool fix_principal_point = false;
  bool fix_k3 = false;
  bool reject_outliers = false;
  std::string output;
  std::string report;
  std::string camera_name;
  QualityOptions gates;
  bool quiet = false;
};

void print_summary(const CalibrationRecord& rec) {
  const auto& c = rec.result.camera;
  const auto fov = camera::field_of_view(c);
  const auto& s = rec.result.std_dev;
  std::printf("saflip-calib intrinsics: %s, %zu views, %d corners\n", model_name(rec.options).c_str(),
              rec.used.views.size(), rec.result.corners);
  std::printf("  RMS %.6f px (median view %.4f px), %d iterations%s\n", rec.result.rms_px,
              rec.quality.median_view_rms_px, rec.result.iterations, rec.result.converged ? "" : " (not converged)");
  std::printf("  fx %.4f +- %.4f  fy %.4f +- %.4f  cx %.4f +- %.4f  cy %.4f +- %.4f\n", c.fx, s[0], c.fy, s[1], c.cx,
              s[2], c.cy, s[3]);
  std::printf("  distortion %.6g %.6g %.6g %.6g %.6g\n", c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]);
  std::printf("  FOV raw (planner) %.2f x %.2f deg, pinhole formula %.2f x %.2f deg\n", fov.hfov_raw_deg,
              fov.vfov_raw_deg, fov.hfov_pinhole_deg, fov.vfov_pinhole_deg);
  std::printf("  projection 1-sigma: centre %.3f px, image corners up to %.3f px; coverage %.0f %%\n",
              rec.quality.projection.centre_px, rec.quality.projection.corners_max_px, 100.0 * rec.quality.coverage);
  for (int i : rec.quality.outlier_views) {
    std::printf("  outlier view: %s (%.3f px, median %.3f px)%s\n",
                rec.used.views[static_cast<std::size_t>(i)].image.c_str(),
                rec.result.view_rms_px[static_cast<std::size_t>(i)], rec.quality.median_view_rms_px,
                " - rerun with --reject-outliers to drop it");
  }
  for (std::size_t i = 0; i < rec.dropped_outliers.size(); ++i) {
    std::printf("  dropped outlier view: %s (%.3f px)\n", rec.dropped_outliers[i].c_str(),
                rec.dropped_outlier_rms_px[i]);
  }
  for (const auto& w : rec.quality.warnings) {
    std::printf("  warning: %s\n", w.c_str());
  }
}

int run(const IntrinsicsArgs& a) {
  const char* who = "saflip-calib intrinsics: ";
  BoardSpec board;
  SolveOptions opt;
  std::string error;
  if (!parse_board(a.board, a.square_m, board, error) || !parse_model(a.model, opt, error)) {
    std::cerr << who << error << "\n";
    return kExitBadInput;
  }
  opt.fix_aspect_ratio = a.fix_aspect_ratio;
  opt.fix_principal_point = a.fix_principal_point;
  opt.fix_k3 = a.fix_k3;
  if (opt.fix_k3 && opt.model == camera::Model::kFisheye) {
    std::cerr << who << "--fix-k3: the fisheye model has no k3 to fix (use --model pinhole-radtan4)\n";
    return kExitBadInput;
  }
  CalibrationRecord rec;
  CornerSet set;
  if (!a.images.empty()) {
    std::vector<std::string> files;
    DetectReport report;
    if (!expand_images(a.images, files, error) || !detect_corners(files, board, set, report, error)) {
      std::cerr << who << error << "\n";
      return kExitBadInput;
    }
    rec.images_without_board = report.no_board;
    for (const auto& f : report.no_board) {
      std::fprintf(stderr, "%sno %dx%d board found in %s (skipped)\n", who, board.cols, board.rows, f.c_str());
    }
    if (!a.corners.empty() && !write_corners_file(a.corners, set, error)) {
      std::cerr << who << error << "\n";
      return kExitBadInput;
    }
  } else if (!a.corners.empty()) {
    if (!read_corners_file(a.corners, set, error)) {
      std::cerr << who << error << "\n";
      return kExitBadInput;
    }
    if (set.board.cols != board.cols || set.board.rows != board.rows) {
      std::cerr << who << a.corners << ": the corners are of a " << set.board.cols << "x" << set.board.rows
                << " board, --board says " << a.board << "\n";
      return kExitBadInput;
    }
    set.board.square_m = board.square_m;
  } else {
    std::cerr << who << "give --images (to detect the corners) or --corners FILE (to read them)\n";
    return kExitBadInput;
  }
  if (set.views.size() < 3) {
    std::cerr << who << "only " << set.views.size()
              << " view(s) show the board; a calibration needs at least 3 (and the gate asks for " << a.gates.min_views
              << ")\n";
    return kExitBadInput;
  }
  rec.camera_name = a.camera_name.empty() ? std::filesystem::path(a.output).stem().string() : a.camera_name;
  rec.options = opt;
  rec.gates = a.gates;
  SolveResult res;
  if (!solve_intrinsics(set, opt, res, error)) {
    std::cerr << who << error << "\n";
    return kExitBadInput;
  }
  Quality q = assess(set, opt, res, a.gates);
  if (a.reject_outliers && !q.outlier_views.empty()) {
    for (int i : q.outlier_views) {
      rec.dropped_outliers.push_back(set.views[static_cast<std::size_t>(i)].image);
      rec.dropped_outlier_rms_px.push_back(res.view_rms_px[static_cast<std::size_t>(i)]);
    }
    set = without_views(set, q.outlier_views);
    if (set.views.size() < 3 || !solve_intrinsics(set, opt, res, error)) {
      std::cerr << who
                << "after dropping the outlier views: " << (error.empty() ? "fewer than 3 views are left" : error)
                << "\n";
      return kExitBadInput;
    }
    q = assess(set, opt, res, a.gates);
  }
  rec.used = std::move(set);
  rec.result = std::move(res);
  rec.quality = std::move(q);
  if (!a.quiet) {
    print_summary(rec);
  }
  if (!write_camera_file(a.output, rec, error) || (!a.report.empty() && !write_report(a.report, rec, error))) {
    std::cerr << who << error << "\n";
    return kExitBadInput;
  }
  if (!rec.quality.failed.empty()) {
    std::cerr << who << "FAILED quality gates (" << a.output << " is written with saflip.status: failed):\n";
    for (const auto& f : rec.quality.failed) {
      std::cerr << "  - " << f << "\n";
    }
    return kExitGateFailed;
  }
  return 0;
}

}  // namespace

void add_intrinsics_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<IntrinsicsArgs>();
  auto* cmd = app.add_subcommand("intrinsics", "Calibrate a camera's intrinsics from chessboard images");
  cmd->add_option("--images", args->images, "Images: glob patterns ('DIR/*.jpg', quoted), directories or files");
  cmd->add_option("--corners", args->corners,
                  "Corners file: written after detection with --images, read instead of detecting without");
  cmd->add_option("--board", args->board, "Inner corners COLSxROWS")->capture_default_str();
  cmd->add_option("--square-m", args->square_m, "Square side (m)")->capture_default_str();
  cmd->add_option("--model", args->model, "pinhole-radtan5 | pinhole-radtan4 | pinhole-radtan2 | pinhole | fisheye")
      ->capture_default_str();
  cmd->add_flag("--fix-aspect-ratio", args->fix_aspect_ratio, "Hold fy = fx");
  cmd->add_flag("--fix-principal-point", args->fix_principal_point, "Hold the principal point at the image centre");
  cmd->add_flag("--fix-k3", args->fix_k3, "Hold k3 = 0 (advised for lenses under about 70 degrees)");
  cmd->add_flag("--reject-outliers", args->reject_outliers, "Drop outlier views and solve again");
  cmd->add_option("--output", args->output, "Camera file to write (ROS camera_info YAML + saflip section)")->required();
  cmd->add_option("--report", args->report, "report.html to write");
  cmd->add_option("--camera-name", args->camera_name, "camera_name in the file (default: the output's stem)");
  cmd->add_option("--max-rms-px", args->gates.max_rms_px, "Gate: overall RMS")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-coverage", args->gates.min_coverage, "Gate: fraction of the coverage grid with corners")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--min-views", args->gates.min_views, "Gate: views used")
      ->capture_default_str()
      ->check(CLI::Range(3, 100000));
  cmd->add_option("--min-tilt-deg", args->gates.min_tilt_deg, "A view counts as tilted from this angle")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 89.0));
  cmd->add_option("--min-tilted-views", args->gates.min_tilted_views, "Gate: tilted views")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--outlier-ratio", args->gates.outlier_ratio, "Outlier view: RMS above this times the median")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_flag("--quiet", args->quiet, "No summary on stdout");
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace saflip::calib::tool
