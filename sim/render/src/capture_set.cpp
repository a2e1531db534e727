#include "saflip/sim/render/capture_set.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "saflip/sim/render/png_io.hpp"

namespace saflip::sim {
namespace {

template <typename T>
void put(std::ofstream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);  // the PLY header says little-endian
}

bool make_dir(const std::string& path, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) {
    error = path + ": cannot create the folder: " + ec.message();
    return false;
  }
  return true;
}

bool finish(std::ofstream& out, const std::string& path, std::string& error) {
  out.flush();
  if (!out) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace

std::string capture_image_name(std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "capture_%04zu.png", i + 1);
  return buf;
}

void colmap_pose(const CameraPose& pose, Eigen::Quaterniond& q_cw, Eigen::Vector3d& t_cw) {
  const Eigen::Matrix3d R_cw = pose.R_map_cam.transpose();
  q_cw = Eigen::Quaterniond(R_cw).normalized();
  if (q_cw.w() < 0.0) {
    q_cw.coeffs() *= -1.0;
  }
  t_cw = -R_cw * pose.C_map_m;
}

bool write_mesh_ply(const std::string& path, const TriangleMesh& mesh, std::string& error) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    error = path + ": cannot create the file";
    return false;
  }
  out << "ply\nformat binary_little_endian 1.0\ncomment saflip simulated world, map frame (ENU), metres\n"
      << "element vertex " << mesh.vertices_m.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles.size() << "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const auto& v : mesh.vertices_m) {
    put(out, v.x());
    put(out, v.y());
    put(out, v.z());
  }
  for (const auto& t : mesh.triangles) {
    put(out, static_cast<std::uint8_t>(3));
    put(out, t[0]);
    put(out, t[1]);
    put(out, t[2]);
  }
  return finish(out, path, error);
}

bool write_points_ply(const std::string& path, std::span<const Eigen::Vector3d> points,
                      std::span<const Eigen::Vector3d> normals, std::span<const double> scalar,
                      const std::string& scalar_name, std::string& error) {
  const bool with_normals = normals.size() == points.size() && !points.empty();
  const bool with_scalar = scalar.size() == points.size() && !points.empty();
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    error = path + ": cannot create the file";
    return false;
  }
  out << "ply\nformat binary_little_endian 1.0\ncomment saflip, map frame (ENU), metres\n"
      << "element vertex " << points.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_normals) {
    out << "property float nx\nproperty float ny\nproperty float nz\n";
  }
  if (with_scalar) {
    out << "property float " << scalar_name << "\n";
  }
  out << "end_header\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      put(out, static_cast<float>(points[i][k]));
    }
    if (with_normals) {
      for (int k = 0; k < 3; ++k) {
        put(out, static_cast<float>(normals[i][k]));
      }
    }
    if (with_scalar) {
      put(out, static_cast<float>(scalar[i]));
    }
  }
  return finish(out, path, error);
}

bool write_capture_set(const std::string& out_dir, const World& world, std::span<const CaptureView> views,
                       std::span<const SurfaceSample> roi, const CaptureSetOptions& options, WorkerPool& pool,
                       std::string& error) {
  if (!options.camera.valid(error)) {
    error = "camera: " + error;
    return false;
  }
  for (const char* sub : {"/images", "/colmap", "/truth"}) {
    if (!make_dir(out_dir + sub, error)) {
      return false;
    }
  }
  // The camera model and the poses first: a failed render still leaves them for inspection.
  const std::string cameras_path = out_dir + "/colmap/cameras.txt";
  const std::string images_path = out_dir + "/colmap/images.txt";
  const std::string points_path = out_dir + "/colmap/points3D.txt";
  const std::string csv_path = out_dir + "/captures_images.csv";
  std::ofstream cameras(cameras_path);
  std::ofstream images(images_path);
  std::ofstream points(points_path);
  std::ofstream csv(csv_path);
  if (!cameras || !images || !points || !csv) {
    error = out_dir + ": cannot create the capture-set files (colmap/, captures_images.csv)";
    return false;
  }
  cameras << "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
          << "1 " << options.camera.colmap_camera() << "\n";
  images << "# Image list with two lines of data per image:\n"
         << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
         << "# saflip: true capture poses, world = map (ENU, metres)\n";
  points << "# 3D point list (empty: COLMAP triangulates)\n";
  csv << "image,name,t_s,x_m,y_m,z_m,yaw_deg,sweep,qw,qx,qy,qz,tx,ty,tz\n";
  char line[512];
  for (std::size_t i = 0; i < views.size(); ++i) {
    const CameraPose pose = CameraPose::from_view(views[i].pose, options.camera_yaw_in_body_rad);
    Eigen::Quaterniond q;
    Eigen::Vector3d t;
    colmap_pose(pose, q, t);
    const std::string name = capture_image_name(i);
    std::snprintf(line, sizeof line, "%zu %.12g %.12g %.12g %.12g %.12g %.12g %.12g 1 %s\n\n", i + 1, q.w(), q.x(),
                  q.y(), q.z(), t.x(), t.y(), t.z(), name.c_str());
    images << line;
    std::snprintf(line, sizeof line, "%zu,%s,%.6f,%.6f,%.6f,%.6f,%.4f,%d,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                  i + 1, name.c_str(), static_cast<double>(views[i].t_ns - options.t0_ns) * 1e-9,
                  views[i].pose.p_map_m.x(), views[i].pose.p_map_m.y(), views[i].pose.p_map_m.z(),
                  views[i].pose.yaw_rad * 180.0 / 3.14159265358979323846, views[i].sweep, q.w(), q.x(), q.y(), q.z(),
                  t.x(), t.y(), t.z());
    csv << line;
  }
  if (!finish(cameras, cameras_path, error) || !finish(images, images_path, error) ||
      !finish(points, points_path, error) || !finish(csv, csv_path, error)) {
    return false;
  }
  std::vector<Eigen::Vector3d> roi_p;
  std::vector<Eigen::Vector3d> roi_n;
  for (const auto& s : roi) {
    roi_p.push_back(s.p_map_m);
    roi_n.push_back(s.normal);
  }
  if (!write_points_ply(out_dir + "/truth/roi_points.ply", roi_p, roi_n, {}, "", error) ||
      !write_mesh_ply(out_dir + "/truth/mesh.ply", world.mesh(), error)) {
    return false;
  }
  Image image;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const CaptureView& v = views[i];
    const CameraPose start = CameraPose::from_view(v.pose, options.camera_yaw_in_body_rad);
    CameraPose end = start;
    if (options.exposure_s > 0.0 && options.render.blur_steps > 1) {
      core::ViewPose moved = v.pose;
      moved.p_map_m += v.v_map_m_s * options.exposure_s;
      moved.yaw_rad += v.yaw_rate_rad_s * options.exposure_s;
      end = CameraPose::from_view(moved, options.camera_yaw_in_body_rad);
    }
    RenderOptions ro = options.render;
    ro.noise_seed = options.render.noise_seed * 1000003ULL + i;
    if (!render(world, options.camera, start, end, ro, pool, image, error)) {
      error = "camera: " + error;
      return false;
    }
    if (!write_png(out_dir + "/images/" + capture_image_name(i), image, error)) {
      return false;
    }
    if (options.progress) {
      options.progress(i + 1, views.size());
    }
  }
  return true;
}

}  // namespace saflip::sim
