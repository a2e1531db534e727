#include "saflip/calib/zhang.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace saflip::calib {
namespace {

// Hartley's normalisation: centroid to the origin, mean distance sqrt(2).
Eigen::Matrix3d normalising_transform(const std::vector<Eigen::Vector2d>& p) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& x : p) {
    c += x;
  }
  c /= static_cast<double>(p.size());
  double d = 0.0;
  for (const auto& x : p) {
    d += (x - c).norm();
  }
  d /= static_cast<double>(p.size());
  const double s = d > 0.0 ? std::sqrt(2.0) / d : 1.0;
  Eigen::Matrix3d T;
  T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return T;
}

// Zhang's v_ij row: h_i^T B h_j = v_ij . b, b = (B11, B12, B22, B13, B23, B33).
Eigen::Matrix<double, 1, 6> v_row(const Eigen::Matrix3d& H, int i, int j) {
  const Eigen::Vector3d hi = H.col(i);
  const Eigen::Vector3d hj = H.col(j);
  Eigen::Matrix<double, 1, 6> v;
  v << hi(0) * hj(0), hi(0) * hj(1) + hi(1) * hj(0), hi(1) * hj(1), hi(2) * hj(0) + hi(0) * hj(2),
      hi(2) * hj(1) + hi(1) * hj(2), hi(2) * hj(2);
  return v;
}

// The full closed form: B up to scale from V b = 0, plus the zero-skew row (B12 = 0).
bool full_closed_form(const std::vector<Eigen::Matrix3d>& Hs, ZhangGuess& g) {
  if (Hs.size() < 3) {
    return false;
  }
  Eigen::MatrixXd V(2 * Hs.size() + 1, 6);
  for (std::size_t k = 0; k < Hs.size(); ++k) {
    // Scale each homography so no view dominates the least squares.
    const Eigen::Matrix3d H = Hs[k] / Hs[k].col(0).norm();
    V.row(static_cast<Eigen::Index>(2 * k)) = v_row(H, 0, 1);
    V.row(static_cast<Eigen::Index>(2 * k + 1)) = v_row(H, 0, 0) - v_row(H, 1, 1);
  }
  V.row(V.rows() - 1) << 0, 1e3, 0, 0, 0, 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(V, Eigen::ComputeFullV);
  Eigen::Matrix<double, 6, 1> b = svd.matrixV().col(5);
  if (b(0) < 0.0) {
    b = -b;  // B is positive definite up to the sign of the null vector
  }
  const double B11 = b(0);
  const double B12 = b(1);
  const double B22 = b(2);
  const double B13 = b(3);
  const double B23 = b(4);
  const double B33 = b(5);
  const double den = B11 * B22 - B12 * B12;
  if (!(B11 > 0.0 && den > 0.0)) {
    return false;
  }
  const double v0 = (B12 * B13 - B11 * B23) / den;
  const double lambda = B33 - (B13 * B13 + v0 * (B12 * B13 - B11 * B23)) / B11;
  if (!(lambda / B11 > 0.0) || !(lambda * B11 / den > 0.0)) {
    return false;
  }
  const double alpha = std::sqrt(lambda / B11);
  const double beta = std::sqrt(lambda * B11 / den);
  const double gamma = -B12 * alpha * alpha * beta / lambda;
  const double u0 = gamma * v0 / beta - B13 * alpha * alpha / lambda;
  g.fx = alpha;
  g.fy = beta;
  g.cx = u0;
  g.cy = v0;
  return std::isfinite(alpha) && std::isfinite(beta) && std::isfinite(u0) && std::isfinite(v0);
}

// Principal point known: with the homographies moved to it and zero skew, the constraints are
// linear in (1/fx^2, 1/fy^2) (what OpenCV's initCameraMatrix2D solves too).
bool centred_closed_form(const std::vector<Eigen::Matrix3d>& Hs, const Eigen::Vector2d& pp, ZhangGuess& g) {
  if (Hs.empty()) {
    return false;
  }
  Eigen::Matrix3d Tinv;
  Tinv << 1, 0, -pp.x(), 0, 1, -pp.y(), 0, 0, 1;
  Eigen::MatrixXd A(2 * Hs.size(), 2);
  Eigen::VectorXd y(2 * Hs.size());
  for (std::size_t k = 0; k < Hs.size(); ++k) {
    Eigen::Matrix3d H = Tinv * Hs[k];
    H /= H.col(0).norm();
    const auto r = static_cast<Eigen::Index>(2 * k);
    // h1^T B h2 = 0 and h1^T B h1 - h2^T B h2 = 0 with B = diag(a, c, 1).
    A(r, 0) = H(0, 0) * H(0, 1);
    A(r, 1) = H(1, 0) * H(1, 1);
    y(r) = -H(2, 0) * H(2, 1);
    A(r + 1, 0) = H(0, 0) * H(0, 0) - H(0, 1) * H(0, 1);
    A(r + 1, 1) = H(1, 0) * H(1, 0) - H(1, 1) * H(1, 1);
    y(r + 1) = -(H(2, 0) * H(2, 0) - H(2, 1) * H(2, 1));
  }
  const Eigen::Vector2d ac = A.colPivHouseholderQr().solve(y);
  if (!(ac(0) > 0.0 && ac(1) > 0.0)) {
    return false;
  }
  g.fx = 1.0 / std::sqrt(ac(0));
  g.fy = 1.0 / std::sqrt(ac(1));
  g.cx = pp.x();
  g.cy = pp.y();
  return std::isfinite(g.fx) && std::isfinite(g.fy);
}

}  // namespace

bool board_homography(const BoardSpec& board, const std::vector<Eigen::Vector2d>& px, Eigen::Matrix3d& H) {
  const std::size_t n = px.size();
  if (n < 4 || static_cast<int>(n) != board.corner_count()) {
    return false;
  }
  std::vector<Eigen::Vector2d> obj(n);
  for (std::size_t i = 0; i < n; ++i) {
    obj[i] = board.corner_m(static_cast<int>(i)).head<2>();
  }
  const Eigen::Matrix3d To = normalising_transform(obj);
  const Eigen::Matrix3d Ti = normalising_transform(px);
  Eigen::MatrixXd A(2 * n, 9);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d X = To * obj[i].homogeneous();
    const Eigen::Vector3d x = Ti * px[i].homogeneous();
    const auto r = static_cast<Eigen::Index>(2 * i);
    A.row(r) << X(0), X(1), 1, 0, 0, 0, -x(0) * X(0), -x(0) * X(1), -x(0);
    A.row(r + 1) << 0, 0, 0, X(0), X(1), 1, -x(1) * X(0), -x(1) * X(1), -x(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  H = Ti.inverse() * Hn * To;
  if (std::abs(H(2, 2)) > 0.0) {
    H /= H(2, 2);
  }
  return H.allFinite() && svd.singularValues()(7) > 1e-12;
}

ViewPose pose_from_homography(const Eigen::Matrix3d& K, const Eigen::Matrix3d& H) {
  const Eigen::Matrix3d M = K.inverse() * H;
  double lambda = 1.0 / M.col(0).norm();
  if (M(2, 2) * lambda < 0.0) {
    lambda = -lambda;  // the board is in front of the camera: t_z > 0
  }
  const Eigen::Vector3d r1 = lambda * M.col(0);
  const Eigen::Vector3d r2 = lambda * M.col(1);
  Eigen::Matrix3d R;
  R.col(0) = r1;
  R.col(1) = r2;
  R.col(2) = r1.cross(r2);
  // The nearest rotation (noise makes r1, r2 not quite orthonormal).
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d Rn = svd.matrixU() * svd.matrixV().transpose();
  if (Rn.determinant() < 0.0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) = -U.col(2);
    Rn = U * svd.matrixV().transpose();
  }
  ViewPose p;
  p.q_camera_board = Eigen::Quaterniond(Rn);
  p.t_camera_board = lambda * M.col(2);
  return p;
}

bool zhang_initial_guess(const CornerSet& set, bool fix_aspect_ratio, const Eigen::Vector2d* principal_point,
                         ZhangGuess& out) {
  std::vector<Eigen::Matrix3d> Hs;
  for (const ViewCorners& v : set.views) {
    Eigen::Matrix3d H;
    if (!board_homography(set.board, v.px, H)) {
      return false;
    }
    Hs.push_back(H);
  }
  ZhangGuess g;
  const Eigen::Vector2d centre((set.width_px - 1) * 0.5, (set.height_px - 1) * 0.5);
  bool ok = false;
  if (principal_point == nullptr) {
    ok = full_closed_form(Hs, g);
    // A principal point far from the centre means the views did not constrain it (too few, too
    // alike): the bundle adjustment starts better from the centre.
    ok = ok && std::abs(g.cx - centre.x()) < 0.25 * set.width_px && std::abs(g.cy - centre.y()) < 0.25 * set.height_px;
    g.full = ok;
  }
  if (!ok) {
    ok = centred_closed_form(Hs, principal_point != nullptr ? *principal_point : centre, g);
    g.full = false;
  }
  if (!ok) {
    return false;
  }
  if (fix_aspect_ratio) {
    g.fx = g.fy = std::sqrt(g.fx * g.fy);
  }
  Eigen::Matrix3d K;
  K << g.fx, 0, g.cx, 0, g.fy, g.cy, 0, 0, 1;
  for (const Eigen::Matrix3d& H : Hs) {
    g.poses.push_back(pose_from_homography(K, H));
  }
  out = std::move(g);
  return true;
}

}  // namespace saflip::calib
