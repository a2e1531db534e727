// `saflip-calib lidar-camera`: T_camera_lidar from board poses seen by both sensors (issue 12).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "commands.hpp"
#include "saflip/calib/bundle.hpp"
#include "saflip/calib/corners.hpp"
#include "saflip/calib/lidar_camera.hpp"
#include "saflip/camera/camera_file.hpp"
#include "saflip/sim/point_cloud_io.hpp"

namespace saflip::calib::tool {
namespace {

namespace fs = std::filesystem;

struct LidarCameraArgs {
  std::string intrinsics;
  std::string board = "8x6";
  double square_m = 0.1;
  std::vector<double> board_size_m;
  std::string pairs;
  std::string output;
  std::vector<double> region;
  std::vector<double> camera_mount;
  double min_spread = 0.01;
};

void matrix(YAML::Emitter& e, const char* key, const Eigen::Matrix4d& T) {
  std::vector<double> d;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      d.push_back(T(r, c));
    }
  }
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "rows" << YAML::Value << 4
    << YAML::Key << "cols" << YAML::Value << 4 << YAML::Key << "data" << YAML::Value << YAML::Flow << d << YAML::EndMap;
}

std::vector<double> vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

int run(const LidarCameraArgs& a) {
  const char* who = "saflip-calib lidar-camera: ";
  std::string error;
  camera::CameraFile cam;
  BoardSpec board;
  if (!camera::read_camera_file(a.intrinsics, cam, error) || !parse_board(a.board, a.square_m, board, error)) {
    std::cerr << who << error << "\n";
    return kExitBadInput;
  }
  // The outer size defaults to the squares plus one square of border each side.
  double board_w = (board.cols + 3) * board.square_m;
  double board_h = (board.rows + 3) * board.square_m;
  if (!a.board_size_m.empty()) {
    if (a.board_size_m.size() != 2 || !(a.board_size_m[0] > 0 && a.board_size_m[1] > 0)) {
      std::cerr << who << "--board-size-m: expected W,H in metres, both > 0\n";
      return kExitBadInput;
    }
    board_w = a.board_size_m[0];
    board_h = a.board_size_m[1];
  }
  SegmentOptions seg;
  if (!a.region.empty()) {
    if (a.region.size() != 6 || a.region[0] >= a.region[1] || a.region[2] >= a.region[3] ||
        a.region[4] >= a.region[5]) {
      std::cerr << who << "--region: expected XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX (LiDAR frame, metres, each min < max)\n";
      return kExitBadInput;
    }
    seg.region_min_m = Eigen::Vector3d(a.region[0], a.region[2], a.region[4]);
    seg.region_max_m = Eigen::Vector3d(a.region[1], a.region[3], a.region[5]);
  }
  if (!a.camera_mount.empty() && a.camera_mount.size() != 6) {
    std::cerr << who << "--camera-mount: expected X,Y,Z,ROLL_DEG,PITCH_DEG,YAW_DEG (camera body in base_link)\n";
    return kExitBadInput;
  }
  // Pairs: NAME.png (or .jpg) with NAME.pcd (or .ply).
  std::error_code ec;
  if (!fs::is_directory(a.pairs, ec)) {
    std::cerr << who << "--pairs: " << a.pairs << " is not a folder\n";
    return kExitBadInput;
  }
  std::map<std::string, std::string> images;
  std::map<std::string, std::string> scans;
  for (const auto& e : fs::directory_iterator(a.pairs, ec)) {
    const std::string ext = e.path().extension().string();
    const std::string stem = e.path().stem().string();
    if (ext == ".png" || ext == ".jpg") {
      images[stem] = e.path().string();
    } else if (ext == ".pcd" || ext == ".ply") {
      scans[stem] = e.path().string();
    }
  }
  for (const auto& [stem, path] : images) {
    if (!scans.count(stem)) {
      std::cerr << who << path << ": no scan " << stem << ".pcd or " << stem << ".ply beside it (mismatched pair)\n";
      return kExitBadInput;
    }
  }
  for (const auto& [stem, path] : scans) {
    if (!images.count(stem)) {
      std::cerr << who << path << ": no image " << stem << ".png beside it (mismatched pair)\n";
      return kExitBadInput;
    }
  }
  if (images.empty()) {
    std::cerr << who << "--pairs: " << a.pairs << " holds no NAME.png + NAME.pcd pairs\n";
    return kExitBadInput;
  }
  std::vector<PairObservation> pairs;
  std::vector<std::string> no_board;
  for (const auto& [stem, image] : images) {
    CornerSet one;
    one.board = board;
    std::vector<Eigen::Vector2d> px;
    int w = 0;
    int h = 0;
    error.clear();
    if (!detect_in_image(image, board, px, w, h, error, true)) {
      if (!error.empty()) {
        std::cerr << who << error << "\n";
        return kExitBadInput;
      }
      no_board.push_back(image);
      std::cerr << who << "no " << a.board << " board found in " << image << " (pair skipped)\n";
      continue;
    }
    if (w != cam.intrinsics.width_px || h != cam.intrinsics.height_px) {
      std::cerr << who << image << ": image is " << w << "x" << h << ", " << a.intrinsics << " is for "
                << cam.intrinsics.width_px << "x" << cam.intrinsics.height_px << "\n";
      return kExitBadInput;
    }
    one.width_px = w;
    one.height_px = h;
    one.views.push_back(ViewCorners{image, px});
    SolveResult pnp;
    if (!reproject_with_camera(one, cam.intrinsics, pnp, error)) {
      std::cerr << who << error << "\n";
      return kExitBadInput;
    }
    PairObservation obs;
    obs.name = stem;
    const Eigen::Matrix3d R = pnp.poses[0].q_camera_board.toRotationMatrix();
    obs.camera_plane.n = R.col(2);
    obs.camera_plane.d = obs.camera_plane.n.dot(pnp.poses[0].t_camera_board);
    if (obs.camera_plane.d < 0) {
      obs.camera_plane.n = -obs.camera_plane.n;
      obs.camera_plane.d = -obs.camera_plane.d;
    }
    obs.camera_rms_px = pnp.rms_px;
    sim::PointCloud cloud;
    if (!sim::read_point_cloud(scans[stem], cloud, error)) {
      std::cerr << who << error << "\n";
      return kExitBadInput;
    }
    std::string why;
    if (!find_board_points(cloud.points, board_w, board_h, seg, obs.lidar_pts, obs.lidar_plane, why)) {
      std::cerr << who << scans[stem] << ": " << why << " (check --region and --board-size-m)\n";
      return kExitBadInput;
    }
    pairs.push_back(std::move(obs));
  }
  if (pairs.empty()) {
    std::cerr << who << "no image in " << a.pairs << " shows a " << a.board << " board (" << images.size()
              << " images, first " << images.begin()->second << ")\n";
    return kExitBadInput;
  }
  ExtrinsicResult res;
  if (!solve_extrinsic(pairs, a.min_spread, res, error)) {
    std::cerr << who << a.pairs << ": " << error << "\n";
    return kExitBadInput;
  }
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap << YAML::Key << "version" << YAML::Value << 1;
  matrix(e, "T_camera_lidar", res.T_camera_lidar.matrix());
  e << YAML::Key << "T_camera_lidar_definition" << YAML::Value
    << "p_camera = T_camera_lidar * p_lidar; camera frame as OpenCV's (x right, y down, z forward)";
  if (!a.camera_mount.empty()) {
    const double d = 3.14159265358979323846 / 180.0;
    const auto& m = a.camera_mount;
    Eigen::Isometry3d T_base_body = Eigen::Isometry3d::Identity();
    T_base_body.linear() =
        (Eigen::AngleAxisd(m[5] * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(m[4] * d, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(m[3] * d, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    T_base_body.translation() = Eigen::Vector3d(m[0], m[1], m[2]);
    // Optical axes in the camera body (FLU, looking along x): x right = -y, y down = -z, z = x.
    Eigen::Isometry3d T_body_optical = Eigen::Isometry3d::Identity();
    T_body_optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    const Eigen::Isometry3d T_base_camera = T_base_body * T_body_optical;
    matrix(e, "T_base_camera", T_base_camera.matrix());
    matrix(e, "T_base_lidar", (T_base_camera * res.T_camera_lidar).matrix());
  }
  e << YAML::Key << "std_dev" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rotation_deg" << YAML::Value << YAML::Flow << vec(res.rotation_std_deg);
  e << YAML::Key << "translation_m" << YAML::Value << YAML::Flow << vec(res.translation_std_m);
  e << YAML::Key << "method" << YAML::Value
    << "jackknife over board poses (each board's plane error is shared by its points); about camera x, y, z";
  e << YAML::Key << "per_point_rotation_deg" << YAML::Value << YAML::Flow << vec(res.rotation_std_points_deg);
  e << YAML::Key << "per_point_translation_m" << YAML::Value << YAML::Flow << vec(res.translation_std_points_m);
  e << YAML::EndMap;
  e << YAML::Key << "rms_m" << YAML::Value << res.rms_m;
  e << YAML::Key << "normal_spread" << YAML::Value << res.normal_spread;
  e << YAML::Key << "pairs" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << pairs[i].name << YAML::Key
      << "board_points" << YAML::Value << pairs[i].lidar_pts.size() << YAML::Key << "rms_m" << YAML::Value
      << res.pair_rms_m[i] << YAML::Key << "camera_rms_px" << YAML::Value << pairs[i].camera_rms_px << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "images_without_board" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : no_board) {
    e << s;
  }
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream out(a.output);
  out << e.c_str() << "\n";
  if (!out) {
    std::cerr << who << a.output << ": cannot write the extrinsics file\n";
    return kExitBadInput;
  }
  const Eigen::Matrix4d T = res.T_camera_lidar.matrix();
  std::printf("saflip-calib lidar-camera: %zu pairs, point-to-plane RMS %.4f m\n", pairs.size(), res.rms_m);
  std::printf("  t_camera_lidar %.4f %.4f %.4f m (1 sigma %.4f %.4f %.4f)\n", T(0, 3), T(1, 3), T(2, 3),
              res.translation_std_m.x(), res.translation_std_m.y(), res.translation_std_m.z());
  std::printf("  rotation 1 sigma %.3f %.3f %.3f deg\n", res.rotation_std_deg.x(), res.rotation_std_deg.y(),
              res.rotation_std_deg.z());
  return 0;
}

}  // namespace

void add_lidar_camera_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<LidarCameraArgs>();
  auto* cmd = app.add_subcommand("lidar-camera", "Camera-LiDAR extrinsic from board poses seen by both");
  cmd->add_option("--intrinsics", args->intrinsics, "Camera file (saflip-calib intrinsics' output)")->required();
  cmd->add_option("--board", args->board, "Inner corners COLSxROWS")->capture_default_str();
  cmd->add_option("--square-m", args->square_m, "Square side (m)")->capture_default_str();
  cmd->add_option("--board-size-m", args->board_size_m, "Board outer size W,H (default: squares + one each side)")
      ->delimiter(',');
  cmd->add_option("--pairs", args->pairs, "Folder of NAME.png + NAME.pcd (or .ply) pairs")->required();
  cmd->add_option("--output", args->output, "Extrinsics YAML to write")->required();
  cmd->add_option("--region", args->region, "LiDAR-frame box to search the board in: XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX")
      ->delimiter(',');
  cmd->add_option("--camera-mount", args->camera_mount,
                  "Camera body in base_link: X,Y,Z,ROLL_DEG,PITCH_DEG,YAW_DEG (adds T_base_camera, T_base_lidar)")
      ->delimiter(',');
  cmd->add_option("--min-normal-spread", args->min_spread, "Refuse boards closer to parallel than this")
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace saflip::calib::tool
