#include "saflip/sim/report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace saflip::sim::svg {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || count < 2) {
    return ticks;
  }
  const double raw = (hi - lo) / (count - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0) * mag;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string num(double v, int digits) {
  if (!std::isfinite(v)) {
    return "-";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

namespace {
std::string f1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}
}  // namespace

Plot::Plot(int width, int height, double x0, double x1, double y0, double y1, bool equal_aspect)
    : width_(width), height_(height), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
  if (!(x1_ > x0_)) {
    x0_ -= 1.0;
    x1_ += 1.0;
  }
  if (!(y1_ > y0_)) {
    y0_ -= 1.0;
    y1_ += 1.0;
  }
  if (equal_aspect) {
    const double w = width_ - left_ - right_;
    const double h = height_ - top_ - bottom_;
    const double sx = (x1_ - x0_) / w;
    const double sy = (y1_ - y0_) / h;
    if (sx > sy) {
      const double extra = (sx * h - (y1_ - y0_)) / 2.0;
      y0_ -= extra;
      y1_ += extra;
    } else {
      const double extra = (sy * w - (x1_ - x0_)) / 2.0;
      x0_ -= extra;
      x1_ += extra;
    }
  }
}

double Plot::px(double x) const {
  return left_ + (x - x0_) / (x1_ - x0_) * (width_ - left_ - right_);
}
double Plot::py(double y) const {
  return height_ - bottom_ - (y - y0_) / (y1_ - y0_) * (height_ - top_ - bottom_);
}

void Plot::axes(std::string_view x_label, std::string_view y_label) {
  const double l = left_, r = width_ - right_, t = top_, b = height_ - bottom_;
  body_ += "<rect x=\"" + f1(l) + "\" y=\"" + f1(t) + "\" width=\"" + f1(r - l) + "\" height=\"" + f1(b - t) +
           "\" fill=\"#fbfbfb\" stroke=\"#999\"/>\n";
  for (const double x : nice_ticks(x0_, x1_, 7)) {
    body_ += "<line x1=\"" + f1(px(x)) + "\" y1=\"" + f1(t) + "\" x2=\"" + f1(px(x)) + "\" y2=\"" + f1(b) +
             "\" stroke=\"#e4e4e4\"/>\n";
    text_px(px(x), b + 15, num(x), "middle", 10);
  }
  for (const double y : nice_ticks(y0_, y1_, 6)) {
    body_ += "<line x1=\"" + f1(l) + "\" y1=\"" + f1(py(y)) + "\" x2=\"" + f1(r) + "\" y2=\"" + f1(py(y)) +
             "\" stroke=\"#e4e4e4\"/>\n";
    text_px(l - 5, py(y) + 3.5, num(y), "end", 10);
  }
  text_px((l + r) / 2, height_ - 8.0, x_label, "middle", 11);
  body_ += "<text transform=\"translate(14," + f1((t + b) / 2) +
           ") rotate(-90)\" text-anchor=\"middle\" font-size=\"11\">" + escape(y_label) + "</text>\n";
}

void Plot::polyline(std::span<const Eigen::Vector2d> pts, std::string_view stroke, double width,
                    std::string_view dash) {
  if (pts.size() < 2) {
    return;
  }
  body_ += "<polyline fill=\"none\" stroke=\"" + escape(stroke) + "\" stroke-width=\"" + num(width) + "\"";
  if (!dash.empty()) {
    body_ += " stroke-dasharray=\"" + escape(dash) + "\"";
  }
  body_ += " points=\"";
  for (const auto& p : pts) {
    body_ += f1(px(p.x())) + "," + f1(py(p.y())) + " ";
  }
  body_ += "\"/>\n";
}

void Plot::polygon(std::span<const Eigen::Vector2d> pts, std::string_view fill, double fill_opacity,
                   std::string_view stroke, std::string_view title) {
  if (pts.size() < 3) {
    return;
  }
  body_ += "<polygon fill=\"" + escape(fill) + "\" fill-opacity=\"" + num(fill_opacity) + "\" stroke=\"" +
           escape(stroke) + "\" stroke-width=\"0.8\" points=\"";
  for (const auto& p : pts) {
    body_ += f1(px(p.x())) + "," + f1(py(p.y())) + " ";
  }
  body_ += "\">";
  if (!title.empty()) {
    body_ += "<title>" + escape(title) + "</title>";
  }
  body_ += "</polygon>\n";
}

void Plot::circle(const Eigen::Vector2d& p, double radius_px, std::string_view fill, std::string_view title) {
  body_ += "<circle cx=\"" + f1(px(p.x())) + "\" cy=\"" + f1(py(p.y())) + "\" r=\"" + num(radius_px) + "\" fill=\"" +
           escape(fill) + "\" stroke=\"#333\" stroke-width=\"0.5\">";
  if (!title.empty()) {
    body_ += "<title>" + escape(title) + "</title>";
  }
  body_ += "</circle>\n";
}

void Plot::square(const Eigen::Vector2d& p, double half_px, std::string_view fill, std::string_view title) {
  body_ += "<rect x=\"" + f1(px(p.x()) - half_px) + "\" y=\"" + f1(py(p.y()) - half_px) + "\" width=\"" +
           num(2 * half_px) + "\" height=\"" + num(2 * half_px) + "\" fill=\"" + escape(fill) +
           "\" stroke=\"#000\" stroke-width=\"0.8\">";
  if (!title.empty()) {
    body_ += "<title>" + escape(title) + "</title>";
  }
  body_ += "</rect>\n";
}

void Plot::rect(double x0, double y0, double x1, double y1, std::string_view fill, double opacity,
                std::string_view title) {
  const double xa = std::min(px(x0), px(x1)), xb = std::max(px(x0), px(x1));
  const double ya = std::min(py(y0), py(y1)), yb = std::max(py(y0), py(y1));
  body_ += "<rect x=\"" + f1(xa) + "\" y=\"" + f1(ya) + "\" width=\"" + f1(xb - xa) + "\" height=\"" + f1(yb - ya) +
           "\" fill=\"" + escape(fill) + "\" fill-opacity=\"" + num(opacity) + "\">";
  if (!title.empty()) {
    body_ += "<title>" + escape(title) + "</title>";
  }
  body_ += "</rect>\n";
}

void Plot::text(const Eigen::Vector2d& p, std::string_view t, std::string_view anchor, int size_px, double dx_px,
                double dy_px) {
  text_px(px(p.x()) + dx_px, py(p.y()) + dy_px, t, anchor, size_px);
}

void Plot::text_px(double x_px, double y_px, std::string_view t, std::string_view anchor, int size_px) {
  body_ += "<text x=\"" + f1(x_px) + "\" y=\"" + f1(y_px) + "\" text-anchor=\"" + escape(anchor) + "\" font-size=\"" +
           std::to_string(size_px) + "\">" + escape(t) + "</text>\n";
}

void Plot::rect_px(double x_px, double y_px, double w_px, double h_px, std::string_view fill) {
  body_ += "<rect x=\"" + f1(x_px) + "\" y=\"" + f1(y_px) + "\" width=\"" + f1(w_px) + "\" height=\"" + f1(h_px) +
           "\" fill=\"" + escape(fill) + "\"/>\n";
}

std::string Plot::str() const {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width_) + "\" height=\"" +
         std::to_string(height_) + "\" viewBox=\"0 0 " + std::to_string(width_) + " " + std::to_string(height_) +
         "\" font-family=\"sans-serif\">\n" + body_ + "</svg>\n";
}

}  // namespace saflip::sim::svg
