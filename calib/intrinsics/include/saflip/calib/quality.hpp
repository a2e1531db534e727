#pragma once
// What an integrator can rely on: outlier views, image coverage, tilt variety, the projection
// uncertainty over the image, and the gates a calibration must pass. Host code: allocates;
// O(views * corners).

#include <string>
#include <vector>

#include "saflip/calib/bundle.hpp"

namespace saflip::calib {

struct QualityOptions {
  double outlier_ratio = 3.0;  ///< a view whose RMS exceeds this times the median is an outlier
  double max_rms_px = 1.0;     ///< gate: overall RMS
  int coverage_cols = 8;       ///< coverage grid over the image
  int coverage_rows = 6;
  double min_coverage = 0.5;               ///< gate: fraction of grid cells holding a corner of a used view
  int min_views = 8;                       ///< gate: views used
  double min_tilt_deg = 15.0;              ///< a view is tilted when its board normal is this far off the axis
  int min_tilted_views = 3;                ///< gate: that many tilted views ...
  double min_tilt_axis_spread_deg = 30.0;  ///< ... about tilt axes at least this far apart
};

/// Per-view figures beside the solve.
struct ViewQuality {
  double rms_px = 0.0;
  double tilt_deg = 0.0;       ///< angle between the board normal and the optical axis
  double tilt_axis_deg = 0.0;  ///< direction of the axis the board is tilted about, in the image plane [0, 180)
  double distance_m = 0.0;     ///< board origin's distance from the camera
  bool outlier = false;
};

/// Projection uncertainty (1 sigma, pixels: sqrt of the trace of the 2x2 pixel covariance) of a
/// fixed ray under the intrinsics' covariance, on a grid over the image.
struct ProjectionUncertainty {
  int cols = 5;
  int rows = 5;
  std::vector<double> sigma_px;  ///< rows * cols, row-major, from the top-left corner
  double centre_px = 0.0;
  double corners_max_px = 0.0;  ///< worst of the four image corners
  double max_px = 0.0;
};

struct Quality {
  std::vector<ViewQuality> views;
  double median_view_rms_px = 0.0;
  std::vector<int> outlier_views;    ///< indices
  int corner_outliers = 0;           ///< corners with |r| > 3 x RMS (reported, kept)
  std::vector<int> coverage_counts;  ///< coverage_rows * coverage_cols corner counts, row-major
  double coverage = 0.0;             ///< fraction of cells with at least one corner
  int tilted_views = 0;
  double tilt_axis_spread_deg = 0.0;
  ProjectionUncertainty projection;
  std::vector<std::string> failed;    ///< a reason per failed gate; empty: passed
  std::vector<std::string> warnings;  ///< e.g. strongly correlated parameters
};

Quality assess(const CornerSet& set, const SolveOptions& opt, const SolveResult& res, const QualityOptions& q);

/// Views of `set` without the listed indices.
CornerSet without_views(const CornerSet& set, const std::vector<int>& drop);

ProjectionUncertainty projection_uncertainty(const SolveOptions& opt, const SolveResult& res, int cols, int rows);

}  // namespace saflip::calib
