#include "saflip/sim/render/renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace saflip::sim {

CameraPose CameraPose::from_view(const core::ViewPose& body, double yaw_in_body_rad) {
  const double yaw = body.yaw_rad + yaw_in_body_rad;
  const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  CameraPose c;
  c.R_map_cam.col(0) = -left;                      // image x: right
  c.R_map_cam.col(1) = -Eigen::Vector3d::UnitZ();  // image y: down
  c.R_map_cam.col(2) = forward;
  c.C_map_m = body.p_map_m;
  return c;
}

namespace {

struct Job {
  const World* world;
  const Intrinsics* camera;
  const RenderOptions* options;
  std::vector<CameraPose> poses;  // one per sub-exposure
  Image* out;
};

double to_srgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30U;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27U;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31U;
  return x;
}

// Standard normal from a pixel's own hash (Box-Muller), so noise does not depend on threads.
double gaussian(std::uint64_t seed, std::uint64_t index) {
  const std::uint64_t h = mix(mix(seed) ^ index);
  const double u1 = (static_cast<double>(h >> 40U) + 0.5) / 16777216.0;
  const double u2 = (static_cast<double>(h & 0xffffffU) + 0.5) / 16777216.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

Eigen::Vector3d sky(const Eigen::Vector3d& dir) {
  const double up = std::clamp(dir.z(), -1.0, 1.0);
  return Eigen::Vector3d(0.55, 0.65, 0.8) * (0.7 + 0.3 * up);
}

void render_rows(void* context, std::size_t row_begin, std::size_t row_end) {
  const Job& job = *static_cast<const Job*>(context);
  const World& world = *job.world;
  const Intrinsics& k = *job.camera;
  const RenderOptions& o = *job.options;
  const int ss = std::max(1, o.supersample);
  const auto width = static_cast<std::size_t>(k.width);
  const std::size_t per_row = width * static_cast<std::size_t>(ss * ss);
  std::vector<Ray> rays(per_row);
  std::vector<RayHit> hits(per_row);
  std::vector<Ray> shadow_rays(per_row);
  std::vector<RayHit> shadow_hits(per_row);
  std::vector<Eigen::Vector3d> accum(width);
  std::vector<Eigen::Vector3d> cam_dirs(per_row);
  const double pixel_angle = 1.0 / std::min(k.fx, k.fy);
  const auto sun = o.sun_dir_map.normalized();
  for (std::size_t row = row_begin; row < row_end; ++row) {
    std::fill(accum.begin(), accum.end(), Eigen::Vector3d::Zero());
    // Camera-frame directions of every sample of this row (shared by the sub-exposures).
    for (std::size_t col = 0; col < width; ++col) {
      for (int sy = 0; sy < ss; ++sy) {
        for (int sx = 0; sx < ss; ++sx) {
          const Eigen::Vector2d uv(static_cast<double>(col) + (sx + 0.5) / ss,
                                   static_cast<double>(row) + (sy + 0.5) / ss);
          cam_dirs[(col * static_cast<std::size_t>(ss) + static_cast<std::size_t>(sy)) * static_cast<std::size_t>(ss) +
                   static_cast<std::size_t>(sx)] = k.ray(uv);
        }
      }
    }
    for (const CameraPose& pose : job.poses) {
      for (std::size_t i = 0; i < per_row; ++i) {
        rays[i].origin_m = pose.C_map_m.cast<float>();
        rays[i].direction = (pose.R_map_cam * cam_dirs[i]).cast<float>();
        rays[i].t_min = 0.01F;
        rays[i].t_max = static_cast<float>(o.max_range_m);
      }
      world.cast_batch(rays, hits);
      for (std::size_t i = 0; i < per_row; ++i) {
        shadow_rays[i] = Ray{};
        shadow_rays[i].t_max = -1.0F;  // no shadow ray unless lit
        if (hits[i].hit()) {
          const Eigen::Vector3f p = rays[i].origin_m + rays[i].direction * hits[i].distance;
          shadow_rays[i].origin_m = p + 0.02F * hits[i].normal;
          shadow_rays[i].direction = sun.cast<float>();
          shadow_rays[i].t_min = 0.0F;
          shadow_rays[i].t_max = o.shadows && hits[i].normal.cast<double>().dot(sun) > 0.0 ? 2000.0F : -1.0F;
        }
      }
      if (o.shadows) {
        world.cast_batch(shadow_rays, shadow_hits);
      }
      for (std::size_t i = 0; i < per_row; ++i) {
        const std::size_t col = i / static_cast<std::size_t>(ss * ss);
        const Eigen::Vector3d dir = rays[i].direction.cast<double>();
        if (!hits[i].hit()) {
          accum[col] += sky(dir);
          continue;
        }
        const Eigen::Vector3d p = (rays[i].origin_m + rays[i].direction * hits[i].distance).cast<double>();
        const Eigen::Vector3d n = hits[i].normal.cast<double>();
        const double cos_view = std::max(0.15, std::abs(n.dot(dir)));
        const double footprint = hits[i].distance * pixel_angle / cos_view;
        const SurfaceKind kind =
            hits[i].triangle < world.mesh().kinds.size() ? world.mesh().kinds[hits[i].triangle] : SurfaceKind::kUnknown;
        const Eigen::Vector3d albedo = surface_albedo(o.texture, p, kind, footprint);
        const double lambert = std::max(0.0, n.dot(sun));
        const bool lit = lambert > 0.0 && (!o.shadows || !shadow_hits[i].hit());
        accum[col] += albedo * (o.ambient + (lit ? o.sun * lambert : 0.0));
      }
    }
    const double samples = static_cast<double>(ss * ss) * static_cast<double>(job.poses.size());
    std::uint8_t* dst = job.out->rgb.data() + row * width * 3;
    for (std::size_t col = 0; col < width; ++col) {
      const Eigen::Vector3d c = accum[col] / samples;
      for (int ch = 0; ch < 3; ++ch) {
        double v = 255.0 * to_srgb(c[ch]);
        if (o.noise_sigma > 0.0) {
          v += o.noise_sigma * gaussian(o.noise_seed, (row * width + col) * 3 + static_cast<std::size_t>(ch));
        }
        dst[col * 3 + static_cast<std::size_t>(ch)] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  }
}

}  // namespace

bool render(const World& world, const Intrinsics& camera, const CameraPose& start, const CameraPose& end,
            const RenderOptions& options, WorkerPool& pool, Image& out, std::string& error) {
  if (!camera.valid(error)) {
    return false;
  }
  Job job{&world, &camera, &options, {}, &out};
  const int steps = std::max(1, options.blur_steps);
  const Eigen::Quaterniond q0(start.R_map_cam);
  const Eigen::Quaterniond q1(end.R_map_cam);
  for (int s = 0; s < steps; ++s) {
    const double t = steps == 1 ? 0.5 : static_cast<double>(s) / (steps - 1);
    CameraPose p;
    p.R_map_cam = q0.slerp(t, q1).toRotationMatrix();
    p.C_map_m = start.C_map_m + t * (end.C_map_m - start.C_map_m);
    job.poses.push_back(p);
  }
  out.width = camera.width;
  out.height = camera.height;
  out.rgb.assign(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height) * 3U, 0);
  pool.run(static_cast<std::size_t>(camera.height), 4, render_rows, &job);
  return true;
}

}  // namespace saflip::sim
