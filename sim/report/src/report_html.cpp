// report.html: four SVG plots, the metrics table and the event list in one file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "saflip/sim/report/report.hpp"
#include "saflip/sim/report/svg.hpp"

namespace saflip::sim {
namespace {

using svg::escape;
using svg::num;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) {
      return;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return !(hi >= lo); }
  void pad(double f, double min_pad) {
    if (empty()) {
      lo = 0.0;
      hi = 1.0;
    }
    const double p = std::max((hi - lo) * f, min_pad);
    lo -= p;
    hi += p;
  }
};

// What an engineer hovering over a footprint needs to find a weak image: where it was taken and
// how it scored against its neighbours.
std::string capture_title(std::size_t i, const ReportCapture& c) {
  auto opt = [](const std::optional<double>& v, const char* unit) {
    return v ? num(*v, 3) + unit : std::string("n/a");
  };
  const Eigen::Vector3d& p = c.pose.p_map_m;
  char where[96];
  std::snprintf(where, sizeof where, " s, (%.1f, %.1f, %.1f) m", p.x(), p.y(), p.z());
  std::string out = "capture " + std::to_string(i) + " at t = " + num(c.t_s);
  out += where;
  out += ", true viewing distance " + opt(c.d_true_m, " m");
  out += " (error " + opt(c.viewing_distance_error_m, " m") + ")";
  out += c.sweep >= 0 ? ", sweep " + std::to_string(c.sweep) : std::string(", outside a sweep");
  out += ", forward overlap " + opt(c.forward_overlap, "");
  out += ", side overlap " + opt(c.side_overlap, "");
  return out;
}

void error_legend(svg::Plot& plot, double x, double y) {
  plot.text_px(x, y - 4, "viewing-distance error", "start", 10);
  for (int i = 0; i < 30; ++i) {
    plot.rect_px(x + i * 4.0, y, 4.0, 8.0, error_colour(1.5 * i / 29.0));
  }
  plot.text_px(x, y + 19, "0", "middle", 9);
  plot.text_px(x + 60, y + 19, "0.75", "middle", 9);
  plot.text_px(x + 120, y + 19, "\u2265 1.5 m", "middle", 9);
}

std::string top_view(const ReportData& d) {
  Range rx, ry;
  for (const auto& p : d.path_m) {
    rx.add(p.x());
    ry.add(p.y());
  }
  for (const auto& p : d.landmarks_m) {
    rx.add(p.x());
    ry.add(p.y());
  }
  for (const auto& o : d.top_view_outlines_xy) {
    for (const auto& p : o) {
      rx.add(p.x());
      ry.add(p.y());
    }
  }
  rx.pad(0.05, 5.0);
  ry.pad(0.05, 5.0);
  svg::Plot plot(900, 520, rx.lo, rx.hi, ry.lo, ry.hi, true);
  plot.axes("x east (m)", "y north (m)");
  for (const auto& o : d.top_view_outlines_xy) {
    plot.polyline(o, "#8d6e63", 1.2, "4 3");
  }
  std::vector<Eigen::Vector2d> path;
  for (const auto& p : d.path_m) {
    path.emplace_back(p.x(), p.y());
  }
  plot.polyline(path, "#1565c0", 1.5);
  if (!path.empty()) {
    plot.circle(path.front(), 5, "#ffffff", "start");
  }
  for (std::size_t i = 0; i < d.captures.size(); ++i) {
    const auto& c = d.captures[i];
    plot.circle(c.pose.p_map_m.head<2>(), 3, error_colour(c.viewing_distance_error_m), capture_title(i, c));
  }
  for (std::size_t i = 0; i < d.landmarks_m.size(); ++i) {
    const std::string name = "W" + std::to_string(i + 1);
    plot.square(d.landmarks_m[i].head<2>(), 5, "#ff9800", name);
    plot.text(d.landmarks_m[i].head<2>(), name, "start", 11, 7, -6);
  }
  error_legend(plot, 80, 40);
  return plot.str();
}

std::string face_view(const ReportData& d) {
  Range rs, rz;
  for (const auto& c : d.captures) {
    for (const auto& p : c.footprint_unrolled) {
      rs.add(p.x());
      rz.add(p.y());
    }
  }
  std::vector<Eigen::Vector2d> marks;
  for (const auto& w : d.landmarks_m) {
    marks.push_back(d.unroller.unroll(w));
    rs.add(marks.back().x());
    rz.add(marks.back().y());
  }
  rs.pad(0.04, 5.0);
  rz.pad(0.08, 5.0);
  svg::Plot plot(900, 420, rs.lo, rs.hi, rz.lo, rz.hi, true);
  plot.axes("distance along the face (m)", "height z (m)");
  for (std::size_t i = 0; i < d.captures.size(); ++i) {
    const auto& c = d.captures[i];
    const std::string colour = error_colour(c.viewing_distance_error_m);
    plot.polygon(c.footprint_unrolled, colour, 0.22, colour, capture_title(i, c));
  }
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const std::string name = "W" + std::to_string(i + 1);
    plot.square(marks[i], 5, "#ff9800", name);
    plot.text(marks[i], name, "start", 11, 7, -6);
  }
  error_legend(plot, 80, 40);
  return plot.str();
}

std::string distance_view(const ReportData& d) {
  Range rt, rd;
  for (const auto& p : d.viewing_distance_series) {
    rt.add(p.x());
    rd.add(p.y());
  }
  for (const auto& c : d.captures) {
    rt.add(c.t_s);
    if (c.d_true_m) {
      rd.add(*c.d_true_m);
    }
  }
  rd.add(d.d_view_m);
  rt.pad(0.0, 1.0);
  rd.pad(0.1, 1.0);
  svg::Plot plot(900, 300, rt.lo, rt.hi, rd.lo, rd.hi);
  plot.axes("time (s)", "viewing distance (m)");
  plot.rect(rt.lo, d.d_view_m - 0.5, rt.hi, d.d_view_m + 0.5, "#66bb6a", 0.15, "d_view \u00b1 0.5 m");
  const std::vector<Eigen::Vector2d> target = {{rt.lo, d.d_view_m}, {rt.hi, d.d_view_m}};
  plot.polyline(target, "#2e7d32", 1.2, "6 4");
  plot.polyline(d.viewing_distance_series, "#1565c0", 1.3);
  for (std::size_t i = 0; i < d.captures.size(); ++i) {
    const auto& c = d.captures[i];
    if (c.d_true_m) {
      plot.circle({c.t_s, *c.d_true_m}, 2.5, error_colour(c.viewing_distance_error_m), capture_title(i, c));
    }
  }
  plot.text_px(80, 30, "d_view = " + num(d.d_view_m) + " m (dashed), captures as dots", "start", 10);
  return plot.str();
}

std::string overlap_view(const ReportData& d) {
  constexpr int kBins = 20;
  int fwd[kBins] = {}, side[kBins] = {};
  auto bin = [](double v) { return std::clamp(static_cast<int>(std::floor(v * kBins)), 0, kBins - 1); };
  for (const double v : d.forward_overlaps) {
    if (std::isfinite(v)) {
      ++fwd[bin(v)];
    }
  }
  for (const double v : d.side_overlaps) {
    if (std::isfinite(v)) {
      ++side[bin(v)];
    }
  }
  int peak = 1;
  for (int i = 0; i < kBins; ++i) {
    peak = std::max({peak, fwd[i], side[i]});
  }
  svg::Plot plot(900, 300, 0.0, 1.0, 0.0, peak * 1.1);
  plot.axes("overlap (fraction of the image)", "image pairs");
  const double w = 1.0 / kBins;
  for (int i = 0; i < kBins; ++i) {
    const double x = i * w;
    if (fwd[i] > 0) {
      plot.rect(x + 0.05 * w, 0, x + 0.5 * w, fwd[i], "#1565c0", 0.85,
                "forward " + num(x) + "-" + num(x + w) + ": " + std::to_string(fwd[i]));
    }
    if (side[i] > 0) {
      plot.rect(x + 0.5 * w, 0, x + 0.95 * w, side[i], "#ef6c00", 0.85,
                "side " + num(x) + "-" + num(x + w) + ": " + std::to_string(side[i]));
    }
  }
  const std::vector<Eigen::Vector2d> gamma = {{d.gamma_h, 0.0}, {d.gamma_h, peak * 1.1}};
  plot.polyline(gamma, "#2e7d32", 1.5, "6 4");
  plot.text({d.gamma_h, peak * 1.05}, "\u03b3_H = " + num(d.gamma_h), "end", 10, -4, 0);
  plot.rect_px(80, 24, 10, 10, "#1565c0");
  plot.text_px(94, 33, "forward (" + std::to_string(d.forward_overlaps.size()) + ")", "start", 10);
  plot.rect_px(180, 24, 10, 10, "#ef6c00");
  plot.text_px(194, 33, "side (" + std::to_string(d.side_overlaps.size()) + ")", "start", 10);
  return plot.str();
}

void flatten(const nlohmann::json& j, const std::string& prefix, std::string& rows) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      std::string key = prefix;
      if (!key.empty()) {
        key += '.';
      }
      key += k;
      flatten(v, key, rows);
    }
    return;
  }
  std::string value;
  if (j.is_null()) {
    value = "\u2014";
  } else if (j.is_number_float()) {
    value = num(j.get<double>(), 5);
  } else if (j.is_string()) {
    value = j.get<std::string>();
  } else {
    value = j.dump();
  }
  rows += "<tr><td>" + escape(prefix) + "</td><td>" + escape(value) + "</td></tr>\n";
}

}  // namespace

std::string render_report_html(const ReportData& d) {
  std::string metrics_rows;
  flatten(d.metrics, "", metrics_rows);
  std::string event_rows;
  for (const auto& e : d.events) {
    event_rows += "<tr><td>" + num(e.t_s, 6) + "</td><td>" + escape(e.text) + "</td></tr>\n";
  }
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + escape(d.title) +
          " \u2014 saflip mission report</title>\n";
  html +=
      "<style>body{font-family:sans-serif;margin:24px;color:#222;max-width:940px}"
      "h1{font-size:22px}h2{font-size:16px;margin-top:28px}"
      "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
      "td:nth-child(2){font-family:monospace}.note{color:#555;font-size:12px}</style>\n</head><body>\n";
  html += "<h1>" + escape(d.title) + "</h1>\n";
  html += "<p class=\"note\">" + std::to_string(d.captures.size()) + " captures, " +
          std::to_string(d.landmarks_m.size()) +
          " landmarks. Ground truth from the simulated world; hover a shape for details.</p>\n";
  html += "<h2>Top view: true path, landmarks and captures</h2>\n" + top_view(d);
  html += "<h2>The face unrolled: image footprints coloured by viewing-distance error</h2>\n" + face_view(d);
  html += "<h2>Viewing distance over time</h2>\n" + distance_view(d);
  html += "<h2>Overlap between images</h2>\n" + overlap_view(d);
  html += "<h2>Metrics</h2>\n<table><tr><th>metric</th><th>value</th></tr>\n" + metrics_rows + "</table>\n";
  html += "<h2>Mission events</h2>\n<table><tr><th>t (s)</th><th>event</th></tr>\n" + event_rows + "</table>\n";
  html += "</body></html>\n";
  return html;
}

bool write_report_html(const std::string& path, const ReportData& data, std::string& error) {
  std::ofstream f(path);
  if (!f) {
    error = path + ": cannot open for writing";
    return false;
  }
  f << render_report_html(data);
  f.close();
  if (!f) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

void add_scored_captures(ReportData& data, const World& world, const ScoringParams& params,
                         std::span<const Capture> captures, const FlightScore& score, std::int64_t t0_ns) {
  for (std::size_t i = 0; i < captures.size(); ++i) {
    ReportCapture rc;
    rc.t_s = static_cast<double>(captures[i].t_ns - t0_ns) * 1e-9;
    rc.pose = captures[i].pose;
    rc.sweep = captures[i].sweep;
    if (i < score.per_capture.size()) {
      const auto& cs = score.per_capture[i];
      rc.d_true_m = cs.d_true_m;
      if (cs.d_true_m) {
        rc.viewing_distance_error_m = std::abs(*cs.d_true_m - params.d_view_m);
      }
      rc.forward_overlap = cs.forward_overlap;
      rc.side_overlap = cs.side_overlap;
      if (cs.forward_overlap) {
        data.forward_overlaps.push_back(*cs.forward_overlap);
      }
      if (cs.side_overlap) {
        data.side_overlaps.push_back(*cs.side_overlap);
      }
    }
    for (const auto& p : image_footprint(world, params.camera, captures[i].pose, 8, params.max_range_m)) {
      rc.footprint_unrolled.push_back(data.unroller.unroll(p));
    }
    data.captures.push_back(std::move(rc));
  }
}

}  // namespace saflip::sim
