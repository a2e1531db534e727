#pragma once
// Writes the camera file (DESIGN 8): ROS camera_info keys, then the `saflip:` section with both
// field-of-view definitions labelled, RMS, per-view figures, standard deviations, counts,
// outliers, coverage and the gates' verdict. saflip::camera::read_camera_file reads it back.
// Host code: allocates, writes one file.

#include <string>
#include <vector>

#include "saflip/calib/bundle.hpp"
#include "saflip/calib/quality.hpp"

namespace saflip::calib {

/// Everything one `intrinsics` run found, for the camera file and report.html.
struct CalibrationRecord {
  std::string camera_name;
  SolveOptions options;
  QualityOptions gates;
  CornerSet used;  ///< the views the final solve used
  SolveResult result;
  Quality quality;
  std::vector<std::string> images_without_board;
  std::vector<std::string> dropped_outliers;  ///< views removed by --reject-outliers
  std::vector<double> dropped_outlier_rms_px;
};

/// The YAML text.
std::string camera_yaml(const CalibrationRecord& rec);
bool write_camera_file(const std::string& path, const CalibrationRecord& rec, std::string& error);

/// report.html: per-view RMS, residual vectors over the image, corner coverage, FOV, uncertainty.
std::string report_html(const CalibrationRecord& rec);
bool write_report(const std::string& path, const CalibrationRecord& rec, std::string& error);

}  // namespace saflip::calib
