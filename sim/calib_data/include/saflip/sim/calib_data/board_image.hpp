#pragma once
// Synthetic chessboard images with known truth (issue 12): a board rendered through a camera model
// (saflip::camera, the model saflip-calib fits) - anti-aliased by supersampling every pixel,
// blurred like a lens, with sensor noise - and a minimal PNG writer for them. Host code:
// allocates; O(pixels x supersamples).

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "saflip/camera/camera_model.hpp"

namespace saflip::sim {

/// A chessboard of `cols` x `rows` inner corners (so (cols + 1) x (rows + 1) squares) with a
/// white border. Board frame: inner corner (c, r) at (c * square_m, r * square_m, 0), z out of
/// the back of the board (a camera in front sees it along +z), as saflip::calib::BoardSpec.
struct BoardTarget {
  int cols = 9;
  int rows = 6;
  double square_m = 0.025;
  double border_m = 0.025;  ///< white margin beyond the outer squares
  /// Outer size: the squares plus the border each side.
  [[nodiscard]] double width_m() const { return (cols + 1) * square_m + 2 * border_m; }
  [[nodiscard]] double height_m() const { return (rows + 1) * square_m + 2 * border_m; }
  /// Board-frame x, y of the outer top-left corner.
  [[nodiscard]] double min_x_m() const { return -square_m - border_m; }
  [[nodiscard]] double min_y_m() const { return -square_m - border_m; }
};

struct RenderOptions {
  int supersample = 3;         ///< samples per pixel per axis
  double blur_sigma_px = 0.7;  ///< Gaussian blur (lens and demosaicing)
  double noise_grey = 2.0;     ///< 1-sigma sensor noise, grey levels
  double white = 215.0;
  double black = 35.0;
  double background = 110.0;
  std::uint64_t seed = 1;
};

/// Per-pixel-corner rays of a camera, computed once and shared by every image of that camera.
class RayGrid {
 public:
  /// Unprojects the (w + 1) x (h + 1) pixel corners; false when the model cannot be inverted at
  /// some corner (then rendering is refused). O(pixels).
  bool build(const camera::Intrinsics& cam);
  [[nodiscard]] Eigen::Vector3d ray(double u, double v) const;  ///< bilinear between corners
  [[nodiscard]] const camera::Intrinsics& camera() const { return cam_; }

 private:
  camera::Intrinsics cam_;
  std::vector<Eigen::Vector3f> rays_;
};

/// Renders the board at pose T_camera_board (board point -> camera point). `grey` gets
/// width * height bytes, row-major. O(pixels x supersample^2).
void render_board(const RayGrid& rays, const BoardTarget& board, const Eigen::Isometry3d& T_camera_board,
                  const RenderOptions& opt, std::vector<std::uint8_t>& grey);

/// Writes an 8-bit greyscale PNG (stored, uncompressed deflate blocks: larger files, no zlib).
bool write_png_grey(const std::string& path, int width, int height, const std::vector<std::uint8_t>& grey,
                    std::string& error);

}  // namespace saflip::sim
