#include "saflip/sim/reconstruct/recon_report.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace saflip::sim {
namespace {

constexpr const char* kBegin = "<!-- saflip:reconstruction -->";
constexpr const char* kEnd = "<!-- /saflip:reconstruction -->";

std::string colour(double e_m) {
  // green at 0, yellow at 0.25 m, red from 0.5 m
  const double t = std::clamp(e_m / 0.5, 0.0, 1.0);
  const int r = static_cast<int>(std::lround(255.0 * std::min(1.0, 2.0 * t)));
  const int g = static_cast<int>(std::lround(200.0 * std::min(1.0, 2.0 * (1.0 - t))));
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x30", r, g);
  return buf;
}

std::string fmt(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string svg(const ReconReportData& d) {
  // Face-on view: the along-face axis is the region of interest's main horizontal direction.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : d.roi_points) {
    mean += p.head<2>().cast<double>();
  }
  mean /= std::max<double>(1.0, static_cast<double>(d.roi_points.size()));
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : d.roi_points) {
    const Eigen::Vector2d q = p.head<2>().cast<double>() - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d axis =
      d.roi_points.empty() ? Eigen::Vector2d(Eigen::Vector2d::UnitX()) : Eigen::Vector2d(es.eigenvectors().col(1));
  auto s_of = [&](const Eigen::Vector3d& p) { return axis.dot(p.head<2>() - mean); };
  double s0 = 1e300;
  double s1 = -1e300;
  double z0 = 1e300;
  double z1 = -1e300;
  auto grow = [&](const Eigen::Vector3d& p) {
    s0 = std::min(s0, s_of(p));
    s1 = std::max(s1, s_of(p));
    z0 = std::min(z0, p.z());
    z1 = std::max(z1, p.z());
  };
  for (const auto& p : d.roi_points) {
    grow(p.cast<double>());
  }
  for (const auto& p : d.true_cameras) {
    grow(p);
  }
  if (s0 > s1) {
    s0 = -1;
    s1 = 1;
    z0 = -1;
    z1 = 1;
  }
  const double w = 900.0;
  const double scale = w / std::max(1e-6, s1 - s0);
  const double h = std::clamp((z1 - z0) * scale, 120.0, 700.0);
  const double zscale = h / std::max(1e-6, z1 - z0);
  auto X = [&](double s) { return 10.0 + (s - s0) * scale; };
  auto Y = [&](double z) { return 10.0 + (z1 - z) * zscale; };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w + 20 << "' height='" << h + 20
    << "' style='background:#f4f4f4'>";
  const std::size_t stride = std::max<std::size_t>(1, d.posed_points.size() / 20000);
  for (std::size_t i = 0; i < d.posed_points.size(); i += stride) {
    const auto& p = d.posed_points[i];
    const double e = i < d.posed_error_m.size() ? d.posed_error_m[i] : 0.0;
    o << "<circle cx='" << fmt(X(s_of(p)), 1) << "' cy='" << fmt(Y(p.z()), 1) << "' r='1.2' fill='" << colour(e)
      << "'/>";
  }
  for (std::size_t i = 0; i < d.true_cameras.size(); ++i) {
    const auto& c = d.true_cameras[i];
    const bool reg = i < d.registered.size() && d.registered[i];
    o << "<rect x='" << fmt(X(s_of(c)) - 3, 1) << "' y='" << fmt(Y(c.z()) - 3, 1) << "' width='6' height='6' "
      << (reg ? "fill='#1f6fd1'" : "fill='none' stroke='#d11f1f' stroke-width='1.5'") << "><title>capture " << i + 1
      << (reg ? " (registered)" : " (not registered)") << "</title></rect>";
  }
  o << "</svg>";
  return o.str();
}

std::string section(const ReconReportData& d) {
  const ReconstructSummary& s = d.summary;
  std::ostringstream o;
  o << kBegin << "\n<h2>Reconstruction (COLMAP)</h2>\n<table>"
    << "<tr><td>images</td><td>" << s.images << "</td></tr>"
    << "<tr><td>registered, blind (no pose prior)</td><td>" << s.registered_blind << " / " << s.images << "</td></tr>"
    << "<tr><td>blind camera position error after alignment, mean / max (m)</td><td>"
    << fmt(s.blind_position_error_mean_m) << " / " << fmt(s.blind_position_error_max_m) << "</td></tr>"
    << "<tr><td>posed cloud points</td><td>" << s.posed_points << "</td></tr>"
    << "<tr><td>cloud-to-mesh mean / median / p95 (m)</td><td>" << fmt(s.c2m_mean_m) << " / " << fmt(s.c2m_median_m)
    << " / " << fmt(s.c2m_p95_m) << " (the paper: mean 0.256)</td></tr>"
    << "<tr><td>region of interest within 0.5 m of a point</td><td>" << fmt(s.roi_coverage_0p5m) << "</td></tr>";
  if (d.json.contains("stage_seconds")) {
    for (const auto& [k, v] : d.json["stage_seconds"].items()) {
      o << "<tr><td>COLMAP " << k << " (s)</td><td>" << fmt(v.get<double>(), 1) << "</td></tr>";
    }
  }
  o << "</table>\n<p>The posed cloud seen face-on, coloured by distance to the true surface (green 0, yellow "
       "0.25 m, red 0.5 m or more); squares are the captures, filled when the blind reconstruction registered "
       "them.</p>\n"
    << svg(d) << "\n"
    << kEnd << "\n";
  return o.str();
}

}  // namespace

bool add_reconstruction_section(const std::string& report_path, const ReconReportData& data, std::string& error) {
  std::string html;
  {
    std::ifstream in(report_path);
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      html = ss.str();
    }
  }
  if (html.empty()) {
    html =
        "<!doctype html><html><head><meta charset='utf-8'><title>saflip reconstruction</title></head><body>\n"
        "</body></html>\n";
  }
  const std::size_t b = html.find(kBegin);
  const std::size_t e = html.find(kEnd);
  if (b != std::string::npos && e != std::string::npos && e > b) {
    html.erase(b, e + std::string(kEnd).size() - b);
  }
  std::size_t at = html.rfind("</body>");
  if (at == std::string::npos) {
    at = html.size();
  }
  html.insert(at, section(data));
  std::ofstream out(report_path);
  out << html;
  out.flush();
  if (!out) {
    error = report_path + ": cannot write it";
    return false;
  }
  return true;
}

}  // namespace saflip::sim
