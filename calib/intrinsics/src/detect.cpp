// Detection with OpenCV only (DESIGN 2: calib3d/imgproc/imgcodecs for detection, never for solving).
#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "saflip/calib/corners.hpp"

namespace saflip::calib {

bool detect_in_image(const std::string& path, const BoardSpec& board, std::vector<Eigen::Vector2d>& px, int& width_px,
                     int& height_px, std::string& error, bool scaled_window) {
  px.clear();
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    error = path + ": cannot read the image (" + e.what() + ")";
    return false;
  }
  if (img.empty()) {
    error = path + ": cannot read the image (missing, unreadable or not an image format OpenCV decodes)";
    return false;
  }
  width_px = img.cols;
  height_px = img.rows;
  std::vector<cv::Point2f> corners;
  // The flags and the sub-pixel window and criteria of OpenCV's samples/cpp/calibration.cpp, so
  // the corners are the ones OpenCV's own calibration would use.
  const bool found = cv::findChessboardCorners(img, cv::Size(board.cols, board.rows), corners,
                                               cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found || static_cast<int>(corners.size()) != board.corner_count()) {
    return false;
  }
  // OpenCV's sample refines in a 23 x 23 window (half-size 11), right for squares of 30 px and
  // more; on smaller squares that window reaches the neighbouring corners and drags the estimate,
  // so it shrinks to 40 % of the closest corner spacing.
  double spacing_px = 1e9;
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.cols; ++c) {
      const cv::Point2f& p = corners[static_cast<std::size_t>(r * board.cols + c)];
      if (c + 1 < board.cols) {
        spacing_px = std::min(
            spacing_px, static_cast<double>(cv::norm(p - corners[static_cast<std::size_t>(r * board.cols + c + 1)])));
      }
      if (r + 1 < board.rows) {
        spacing_px = std::min(
            spacing_px, static_cast<double>(cv::norm(p - corners[static_cast<std::size_t>((r + 1) * board.cols + c)])));
      }
    }
  }
  const int half = scaled_window ? std::clamp(static_cast<int>(0.4 * spacing_px), 2, 11) : 11;
  cv::cornerSubPix(img, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
  px.reserve(corners.size());
  for (const cv::Point2f& c : corners) {
    px.emplace_back(c.x, c.y);
  }
  return true;
}

bool detect_corners(const std::vector<std::string>& image_paths, const BoardSpec& board, CornerSet& out,
                    DetectReport& report, std::string& error) {
  std::vector<std::string> paths = image_paths;
  std::sort(paths.begin(), paths.end());
  CornerSet set;
  set.board = board;
  for (const std::string& p : paths) {
    std::vector<Eigen::Vector2d> px;
    int w = 0;
    int h = 0;
    error.clear();
    const bool found = detect_in_image(p, board, px, w, h, error);
    if (!error.empty()) {
      return false;
    }
    if (set.width_px == 0) {
      set.width_px = w;
      set.height_px = h;
    } else if (w != set.width_px || h != set.height_px) {
      error = p + ": image is " + std::to_string(w) + "x" + std::to_string(h) + ", expected " +
              std::to_string(set.width_px) + "x" + std::to_string(set.height_px) + " like " + paths.front() +
              " (one calibration is one camera at one resolution)";
      return false;
    }
    report.images.push_back(p);
    if (!found) {
      report.no_board.push_back(p);
      continue;
    }
    set.views.push_back(ViewCorners{p, std::move(px)});
  }
  if (set.views.empty()) {
    error = "no image shows a " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
            " board of inner corners (" + std::to_string(paths.size()) + " images, first " + paths.front() +
            "); check --board counts inner corners (squares minus one each way)";
    return false;
  }
  out = std::move(set);
  return true;
}

}  // namespace saflip::calib
