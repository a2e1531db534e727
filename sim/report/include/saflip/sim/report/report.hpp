#pragma once
// report.html of a simulated mission (issue 6, DESIGN 7): one self-contained file (inline CSS
// and SVG, no scripts, nothing fetched) with
//   - the top view: true path, landmarks and captures (coloured by viewing-distance error);
//   - the face unrolled (distance along the face x height) with every image footprint,
//     coloured by its capture's viewing-distance error;
//   - viewing distance over time against d_view;
//   - the forward/side overlap histogram against gamma_H;
//   - the metrics table (metrics.json flattened) and the mission's state changes.
// Host code: allocates; one thread.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "saflip/sim/scoring/score.hpp"

namespace saflip::sim {

/// Unrolls a face onto a plane: a point maps to (s, z), s the arc length along an axis
/// polyline in x-y (e.g. the landmarks or the toe line) of its nearest point on that polyline,
/// z its height. No allocation per call, O(polyline).
class FaceUnroller {
 public:
  explicit FaceUnroller(std::vector<Eigen::Vector2d> axis_xy_m);
  [[nodiscard]] Eigen::Vector2d unroll(const Eigen::Vector3d& p_map_m) const;
  [[nodiscard]] double length_m() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

 private:
  std::vector<Eigen::Vector2d> axis_;
  std::vector<double> cumulative_;
};

/// Colour of a viewing-distance error: green at 0, yellow at 0.75 m, red from 1.5 m (the p95
/// bar); grey when unknown. "#rrggbb".
std::string error_colour(std::optional<double> error_m);

struct ReportCapture {
  double t_s = 0.0;
  core::ViewPose pose;
  std::optional<double> d_true_m;                   // true viewing distance (nullopt: no surface in view)
  std::optional<double> viewing_distance_error_m;   // |d_true - d_view|
  int sweep = -1;                                   // -1: transit or vertical switch
  std::optional<double> forward_overlap;            // with the next capture of its sweep
  std::optional<double> side_overlap;               // best match in the next sweep
  std::vector<Eigen::Vector2d> footprint_unrolled;  // (s, z) polygon; empty when it missed the face
};

struct ReportEvent {
  double t_s = 0.0;
  std::string text;
};

struct ReportData {
  std::string title;
  std::vector<Eigen::Vector3d> path_m;  // true path
  std::vector<Eigen::Vector3d> landmarks_m;
  std::vector<std::vector<Eigen::Vector2d>> top_view_outlines_xy;  // e.g. toe and crest lines
  FaceUnroller unroller{{}};
  std::vector<ReportCapture> captures;
  std::vector<Eigen::Vector2d> viewing_distance_series;  // (t_s, true viewing distance in the frustum)
  double d_view_m = 20.0;
  double gamma_h = 0.8;
  std::vector<double> forward_overlaps;
  std::vector<double> side_overlaps;
  nlohmann::json metrics;  // the metrics.json object
  std::vector<ReportEvent> events;
};

/// Fills captures (error, footprint cast on the true surface and unrolled) and the overlap
/// lists from a flight score; `t0_ns` is the mission start. O(captures x footprint rays).
void add_scored_captures(ReportData& data, const World& world, const ScoringParams& params,
                         std::span<const Capture> captures, const FlightScore& score, std::int64_t t0_ns);

std::string render_report_html(const ReportData& data);
/// Writes report.html. False with a message naming the path on I/O error.
bool write_report_html(const std::string& path, const ReportData& data, std::string& error);

}  // namespace saflip::sim
