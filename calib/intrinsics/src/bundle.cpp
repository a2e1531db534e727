#include "saflip/calib/bundle.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>

namespace saflip::calib {
namespace {

// One corner's reprojection residual (2 values, pixels). Parameter blocks: intrinsics (fx, fy, cx,
// cy), distortion (5 slots), the view's rotation (w, x, y, z) and translation.
struct CornerCost {
  camera::Model model;
  bool fix_aspect_ratio;
  double X;
  double Y;
  double u;
  double v;

  template <typename T>
  bool operator()(const T* k, const T* d, const T* q, const T* t, T* r) const {
    const T P[3] = {T(X), T(Y), T(0.0)};
    T p[3];
    ceres::UnitQuaternionRotatePoint(q, P, p);
    p[0] += t[0];
    p[1] += t[1];
    p[2] += t[2];
    const T kk[4] = {k[0], fix_aspect_ratio ? k[0] : k[1], k[2], k[3]};
    T up;
    T vp;
    if (!camera::project(model, kk, d, p, up, vp)) {
      return false;
    }
    r[0] = up - T(u);
    r[1] = vp - T(v);
    return true;
  }
};

}  // namespace

bool parse_model(const std::string& text, SolveOptions& opt, std::string& error) {
  if (text == "pinhole-radtan5" || text == "pinhole-radtan") {
    opt.model = camera::Model::kPinholeRadtan;
    opt.distortion_count = 5;
  } else if (text == "pinhole-radtan4") {
    opt.model = camera::Model::kPinholeRadtan;
    opt.distortion_count = 4;
  } else if (text == "pinhole-radtan2") {
    opt.model = camera::Model::kPinholeRadtan;
    opt.distortion_count = 2;
  } else if (text == "pinhole") {
    opt.model = camera::Model::kPinholeRadtan;
    opt.distortion_count = 0;
  } else if (text == "fisheye") {
    opt.model = camera::Model::kFisheye;
    opt.distortion_count = 4;
  } else {
    error = "--model: expected one of pinhole-radtan5, pinhole-radtan4, pinhole-radtan2, pinhole, fisheye; got '" +
            text + "'";
    return false;
  }
  return true;
}

std::string model_name(const SolveOptions& opt) {
  if (opt.model == camera::Model::kFisheye) {
    return "fisheye";
  }
  const int n = opt.fix_k3 ? std::min(opt.distortion_count, 4) : opt.distortion_count;
  return n == 0 ? "pinhole" : "pinhole-radtan" + std::to_string(n);
}

std::array<const char*, 9> parameter_names(camera::Model m) {
  if (m == camera::Model::kFisheye) {
    return {"fx", "fy", "cx", "cy", "k1", "k2", "k3", "k4", "-"};
  }
  return {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
}

camera::Intrinsics camera_from_parameters(const camera::Intrinsics& base, const SolveOptions& opt,
                                          const std::array<double, 9>& p) {
  camera::Intrinsics c = base;
  c.fx = p[0];
  c.fy = opt.fix_aspect_ratio ? p[0] : p[1];
  c.cx = p[2];
  c.cy = p[3];
  for (std::size_t i = 0; i < 5; ++i) {
    c.dist[i] = p[4 + i];
  }
  return c;
}

bool solve_intrinsics(const CornerSet& set, const SolveOptions& opt, SolveResult& out, std::string& error) {
  SolveResult res;
  const Eigen::Vector2d centre((set.width_px - 1) * 0.5, (set.height_px - 1) * 0.5);
  if (!zhang_initial_guess(set, opt.fix_aspect_ratio, opt.fix_principal_point ? &centre : nullptr, res.initial)) {
    error =
        "the closed-form initial guess found no camera: the views are degenerate (too few, or all the board "
        "at one attitude)";
    return false;
  }
  // Which of the 5 distortion slots are free.
  std::array<bool, 5> dist_free{};
  if (opt.model == camera::Model::kFisheye) {
    for (int i = 0; i < std::min(opt.distortion_count, 4); ++i) {
      dist_free[static_cast<std::size_t>(i)] = true;
    }
  } else {
    const int n = opt.distortion_count;
    dist_free = {n >= 2, n >= 2, n >= 4, n >= 4, n >= 5 && !opt.fix_k3};
    if (n == 1) {
      dist_free[0] = true;
    }
  }
  std::array<double, 4> k = {res.initial.fx, res.initial.fy, res.initial.cx, res.initial.cy};
  std::array<double, 5> d{};
  std::vector<std::array<double, 4>> q(set.views.size());
  std::vector<std::array<double, 3>> t(set.views.size());
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    const ViewPose& p = res.initial.poses[i];
    q[i] = {p.q_camera_board.w(), p.q_camera_board.x(), p.q_camera_board.y(), p.q_camera_board.z()};
    t[i] = {p.t_camera_board.x(), p.t_camera_board.y(), p.t_camera_board.z()};
  }

  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    for (int c = 0; c < set.board.corner_count(); ++c) {
      const Eigen::Vector3d P = set.board.corner_m(c);
      const Eigen::Vector2d& x = set.views[i].px[static_cast<std::size_t>(c)];
      auto* cost = new ceres::AutoDiffCostFunction<CornerCost, 2, 4, 5, 4, 3>(
          new CornerCost{opt.model, opt.fix_aspect_ratio, P.x(), P.y(), x.x(), x.y()});
      problem.AddResidualBlock(cost, nullptr, k.data(), d.data(), q[i].data(), t[i].data());
    }
    problem.SetManifold(q[i].data(), new ceres::QuaternionManifold);
  }
  std::vector<int> k_fixed;
  if (opt.fix_aspect_ratio) {
    k_fixed.push_back(1);  // fy follows fx inside the cost
  }
  if (opt.fix_principal_point) {
    k_fixed.push_back(2);
    k_fixed.push_back(3);
  }
  if (!k_fixed.empty()) {
    problem.SetManifold(k.data(), new ceres::SubsetManifold(4, k_fixed));
  }
  std::vector<int> d_fixed;
  for (int i = 0; i < 5; ++i) {
    if (!dist_free[static_cast<std::size_t>(i)]) {
      d_fixed.push_back(i);
    }
  }
  if (d_fixed.size() == 5) {
    problem.SetParameterBlockConstant(d.data());
  } else if (!d_fixed.empty()) {
    problem.SetManifold(d.data(), new ceres::SubsetManifold(5, d_fixed));
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = opt.max_iterations;
  so.num_threads = opt.threads;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    error = "the bundle adjustment failed: " + summary.message;
    return false;
  }
  res.iterations = static_cast<int>(summary.iterations.size());
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.solver_report = summary.BriefReport();

  std::array<double, 9> params = {k[0], k[1], k[2], k[3], d[0], d[1], d[2], d[3], d[4]};
  camera::Intrinsics base;
  base.model = opt.model;
  base.width_px = set.width_px;
  base.height_px = set.height_px;
  res.camera = camera_from_parameters(base, opt, params);
  res.is_free = {true,
                 !opt.fix_aspect_ratio,
                 !opt.fix_principal_point,
                 !opt.fix_principal_point,
                 dist_free[0],
                 dist_free[1],
                 dist_free[2],
                 dist_free[3],
                 dist_free[4]};

  // Residuals per corner and view.
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    ViewPose p;
    p.q_camera_board = Eigen::Quaterniond(q[i][0], q[i][1], q[i][2], q[i][3]).normalized();
    p.t_camera_board = Eigen::Vector3d(t[i][0], t[i][1], t[i][2]);
    res.poses.push_back(p);
    std::vector<Eigen::Vector2d> r;
    double view_sq = 0.0;
    for (int c = 0; c < set.board.corner_count(); ++c) {
      const Eigen::Vector3d P = set.board.corner_m(c);
      const CornerCost cc{opt.model,
                          opt.fix_aspect_ratio,
                          P.x(),
                          P.y(),
                          set.views[i].px[static_cast<std::size_t>(c)].x(),
                          set.views[i].px[static_cast<std::size_t>(c)].y()};
      double rr[2] = {NAN, NAN};
      cc(k.data(), d.data(), q[i].data(), t[i].data(), rr);
      r.emplace_back(rr[0], rr[1]);
      view_sq += rr[0] * rr[0] + rr[1] * rr[1];
    }
    sum_sq += view_sq;
    res.view_rms_px.push_back(std::sqrt(view_sq / set.board.corner_count()));
    res.residual_px.push_back(std::move(r));
  }
  res.corners = static_cast<int>(set.views.size()) * set.board.corner_count();
  res.rms_px = std::sqrt(sum_sq / res.corners);
  int free_intrinsics = 0;
  for (bool f : res.is_free) {
    free_intrinsics += f ? 1 : 0;
  }
  res.free_parameters = free_intrinsics + 6 * static_cast<int>(set.views.size());

  // Covariance of the intrinsics, scaled by the residual variance per residual (not per point:
  // OpenCV's per-point figure is sqrt(2 n - p) / sqrt(n - p) times larger, calibration note 2).
  const int dof = 2 * res.corners - res.free_parameters;
  if (dof > 0 && opt.covariance) {
    ceres::Covariance::Options co;
    // SPARSE_QR (Ceres' default): about 20 times faster than DENSE_SVD here; it refuses a
    // rank-deficient Jacobian, which is then reported as unobservable.
    co.algorithm_type = ceres::SPARSE_QR;
    co.num_threads = opt.threads;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{k.data(), k.data()}};
    const bool dist_varies = d_fixed.size() < 5;
    if (dist_varies) {
      blocks.emplace_back(k.data(), d.data());
      blocks.emplace_back(d.data(), d.data());
    }
    if (cov.Compute(blocks, &problem)) {
      const double sigma2 = sum_sq / dof;
      double kk[16];
      double kd[20] = {};
      double dd[25] = {};
      bool ok = cov.GetCovarianceBlock(k.data(), k.data(), kk);
      if (dist_varies) {
        ok = ok && cov.GetCovarianceBlock(k.data(), d.data(), kd) && cov.GetCovarianceBlock(d.data(), d.data(), dd);
      }
      if (ok) {
        Eigen::Matrix<double, 9, 9> C = Eigen::Matrix<double, 9, 9>::Zero();
        for (int a = 0; a < 4; ++a) {
          for (int b = 0; b < 4; ++b) {
            C(a, b) = kk[a * 4 + b];
          }
          for (int b = 0; b < 5; ++b) {
            C(a, 4 + b) = C(4 + b, a) = kd[a * 5 + b];
          }
        }
        for (int a = 0; a < 5; ++a) {
          for (int b = 0; b < 5; ++b) {
            C(4 + a, 4 + b) = dd[a * 5 + b];
          }
        }
        if (opt.fix_aspect_ratio) {
          // fy is fx: its row and column are fx's.
          C.row(1) = C.row(0);
          C.col(1) = C.col(0);
        }
        res.covariance = sigma2 * C;
        res.covariance_ok = res.covariance.allFinite();
        for (int a = 0; a < 9; ++a) {
          res.std_dev[static_cast<std::size_t>(a)] = std::sqrt(std::max(0.0, res.covariance(a, a)));
        }
      }
    }
  }
  out = std::move(res);
  return true;
}

bool reproject_with_camera(const CornerSet& set, const camera::Intrinsics& cam, SolveResult& out, std::string& error) {
  SolveResult res;
  res.camera = cam;
  std::array<double, 4> k = {cam.fx, cam.fy, cam.cx, cam.cy};
  std::array<double, 5> d = cam.dist;
  double sum_sq = 0.0;
  for (const ViewCorners& view : set.views) {
    // The corners' rays, as points on the plane z = 1, give the board-to-ray homography (K = I).
    std::vector<Eigen::Vector2d> xn;
    for (const Eigen::Vector2d& x : view.px) {
      std::array<double, 3> ray{};
      if (!camera::unproject(cam, x.x(), x.y(), ray) || !(ray[2] > 1e-6)) {
        error = view.image + ": a corner lies where the camera model cannot be inverted";
        return false;
      }
      xn.emplace_back(ray[0] / ray[2], ray[1] / ray[2]);
    }
    Eigen::Matrix3d H;
    if (!board_homography(set.board, xn, H)) {
      error = view.image + ": degenerate corners";
      return false;
    }
    const ViewPose p0 = pose_from_homography(Eigen::Matrix3d::Identity(), H);
    std::array<double, 4> q = {p0.q_camera_board.w(), p0.q_camera_board.x(), p0.q_camera_board.y(),
                               p0.q_camera_board.z()};
    std::array<double, 3> t = {p0.t_camera_board.x(), p0.t_camera_board.y(), p0.t_camera_board.z()};
    ceres::Problem::Options po;
    po.manifold_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    std::vector<CornerCost> costs;
    for (int c = 0; c < set.board.corner_count(); ++c) {
      const Eigen::Vector3d P = set.board.corner_m(c);
      const Eigen::Vector2d& x = view.px[static_cast<std::size_t>(c)];
      costs.push_back(CornerCost{cam.model, false, P.x(), P.y(), x.x(), x.y()});
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CornerCost, 2, 4, 5, 4, 3>(new CornerCost(costs.back())),
                               nullptr, k.data(), d.data(), q.data(), t.data());
    }
    problem.SetParameterBlockConstant(k.data());
    problem.SetParameterBlockConstant(d.data());
    problem.SetManifold(q.data(), new ceres::QuaternionManifold);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 50;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) {
      error = view.image + ": the pose solve failed: " + summary.message;
      return false;
    }
    ViewPose p;
    p.q_camera_board = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    p.t_camera_board = Eigen::Vector3d(t[0], t[1], t[2]);
    res.poses.push_back(p);
    std::vector<Eigen::Vector2d> r;
    double view_sq = 0.0;
    for (const CornerCost& cc : costs) {
      double rr[2] = {NAN, NAN};
      cc(k.data(), d.data(), q.data(), t.data(), rr);
      r.emplace_back(rr[0], rr[1]);
      view_sq += rr[0] * rr[0] + rr[1] * rr[1];
    }
    sum_sq += view_sq;
    res.view_rms_px.push_back(std::sqrt(view_sq / set.board.corner_count()));
    res.residual_px.push_back(std::move(r));
  }
  res.corners = static_cast<int>(set.views.size()) * set.board.corner_count();
  res.rms_px = res.corners > 0 ? std::sqrt(sum_sq / res.corners) : 0.0;
  out = std::move(res);
  return true;
}

}  // namespace saflip::calib
