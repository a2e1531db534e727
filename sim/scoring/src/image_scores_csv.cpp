#include "saflip/sim/scoring/image_scores_csv.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "write_file.hpp"

namespace saflip::sim {
namespace {

void cell(std::ostringstream& f, const std::optional<double>& v) {
  f << ',';
  if (v && std::isfinite(*v)) {
    f << *v;
  }
}

}  // namespace

bool write_image_scores_csv(const std::string& path, std::span<const Capture> captures, const FlightScore& score,
                            double d_view_m, std::int64_t t0_ns, std::string& error) {
  std::ostringstream f;
  f << "index,t_s,x_m,y_m,z_m,yaw_deg,sweep,d_true_m,vd_error_m,forward_overlap,side_overlap\n";
  for (std::size_t i = 0; i < captures.size(); ++i) {
    const Capture& c = captures[i];
    const CaptureScore none{};
    const CaptureScore& s = i < score.per_capture.size() ? score.per_capture[i] : none;
    f << i << ',' << static_cast<double>(c.t_ns - t0_ns) * 1e-9 << ',' << c.pose.p_map_m.x() << ','
      << c.pose.p_map_m.y() << ',' << c.pose.p_map_m.z() << ',' << c.pose.yaw_rad * 180.0 / std::numbers::pi << ','
      << c.sweep;
    cell(f, s.d_true_m);
    cell(f, s.d_true_m ? std::optional<double>(std::abs(*s.d_true_m - d_view_m)) : std::nullopt);
    cell(f, s.forward_overlap);
    cell(f, s.side_overlap);
    f << '\n';
  }
  return detail::write_file(path, f.str(), error);
}

}  // namespace saflip::sim
