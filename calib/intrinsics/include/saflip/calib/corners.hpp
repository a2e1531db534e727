#pragma once
// Chessboard corners: detection in images (OpenCV findChessboardCorners + cornerSubPix, the
// settings of OpenCV's own calibration sample) and the plain corners file, so detection runs once
// and other tools read the same corners. Host code: allocates, reads files.
//
// Corners file (CSV, one corner a line, '#' lines are comments):
//   # saflip-calib corners, version 1
//   # board_cols=9 board_rows=6 square_m=0.025 image_width=640 image_height=480
//   image,corner,u_px,v_px
//   left01.jpg,0,244.17,94.32
// Every view lists all board_cols * board_rows corners, in board order (corner = col + row * cols).

#include <string>
#include <vector>

#include "saflip/calib/board.hpp"

namespace saflip::calib {

/// What detection did per image.
struct DetectReport {
  std::vector<std::string> images;    ///< every image read, in order
  std::vector<std::string> no_board;  ///< images in which the board was not found
};

/// Detects the board in every image (sorted by name). Fails, naming the file, on an image that
/// cannot be read or whose size differs from the first; fails when no image shows the board (the
/// message names the board size asked for). Images without the board are listed in the report
/// and skipped. O(pixels).
bool detect_corners(const std::vector<std::string>& image_paths, const BoardSpec& board, CornerSet& out,
                    DetectReport& report, std::string& error);

/// Corners of one image; false when the board is not found. `error` is set only when the image
/// cannot be read (then the return is false too). Used by `check`.
/// `scaled_window`: shrink cornerSubPix's window to the corner spacing (small, far squares); false keeps
/// OpenCV's sample window (half-size 11) exactly, as `intrinsics` does.
bool detect_in_image(const std::string& path, const BoardSpec& board, std::vector<Eigen::Vector2d>& px, int& width_px,
                     int& height_px, std::string& error, bool scaled_window = false);

bool write_corners_file(const std::string& path, const CornerSet& set, std::string& error);
/// Reads and validates a corners file; `error` names the file and line.
bool read_corners_file(const std::string& path, CornerSet& out, std::string& error);

}  // namespace saflip::calib
