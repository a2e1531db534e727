#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <cmath>

#include "saflip/calib/lidar_camera.hpp"

namespace saflip::calib {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// A LiDAR board point must lie on the camera's board plane once moved into the camera frame.
struct PointToPlane {
  Eigen::Vector3d p_lidar;
  Eigen::Vector3d n_camera;
  double d_camera;
  template <typename T>
  bool operator()(const T* q, const T* t, T* r) const {
    const T p[3] = {T(p_lidar.x()), T(p_lidar.y()), T(p_lidar.z())};
    T pc[3];
    ceres::UnitQuaternionRotatePoint(q, p, pc);
    r[0] = T(n_camera.x()) * (pc[0] + t[0]) + T(n_camera.y()) * (pc[1] + t[1]) + T(n_camera.z()) * (pc[2] + t[2]) -
           T(d_camera);
    return true;
  }
};

// Closed form: rotation aligning the normals (Kabsch), translation from n_c . t = d_c - d_l.
Eigen::Isometry3d closed_form(const std::vector<PairObservation>& pairs) {
  Eigen::Matrix3d Hm = Eigen::Matrix3d::Zero();
  for (const auto& p : pairs) {
    Hm += p.lidar_plane.n * p.camera_plane.n.transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(Hm, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  Eigen::MatrixXd A(pairs.size(), 3);
  Eigen::VectorXd b(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) = pairs[i].camera_plane.n.transpose();
    b(static_cast<Eigen::Index>(i)) = pairs[i].camera_plane.d - pairs[i].lidar_plane.d;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = A.colPivHouseholderQr().solve(b);
  return T;
}

struct Solved {
  Eigen::Isometry3d T;
  Eigen::Matrix<double, 6, 6> cov_tangent;  // (rotation tangent, translation), scaled
  bool cov_ok = false;
  double sum_sq = 0.0;
  std::size_t residuals = 0;
};

Solved refine(const std::vector<PairObservation>& pairs, const Eigen::Isometry3d& start, bool covariance) {
  const Eigen::Quaterniond q0(start.linear());
  double q[4] = {q0.w(), q0.x(), q0.y(), q0.z()};
  double t[3] = {start.translation().x(), start.translation().y(), start.translation().z()};
  ceres::Problem problem;
  std::size_t m = 0;
  for (const auto& p : pairs) {
    for (const auto& x : p.lidar_pts) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointToPlane, 1, 4, 3>(
                                   new PointToPlane{x, p.camera_plane.n, p.camera_plane.d}),
                               new ceres::HuberLoss(0.02), q, t);
      ++m;
    }
  }
  problem.SetManifold(q, new ceres::QuaternionManifold);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  Solved s;
  s.T = Eigen::Isometry3d::Identity();
  s.T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  s.T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  s.residuals = m;
  for (const auto& p : pairs) {
    for (const auto& x : p.lidar_pts) {
      const double r = p.camera_plane.n.dot(s.T * x) - p.camera_plane.d;
      s.sum_sq += r * r;
    }
  }
  if (covariance && m > 6) {
    ceres::Covariance::Options co;
    ceres::Covariance cov(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {{q, q}, {q, t}, {t, t}};
    if (cov.Compute(blocks, &problem)) {
      double qq[9];
      double qt[9];
      double tt[9];
      cov.GetCovarianceBlockInTangentSpace(q, q, qq);
      cov.GetCovarianceBlockInTangentSpace(q, t, qt);
      cov.GetCovarianceBlockInTangentSpace(t, t, tt);
      const double sigma2 = s.sum_sq / static_cast<double>(m - 6);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          s.cov_tangent(a, b) = sigma2 * qq[a * 3 + b];
          s.cov_tangent(a, 3 + b) = s.cov_tangent(3 + b, a) = sigma2 * qt[a * 3 + b];
          s.cov_tangent(3 + a, 3 + b) = sigma2 * tt[a * 3 + b];
        }
      }
      s.cov_ok = true;
    }
  }
  return s;
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

double normal_spread(const std::vector<PairObservation>& pairs) {
  if (pairs.empty()) {
    return 0.0;
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& p : pairs) {
    S += p.camera_plane.n * p.camera_plane.n.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  return es.eigenvalues()(0) / static_cast<double>(pairs.size());
}

bool solve_extrinsic(const std::vector<PairObservation>& pairs, double min_spread, ExtrinsicResult& out,
                     std::string& error) {
  if (pairs.size() < 3) {
    error = "fewer than three board poses (" + std::to_string(pairs.size()) +
            "): three non-parallel boards are the least that fix all six degrees of freedom";
    return false;
  }
  ExtrinsicResult res;
  res.normal_spread = normal_spread(pairs);
  if (res.normal_spread < min_spread) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "the board poses are too close to parallel (normal spread %.2g, need %.2g): fewer than three "
                  "non-parallel board poses leave the extrinsic unobservable; turn the board left-right and "
                  "up-down between poses",
                  res.normal_spread, min_spread);
    error = buf;
    return false;
  }
  const Solved full = refine(pairs, closed_form(pairs), true);
  res.T_camera_lidar = full.T;
  res.rms_m = std::sqrt(full.sum_sq / static_cast<double>(std::max<std::size_t>(1, full.residuals)));
  for (const auto& p : pairs) {
    double s = 0.0;
    for (const auto& x : p.lidar_pts) {
      const double r = p.camera_plane.n.dot(full.T * x) - p.camera_plane.d;
      s += r * r;
    }
    res.pair_rms_m.push_back(std::sqrt(s / static_cast<double>(std::max<std::size_t>(1, p.lidar_pts.size()))));
  }
  if (full.cov_ok) {
    for (int a = 0; a < 3; ++a) {
      // QuaternionManifold's tangent is half the rotation angle.
      res.rotation_std_points_deg(a) = 2.0 * std::sqrt(full.cov_tangent(a, a)) * kRadToDeg;
      res.translation_std_points_m(a) = std::sqrt(full.cov_tangent(3 + a, 3 + a));
    }
  }
  // Jackknife over pairs: the points of one board share that board's plane error, which the
  // per-point covariance cannot see (calibration note, section 4, test 4).
  const std::size_t n = pairs.size();
  if (n >= 4) {
    std::vector<Eigen::Vector3d> dr;
    std::vector<Eigen::Vector3d> dt;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<PairObservation> sub;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) {
          sub.push_back(pairs[j]);
        }
      }
      const Solved s = refine(sub, full.T, false);
      dr.push_back(rotation_vector(s.T.linear() * full.T.linear().transpose()));
      dt.push_back(s.T.translation() - full.T.translation());
    }
    Eigen::Vector3d mr = Eigen::Vector3d::Zero();
    Eigen::Vector3d mt = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      mr += dr[i] / static_cast<double>(n);
      mt += dt[i] / static_cast<double>(n);
    }
    Eigen::Vector3d vr = Eigen::Vector3d::Zero();
    Eigen::Vector3d vt = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      vr += (dr[i] - mr).cwiseAbs2();
      vt += (dt[i] - mt).cwiseAbs2();
    }
    const double k = static_cast<double>(n - 1) / static_cast<double>(n);
    res.rotation_std_deg = (k * vr).cwiseSqrt() * kRadToDeg;
    res.translation_std_m = (k * vt).cwiseSqrt();
  }
  out = std::move(res);
  return true;
}

}  // namespace saflip::calib
