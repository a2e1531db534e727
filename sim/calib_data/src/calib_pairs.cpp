#include "saflip/sim/calib_data/calib_pairs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "saflip/sim/common/random.hpp"
#include "saflip/sim/world/world.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"

namespace saflip::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::Matrix3d rpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string matrix_yaml(const Eigen::Matrix4d& T) {
  std::string s = "{rows: 4, cols: 4, data: [";
  char buf[40];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, "%s%.12g", r + c == 0 ? "" : ", ", T(r, c));
      s += buf;
    }
  }
  return s + "]}";
}

// A board pose in the LiDAR frame (x forward, y left, z up) facing the sensor, drawn per seed.
Eigen::Isometry3d draw_board_pose(Rng& rng, const BoardTarget& b, bool fixed_attitude) {
  // Board x along its width (to the sensor's right), y down, z away from the sensor.
  Eigen::Matrix3d base;
  base.col(0) = -Eigen::Vector3d::UnitY();
  base.col(1) = -Eigen::Vector3d::UnitZ();
  base.col(2) = Eigen::Vector3d::UnitX();
  const double yaw = fixed_attitude ? 0.35 : rng.uniform(-40.0, 40.0) * kDegToRad;
  const double pitch = fixed_attitude ? -0.2 : rng.uniform(-30.0, 30.0) * kDegToRad;
  const double roll = fixed_attitude ? 0.1 : rng.uniform(-20.0, 20.0) * kDegToRad;
  const Eigen::Matrix3d R = rpy(0.0, pitch, yaw) * base * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d centre(rng.uniform(2.2, 3.6), rng.uniform(-0.7, 0.7), rng.uniform(-0.45, 0.35));
  const Eigen::Vector3d mid((b.cols - 1) * 0.5 * b.square_m, (b.rows - 1) * 0.5 * b.square_m, 0.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = centre - R * mid;
  return T;
}

// Every inner corner and the outer board corners inside the image, with a margin.
bool board_in_image(const camera::Intrinsics& cam, const BoardTarget& b, const Eigen::Isometry3d& T_camera_board) {
  const double k[4] = {cam.fx, cam.fy, cam.cx, cam.cy};
  const double x0 = b.min_x_m();
  const double y0 = b.min_y_m();
  const std::array<Eigen::Vector3d, 4> outer = {Eigen::Vector3d(x0, y0, 0), Eigen::Vector3d(x0 + b.width_m(), y0, 0),
                                                Eigen::Vector3d(x0, y0 + b.height_m(), 0),
                                                Eigen::Vector3d(x0 + b.width_m(), y0 + b.height_m(), 0)};
  for (const Eigen::Vector3d& P : outer) {
    const Eigen::Vector3d p = T_camera_board * P;
    double u = 0;
    double v = 0;
    if (!camera::project(cam.model, k, cam.dist.data(), p.data(), u, v) || u < 10 || v < 10 || u > cam.width_px - 11 ||
        v > cam.height_px - 11) {
      return false;
    }
  }
  return true;
}

TriangleMesh scene(const BoardTarget& b, const Eigen::Isometry3d& T_lidar_board) {
  TriangleMesh m;
  auto f = [](const Eigen::Vector3d& p) { return p.cast<float>(); };
  const double x0 = b.min_x_m();
  const double y0 = b.min_y_m();
  const Eigen::Vector3d a = T_lidar_board * Eigen::Vector3d(x0, y0, 0);
  const Eigen::Vector3d bb = T_lidar_board * Eigen::Vector3d(x0 + b.width_m(), y0, 0);
  const Eigen::Vector3d c = T_lidar_board * Eigen::Vector3d(x0 + b.width_m(), y0 + b.height_m(), 0);
  const Eigen::Vector3d d = T_lidar_board * Eigen::Vector3d(x0, y0 + b.height_m(), 0);
  m.add_quad(f(a), f(bb), f(c), f(d), SurfaceKind::kUnknown);
  // Ground 1.5 m below the sensor and a wall 9 m ahead: planes RANSAC must not take for the board.
  m.add_quad({-20, -20, -1.5F}, {20, -20, -1.5F}, {20, 20, -1.5F}, {-20, 20, -1.5F}, SurfaceKind::kGround);
  m.add_quad({9, 20, -1.5F}, {9, -20, -1.5F}, {9, -20, 6}, {9, 20, 6}, SurfaceKind::kFace);
  return m;
}

bool write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot write the scan";
    return false;
  }
  out << "# .PCD v0.7 - saflip sim calib-data (simulated VLP-16, LiDAR frame)\nVERSION 0.7\nFIELDS x y z\n"
         "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
      << pts.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA ascii\n";
  char buf[96];
  for (const auto& p : pts) {
    std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f\n", static_cast<double>(p.x()), static_cast<double>(p.y()),
                  static_cast<double>(p.z()));
    out << buf;
  }
  if (!out) {
    error = path + ": writing the scan failed";
    return false;
  }
  return true;
}

}  // namespace

camera::Intrinsics calib_data_camera() {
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

Eigen::Isometry3d calib_data_T_camera_lidar() {
  Eigen::Matrix3d optical_from_lidar;
  optical_from_lidar << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rpy(1.0 * kDegToRad, -2.0 * kDegToRad, 1.5 * kDegToRad) * optical_from_lidar;
  T.translation() = Eigen::Vector3d(0.02, -0.10, -0.03);
  return T;
}

bool write_calib_data(const CalibDataOptions& opt, std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(opt.output_dir, ec);
  if (ec) {
    error = opt.output_dir + ": cannot create the output folder (" + ec.message() + ")";
    return false;
  }
  const camera::Intrinsics cam = calib_data_camera();
  const Eigen::Isometry3d T_camera_lidar = calib_data_T_camera_lidar();
  RayGrid rays;
  if (!rays.build(cam)) {
    error = "the calib-data camera cannot be inverted over its image";
    return false;
  }
  const auto& vertical = drivers::velodyne::model_info(drivers::velodyne::Model::kVlp16).vertical_deg;
  Rng rng(opt.seed);
  std::string truth = "version: 1\n# saflip sim calib-data: the truth behind the pairs in this folder\n";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "seed: %llu\nrange_noise_m: %g\nboard: {cols: %d, rows: %d, square_m: %g, border_m: %g}\n",
                static_cast<unsigned long long>(opt.seed), opt.range_noise_m, opt.board.cols, opt.board.rows,
                opt.board.square_m, opt.board.border_m);
  truth += buf;
  truth += "T_camera_lidar: " + matrix_yaml(T_camera_lidar.matrix()) + "\nposes:\n";
  for (int i = 0; i < opt.poses; ++i) {
    Eigen::Isometry3d T_lidar_board;
    int tries = 0;
    do {
      T_lidar_board = draw_board_pose(rng, opt.board, opt.fixed_attitude);
    } while (!board_in_image(cam, opt.board, T_camera_lidar * T_lidar_board) && ++tries < 200);
    if (tries >= 200) {
      error = "no board pose fits the image (internal)";
      return false;
    }
    std::snprintf(buf, sizeof buf, "pose%02d", i);
    const std::string name = buf;
    RenderOptions ro;
    ro.seed = opt.seed * 1000 + static_cast<std::uint64_t>(i);
    // Detected-corner scatter grows with the image noise over a floor from blur and anti-aliasing
    // (about 0.06 px): measured by PnP residuals on seeds 1-2, 8 grey levels gave 0.10 px RMS and 16
    // gave 0.18 px, so 17.6 levels give the 0.2 px asked (tests/calib's corner-noise test checks it).
    ro.noise_grey = 88.0 * opt.corner_noise_px;
    std::vector<std::uint8_t> grey;
    render_board(rays, opt.board, T_camera_lidar * T_lidar_board, ro, grey);
    if (!write_png_grey(opt.output_dir + "/" + name + ".png", cam.width_px, cam.height_px, grey, error)) {
      return false;
    }
    std::string world_error;
    const auto world = World::create(scene(opt.board, T_lidar_board), world_error);
    if (!world) {
      error = "the calib-data scene: " + world_error;
      return false;
    }
    std::vector<Ray> rays_l;
    for (int a = 0; a < 1800; ++a) {
      const double az = a * 0.2 * kDegToRad;
      for (float el_deg : vertical) {
        const double el = static_cast<double>(el_deg) * kDegToRad;
        Ray r;
        r.direction =
            Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(az)),
                            static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
        r.t_max = 100.0F;
        rays_l.push_back(r);
      }
    }
    std::vector<RayHit> hits(rays_l.size());
    world->cast_batch(rays_l, hits);
    std::vector<Eigen::Vector3f> pts;
    for (std::size_t k = 0; k < hits.size(); ++k) {
      if (!hits[k].hit()) {
        continue;
      }
      double range = static_cast<double>(hits[k].distance) + opt.range_noise_m * rng.normal();
      range = std::round(range / 0.002) * 0.002;  // the VLP-16 reports 2 mm steps
      pts.push_back((rays_l[k].direction.cast<double>() * range).cast<float>());
    }
    if (!write_pcd(opt.output_dir + "/" + name + ".pcd", pts, error)) {
      return false;
    }
    truth += "  - {name: " + name + ", T_lidar_board: " + matrix_yaml(T_lidar_board.matrix()) + "}\n";
  }
  std::ofstream t(opt.output_dir + "/truth.yaml");
  t << truth;
  std::ofstream c(opt.output_dir + "/camera.yaml");
  std::snprintf(buf, sizeof buf,
                "image_width: %d\nimage_height: %d\ncamera_name: sim_calib_data\n"
                "camera_matrix: {rows: 3, cols: 3, data: [%.10g, 0, %.10g, 0, %.10g, %.10g, 0, 0, 1]}\n",
                cam.width_px, cam.height_px, cam.fx, cam.cx, cam.fy, cam.cy);
  c << buf;
  std::snprintf(buf, sizeof buf,
                "distortion_model: plumb_bob\ndistortion_coefficients: {rows: 1, cols: 5, data: [%.10g, %.10g, "
                "%.10g, %.10g, %.10g]}\n",
                cam.dist[0], cam.dist[1], cam.dist[2], cam.dist[3], cam.dist[4]);
  c << buf;
  if (!t || !c) {
    error = opt.output_dir + ": writing truth.yaml or camera.yaml failed";
    return false;
  }
  return true;
}

}  // namespace saflip::sim
