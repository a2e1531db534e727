#include "saflip/calib/quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace saflip::calib {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

__attribute__((format(printf, 1, 2))) std::string fmt(const char* f, ...) {
  char buf[320];
  va_list args;
  va_start(args, f);
  std::vsnprintf(buf, sizeof buf, f, args);
  va_end(args);
  return buf;
}

}  // namespace

CornerSet without_views(const CornerSet& set, const std::vector<int>& drop) {
  CornerSet out = set;
  out.views.clear();
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    if (std::find(drop.begin(), drop.end(), static_cast<int>(i)) == drop.end()) {
      out.views.push_back(set.views[i]);
    }
  }
  return out;
}

ProjectionUncertainty projection_uncertainty(const SolveOptions& opt, const SolveResult& res, int cols, int rows) {
  ProjectionUncertainty pu;
  pu.cols = cols;
  pu.rows = rows;
  if (!res.covariance_ok) {
    return pu;
  }
  const camera::Intrinsics& cam = res.camera;
  std::array<double, 9> p0 = {cam.fx,      cam.fy,      cam.cx,      cam.cy,     cam.dist[0],
                              cam.dist[1], cam.dist[2], cam.dist[3], cam.dist[4]};
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double u = -0.5 + cam.width_px * c / static_cast<double>(cols - 1);
      const double v = -0.5 + cam.height_px * r / static_cast<double>(rows - 1);
      std::array<double, 3> ray{};
      double sigma = NAN;
      if (camera::unproject(cam, u, v, ray)) {
        // d(pixel)/d(parameter) for the fixed ray, by central differences.
        Eigen::Matrix<double, 2, 9> J = Eigen::Matrix<double, 2, 9>::Zero();
        bool ok = true;
        for (std::size_t a = 0; a < 9 && ok; ++a) {
          if (!res.is_free[a]) {
            continue;
          }
          const double h = 1e-6 * std::max(1.0, std::abs(p0[a]));
          std::array<double, 9> pp = p0;
          std::array<double, 9> pm = p0;
          pp[a] += h;
          pm[a] -= h;
          const camera::Intrinsics cp = camera_from_parameters(cam, opt, pp);
          const camera::Intrinsics cm = camera_from_parameters(cam, opt, pm);
          const double kp[4] = {cp.fx, cp.fy, cp.cx, cp.cy};
          const double km[4] = {cm.fx, cm.fy, cm.cx, cm.cy};
          double up = 0;
          double vp = 0;
          double um = 0;
          double vm = 0;
          ok = camera::project(cam.model, kp, cp.dist.data(), ray.data(), up, vp) &&
               camera::project(cam.model, km, cm.dist.data(), ray.data(), um, vm);
          J(0, static_cast<Eigen::Index>(a)) = (up - um) / (2 * h);
          J(1, static_cast<Eigen::Index>(a)) = (vp - vm) / (2 * h);
        }
        if (ok) {
          // With a fixed aspect ratio the covariance's fy row repeats fx's; fy's column of J is
          // zero (fy follows fx inside camera_from_parameters), so nothing is counted twice.
          const Eigen::Matrix2d S = J * res.covariance * J.transpose();
          sigma = std::sqrt(std::max(0.0, S.trace()));
        }
      }
      pu.sigma_px.push_back(sigma);
    }
  }
  auto at = [&](int r, int c) { return pu.sigma_px[static_cast<std::size_t>(r * cols + c)]; };
  pu.centre_px = at(rows / 2, cols / 2);
  pu.corners_max_px = std::max({at(0, 0), at(0, cols - 1), at(rows - 1, 0), at(rows - 1, cols - 1)});
  for (double s : pu.sigma_px) {
    pu.max_px = std::isfinite(s) ? std::max(pu.max_px, s) : pu.max_px;
  }
  return pu;
}

Quality assess(const CornerSet& set, const SolveOptions& opt, const SolveResult& res, const QualityOptions& qo) {
  Quality q;
  q.median_view_rms_px = median(res.view_rms_px);
  std::vector<double> axes;
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    ViewQuality v;
    v.rms_px = res.view_rms_px[i];
    const Eigen::Matrix3d R = res.poses[i].q_camera_board.toRotationMatrix();
    const Eigen::Vector3d n = R.col(2);  // board normal in the camera frame
    v.tilt_deg = std::acos(std::min(1.0, std::abs(n.z()))) * kRadToDeg;
    // The board turns about the axis perpendicular to the normal's image-plane part.
    double axis = std::atan2(n.x(), -n.y()) * kRadToDeg;
    axis = std::fmod(axis + 360.0, 180.0);
    v.tilt_axis_deg = axis;
    v.distance_m = res.poses[i].t_camera_board.norm();
    v.outlier = v.rms_px > qo.outlier_ratio * q.median_view_rms_px;
    if (v.outlier) {
      q.outlier_views.push_back(static_cast<int>(i));
    }
    if (v.tilt_deg >= qo.min_tilt_deg) {
      ++q.tilted_views;
      axes.push_back(axis);
    }
    q.views.push_back(v);
  }
  // Spread of tilt axes: the largest angular distance between two tilted views' axes (mod 180).
  for (std::size_t a = 0; a < axes.size(); ++a) {
    for (std::size_t b = a + 1; b < axes.size(); ++b) {
      double dd = std::abs(axes[a] - axes[b]);
      dd = std::min(dd, 180.0 - dd);
      q.tilt_axis_spread_deg = std::max(q.tilt_axis_spread_deg, dd);
    }
  }
  q.coverage_counts.assign(static_cast<std::size_t>(qo.coverage_cols * qo.coverage_rows), 0);
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    for (std::size_t c = 0; c < set.views[i].px.size(); ++c) {
      const Eigen::Vector2d& x = set.views[i].px[c];
      const int gc =
          std::clamp(static_cast<int>((x.x() + 0.5) / set.width_px * qo.coverage_cols), 0, qo.coverage_cols - 1);
      const int gr =
          std::clamp(static_cast<int>((x.y() + 0.5) / set.height_px * qo.coverage_rows), 0, qo.coverage_rows - 1);
      ++q.coverage_counts[static_cast<std::size_t>(gr * qo.coverage_cols + gc)];
      if (res.residual_px[i][c].norm() > 3.0 * res.rms_px) {
        ++q.corner_outliers;
      }
    }
  }
  const auto covered = std::count_if(q.coverage_counts.begin(), q.coverage_counts.end(), [](int n) { return n > 0; });
  q.coverage = static_cast<double>(covered) / static_cast<double>(q.coverage_counts.size());
  q.projection = projection_uncertainty(opt, res, 5, 5);

  if (!(res.rms_px <= qo.max_rms_px)) {
    q.failed.push_back(fmt("RMS %.3f px exceeds the gate %.3f px (blurred images, a bent board, or the wrong model)",
                           res.rms_px, qo.max_rms_px));
  }
  if (q.coverage < qo.min_coverage) {
    q.failed.push_back(
        fmt("corners cover %.0f %% of the image grid, the gate is %.0f %%: show the board near the "
            "edges and corners of the image too",
            100.0 * q.coverage, 100.0 * qo.min_coverage));
  }
  if (static_cast<int>(set.views.size()) < qo.min_views) {
    q.failed.push_back(fmt("%zu views used, the gate is %d", set.views.size(), qo.min_views));
  }
  if (q.tilted_views < qo.min_tilted_views || q.tilt_axis_spread_deg < qo.min_tilt_axis_spread_deg) {
    q.failed.push_back(
        fmt("%d views tilted by at least %.0f deg, about axes spread over %.0f deg: tilt the "
            "board both left-right and up-down (the focal length is unobservable from fronto-parallel "
            "views)",
            q.tilted_views, qo.min_tilt_deg, q.tilt_axis_spread_deg));
  }
  if (!res.covariance_ok) {
    q.warnings.push_back("the covariance could not be computed (a parameter is unobservable from these views)");
  } else {
    const auto names = parameter_names(opt.model);
    for (int a = 0; a < 9; ++a) {
      for (int b = a + 1; b < 9; ++b) {
        const double sa = res.std_dev[static_cast<std::size_t>(a)];
        const double sb = res.std_dev[static_cast<std::size_t>(b)];
        if (!res.is_free[static_cast<std::size_t>(a)] || !res.is_free[static_cast<std::size_t>(b)] || sa <= 0 ||
            sb <= 0) {
          continue;
        }
        const double rho = res.covariance(a, b) / (sa * sb);
        if (std::abs(rho) > 0.95) {
          char buf[200];
          // fx-fy: narrow views cannot tell the two focal lengths apart; k2-k3: the polynomial has
          // more terms than a lens under about 70 degrees needs.
          const char* advice = a == 0 && b == 1 ? "--fix-aspect-ratio if the pixels are square"
                               : b == 8 && opt.model == camera::Model::kPinholeRadtan
                                   ? "--fix-k3"
                                   : "more tilted views near the image edges";
          std::snprintf(buf, sizeof buf, "%s and %s are correlated (%.2f): consider %s",
                        names[static_cast<std::size_t>(a)], names[static_cast<std::size_t>(b)], rho, advice);
          q.warnings.emplace_back(buf);
        }
      }
    }
  }
  return q;
}

}  // namespace saflip::calib
