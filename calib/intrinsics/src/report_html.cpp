// report.html: one self-contained page (inline SVG, no scripts) an integrator reads beside the
// camera file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "saflip/calib/camera_writer.hpp"

namespace saflip::calib {
namespace {

std::string num(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// Bar chart of the per-view RMS with the outlier threshold.
void view_rms_svg(std::ostringstream& h, const CalibrationRecord& rec) {
  const auto& v = rec.quality.views;
  const int bar = 28;
  const int width = 60 + bar * static_cast<int>(v.size());
  const int height = 220;
  double top = rec.gates.outlier_ratio * rec.quality.median_view_rms_px;
  for (const auto& x : v) {
    top = std::max(top, x.rms_px);
  }
  top = top > 0 ? top * 1.1 : 1.0;
  auto y = [&](double r) { return 180.0 - 170.0 * r / top; };
  h << "<svg width='" << width << "' height='" << height << "' xmlns='http://www.w3.org/2000/svg'>";
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double x0 = 50.0 + bar * static_cast<double>(i);
    h << "<rect x='" << num(x0 + 3, 1) << "' y='" << num(y(v[i].rms_px), 1) << "' width='" << bar - 6 << "' height='"
      << num(180.0 - y(v[i].rms_px), 1) << "' fill='" << (v[i].outlier ? "#c33" : "#47a") << "'><title>"
      << escape(rec.used.views[i].image) << ": " << num(v[i].rms_px) << " px</title></rect>";
    h << "<text x='" << num(x0 + bar / 2.0, 1) << "' y='196' font-size='9' text-anchor='middle'>" << i << "</text>";
  }
  const double thr = rec.gates.outlier_ratio * rec.quality.median_view_rms_px;
  h << "<line x1='45' x2='" << width << "' y1='" << num(y(thr), 1) << "' y2='" << num(y(thr), 1)
    << "' stroke='#c33' stroke-dasharray='4 3'/>";
  h << "<text x='2' y='" << num(y(thr), 1) << "' font-size='9'>" << num(thr, 2) << "</text>";
  h << "<text x='2' y='14' font-size='9'>" << num(top, 2) << " px</text><text x='2' y='184' font-size='9'>0</text>";
  h << "<text x='50' y='214' font-size='10'>view index (red: outlier, above " << num(rec.gates.outlier_ratio, 1)
    << " x median)</text></svg>";
}

// The image with every corner's residual vector, magnified, and the coverage grid.
void residual_svg(std::ostringstream& h, const CalibrationRecord& rec) {
  const int w = rec.used.width_px;
  const int ht = rec.used.height_px;
  const double s = 640.0 / w;
  const double gain = 20.0;
  h << "<svg width='" << num(w * s, 0) << "' height='" << num(ht * s, 0)
    << "' xmlns='http://www.w3.org/2000/svg' style='background:#f4f4f4;border:1px solid #999'>";
  const int gc = rec.gates.coverage_cols;
  const int gr = rec.gates.coverage_rows;
  for (int r = 0; r < gr; ++r) {
    for (int c = 0; c < gc; ++c) {
      const int n = rec.quality.coverage_counts[static_cast<std::size_t>(r * gc + c)];
      h << "<rect x='" << num(c * w * s / gc, 1) << "' y='" << num(r * ht * s / gr, 1) << "' width='"
        << num(w * s / gc, 1) << "' height='" << num(ht * s / gr, 1) << "' fill='" << (n > 0 ? "#dfe" : "#fdd")
        << "' stroke='#bbb'/>";
    }
  }
  for (std::size_t i = 0; i < rec.used.views.size(); ++i) {
    const bool outlier = rec.quality.views[i].outlier;
    for (std::size_t c = 0; c < rec.used.views[i].px.size(); ++c) {
      const auto& p = rec.used.views[i].px[c];
      const auto& r = rec.result.residual_px[i][c];
      h << "<line x1='" << num(p.x() * s, 1) << "' y1='" << num(p.y() * s, 1) << "' x2='"
        << num((p.x() + gain * r.x()) * s, 1) << "' y2='" << num((p.y() + gain * r.y()) * s, 1) << "' stroke='"
        << (outlier ? "#c33" : "#236") << "' stroke-width='1'/>";
    }
  }
  h << "</svg><p>Residual vectors (projected minus detected) magnified " << num(gain, 0)
    << " times, red for outlier views; green cells hold at least one corner (coverage "
    << num(100.0 * rec.quality.coverage, 0) << " %).</p>";
}

}  // namespace

std::string report_html(const CalibrationRecord& rec) {
  const camera::Intrinsics& c = rec.result.camera;
  const camera::FieldOfView fov = camera::field_of_view(c);
  const Quality& q = rec.quality;
  std::ostringstream h;
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>saflip-calib: " << escape(rec.camera_name)
    << "</title><style>body{font-family:sans-serif;max-width:960px;margin:1em auto}td,th{padding:2px "
       "8px;text-align:right}th{text-align:left}.bad{color:#c33}.ok{color:#292}</style></head><body>";
  h << "<h1>Camera calibration: " << escape(rec.camera_name) << "</h1>";
  if (q.failed.empty()) {
    h << "<p class='ok'><b>Passed every quality gate.</b></p>";
  } else {
    h << "<p class='bad'><b>FAILED:</b></p><ul class='bad'>";
    for (const auto& f : q.failed) {
      h << "<li>" << escape(f) << "</li>";
    }
    h << "</ul>";
  }
  for (const auto& w : q.warnings) {
    h << "<p>Warning: " << escape(w) << "</p>";
  }
  h << "<h2>Result</h2><table><tr><th>model</th><td>" << escape(model_name(rec.options)) << "</td></tr>";
  h << "<tr><th>RMS</th><td>" << num(rec.result.rms_px, 4) << " px over " << rec.result.corners << " corners, "
    << rec.used.views.size() << " views</td></tr>";
  const auto names = parameter_names(c.model);
  const std::array<double, 9> p = {c.fx, c.fy, c.cx, c.cy, c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]};
  for (std::size_t a = 0; a < 9; ++a) {
    if (names[a][0] == '-') {
      continue;
    }
    h << "<tr><th>" << names[a] << "</th><td>" << num(p[a], 5) << "</td><td>";
    if (rec.result.covariance_ok && rec.result.std_dev[a] > 0) {
      h << "&plusmn; " << num(rec.result.std_dev[a], 5);
    } else {
      h << "fixed";
    }
    h << "</td></tr>";
  }
  h << "</table><h2>Field of view</h2><table><tr><th></th><th>horizontal</th><th>vertical</th></tr>";
  h << "<tr><th>raw image, through the distortion (planner uses this)</th><td>" << num(fov.hfov_raw_deg, 2)
    << "&deg;</td><td>" << num(fov.vfov_raw_deg, 2) << "&deg;</td></tr>";
  h << "<tr><th>pinhole formula 2 atan(w / 2f) (undistorted image)</th><td>" << num(fov.hfov_pinhole_deg, 2)
    << "&deg;</td><td>" << num(fov.vfov_pinhole_deg, 2) << "&deg;</td></tr></table>";
  h << "<h2>Projection uncertainty</h2><p>1&sigma; of a fixed ray's pixel under the intrinsics' covariance: centre "
    << num(q.projection.centre_px, 3) << " px, image corners up to " << num(q.projection.corners_max_px, 3)
    << " px.</p><table>";
  for (int r = 0; r < q.projection.rows; ++r) {
    h << "<tr>";
    for (int col = 0; col < q.projection.cols; ++col) {
      const std::size_t i = static_cast<std::size_t>(r * q.projection.cols + col);
      h << "<td>" << (i < q.projection.sigma_px.size() ? num(q.projection.sigma_px[i], 3) : "-") << "</td>";
    }
    h << "</tr>";
  }
  h << "</table><h2>Per-view RMS</h2>";
  view_rms_svg(h, rec);
  h << "<table><tr><th>#</th><th>image</th><th>RMS px</th><th>tilt &deg;</th><th>distance m</th></tr>";
  for (std::size_t i = 0; i < q.views.size(); ++i) {
    h << "<tr" << (q.views[i].outlier ? " class='bad'" : "") << "><td>" << i << "</td><th>"
      << escape(rec.used.views[i].image) << "</th><td>" << num(q.views[i].rms_px) << "</td><td>"
      << num(q.views[i].tilt_deg, 1) << "</td><td>" << num(q.views[i].distance_m, 3) << "</td></tr>";
  }
  h << "</table>";
  if (!rec.dropped_outliers.empty()) {
    h << "<p>Dropped as outliers (--reject-outliers): ";
    for (std::size_t i = 0; i < rec.dropped_outliers.size(); ++i) {
      h << escape(rec.dropped_outliers[i]) << " (" << num(rec.dropped_outlier_rms_px[i]) << " px) ";
    }
    h << "</p>";
  }
  h << "<h2>Residuals and coverage</h2>";
  residual_svg(h, rec);
  h << "</body></html>\n";
  return h.str();
}

bool write_report(const std::string& path, const CalibrationRecord& rec, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot write the report";
    return false;
  }
  out << report_html(rec);
  out.flush();
  if (!out) {
    error = path + ": writing the report failed";
    return false;
  }
  return true;
}

}  // namespace saflip::calib
