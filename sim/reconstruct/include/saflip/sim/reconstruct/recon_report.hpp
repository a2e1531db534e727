#pragma once
// The reconstruction's section of a mission's report.html: the figures, the posed cloud seen
// face-on and coloured by its distance to the true surface, and the capture positions marked
// registered or not by the blind reconstruction. A second run replaces the section.
//
// Host code: allocates; one thread.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "saflip/sim/reconstruct/reconstruct.hpp"

namespace saflip::sim {

struct ReconReportData {
  ReconstructSummary summary;
  nlohmann::json json;
  std::vector<Eigen::Vector3d> posed_points;
  std::vector<double> posed_error_m;
  std::vector<Eigen::Vector3f> roi_points;
  std::vector<Eigen::Vector3d> true_cameras;
  std::vector<bool> registered;
};

/// Inserts (or replaces) the section in `report_path`; writes a page of its own when the report
/// does not exist. False with a message naming the file.
bool add_reconstruction_section(const std::string& report_path, const ReconReportData& data, std::string& error);

}  // namespace saflip::sim
