#include "saflip/sim/run/capture_images.hpp"

#include <unistd.h>
#include <algorithm>
#include <cstdio>

#include "saflip/sim/render/capture_set.hpp"

namespace saflip::sim {

bool write_capture_images(const SimMission& mission, const World& world, std::span<const Capture> captures,
                          std::span<const Eigen::Vector3d> true_path_m, std::int64_t t0_ns, std::int64_t step_ns,
                          std::span<const SurfaceSample> roi, const std::string& out_dir, std::string& error) {
  std::vector<CaptureView> views;
  views.reserve(captures.size());
  for (const Capture& c : captures) {
    CaptureView v;
    v.t_ns = c.t_ns;
    v.pose = c.pose;
    v.sweep = c.sweep;
    if (true_path_m.size() >= 2 && step_ns > 0) {
      const auto i = static_cast<std::size_t>(
          std::clamp<std::int64_t>((c.t_ns - t0_ns) / step_ns, 1, static_cast<std::int64_t>(true_path_m.size()) - 1));
      v.v_map_m_s = (true_path_m[i] - true_path_m[i - 1]) / (static_cast<double>(step_ns) * 1e-9);
    }
    views.push_back(v);
  }
  const core::ViewParams& view = mission.mission.params.view;
  CaptureSetOptions o;
  if (mission.sim.camera) {
    // The calibrated camera, scaled to the rendered size: the field of view and the distortion (in
    // normalised coordinates) stay the lens's.
    o.camera = *mission.sim.camera;
    const double sx = static_cast<double>(mission.sim.image_width) / o.camera.width;
    const double sy = static_cast<double>(mission.sim.image_height) / o.camera.height;
    o.camera.width = mission.sim.image_width;
    o.camera.height = mission.sim.image_height;
    o.camera.fx *= sx;
    o.camera.cx *= sx;
    o.camera.fy *= sy;
    o.camera.cy *= sy;
  } else {
    o.camera = Intrinsics::from_fov(view.hfov_rad, view.vfov_rad, mission.sim.image_width, mission.sim.image_height);
  }
  o.camera_yaw_in_body_rad = view.camera_yaw_rad;
  o.render.texture.seed = mission.sim.seed * 31 + 7;
  o.render.noise_sigma = mission.sim.image_noise;
  o.render.noise_seed = mission.sim.seed;
  o.render.supersample = mission.sim.image_supersample;
  o.exposure_s = mission.sim.exposure_s;
  o.render.blur_steps = mission.sim.exposure_s > 0.0 ? 5 : 1;
  o.t0_ns = t0_ns;
  const bool tty = isatty(STDERR_FILENO) != 0;
  o.progress = [tty](std::size_t done, std::size_t total) {
    if (tty) {
      std::fprintf(stderr, "\r  rendering captures %zu / %zu", done, total);
      if (done == total) {
        std::fprintf(stderr, "\n");
      }
    }
  };
  WorkerPool pool(0);
  return write_capture_set(out_dir, world, views, roi, o, pool, error);
}

}  // namespace saflip::sim
