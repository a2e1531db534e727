#pragma once
// The calibration target: a chessboard of `cols` x `rows` inner corners with square side
// `square_m`. Corner i lies at column i % cols, row i / cols, at (col * square_m, row * square_m, 0)
// in the board frame - OpenCV's order, so corners from findChessboardCorners match.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace saflip::calib {

struct BoardSpec {
  int cols = 0;
  int rows = 0;
  double square_m = 0.0;
  [[nodiscard]] int corner_count() const { return cols * rows; }
  /// Board-frame position of corner i (z = 0).
  [[nodiscard]] Eigen::Vector3d corner_m(int i) const { return {(i % cols) * square_m, (i / cols) * square_m, 0.0}; }
};

/// Parses "COLSxROWS" (inner corners, each 2..100, unequal: a square board's corner order is
/// ambiguous under a quarter turn). On failure `error` says what was expected.
bool parse_board(const std::string& text, double square_m, BoardSpec& out, std::string& error);

/// A view: the image it came from and its corners in pixels (corner_count() entries, board order).
struct ViewCorners {
  std::string image;
  std::vector<Eigen::Vector2d> px;
};

/// Every view of one calibration with the board and the image size they share.
struct CornerSet {
  BoardSpec board;
  int width_px = 0;
  int height_px = 0;
  std::vector<ViewCorners> views;
};

}  // namespace saflip::calib
