#pragma once
// Minimal SVG plotting for report.html: a plot area with data-to-pixel mapping, "nice" axis
// ticks, and shapes. Output is plain inline SVG text (no scripts, no external references).
// Host code: allocates; one thread.

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace saflip::sim::svg {

/// Escapes & < > " ' for HTML/SVG text and attributes.
std::string escape(std::string_view text);

/// "Nice" tick values (1, 2, 5 x 10^k steps) covering [lo, hi] with about `count` ticks.
std::vector<double> nice_ticks(double lo, double hi, int count = 6);

/// Formats a number for a label: up to `digits` significant digits, no trailing zeros.
std::string num(double v, int digits = 4);

class Plot {
 public:
  /// A width x height pixel canvas; data range [x0, x1] x [y0, y1]. With equal_aspect the data
  /// range is widened so one metre is as long on both axes (top view, unrolled face).
  Plot(int width, int height, double x0, double x1, double y0, double y1, bool equal_aspect = false);

  void axes(std::string_view x_label, std::string_view y_label);
  void polyline(std::span<const Eigen::Vector2d> pts, std::string_view stroke, double width = 1.5,
                std::string_view dash = "");
  void polygon(std::span<const Eigen::Vector2d> pts, std::string_view fill, double fill_opacity,
               std::string_view stroke, std::string_view title = "");
  void circle(const Eigen::Vector2d& p, double radius_px, std::string_view fill, std::string_view title = "");
  void square(const Eigen::Vector2d& p, double half_px, std::string_view fill, std::string_view title = "");
  /// Axis-aligned rectangle in data coordinates (histogram bars).
  void rect(double x0, double y0, double x1, double y1, std::string_view fill, double opacity,
            std::string_view title = "");
  void text(const Eigen::Vector2d& p, std::string_view text, std::string_view anchor = "start", int size_px = 11,
            double dx_px = 0, double dy_px = 0);
  /// Text at a pixel position (legends).
  void text_px(double x_px, double y_px, std::string_view text, std::string_view anchor = "start", int size_px = 11);
  void rect_px(double x_px, double y_px, double w_px, double h_px, std::string_view fill);

  [[nodiscard]] double px(double x) const;
  [[nodiscard]] double py(double y) const;
  [[nodiscard]] std::string str() const;

 private:
  int width_, height_;
  double left_ = 62, right_ = 16, top_ = 14, bottom_ = 44;
  double x0_, x1_, y0_, y1_;
  std::string body_;
};

}  // namespace saflip::sim::svg
