// `saflip plan`: offline what-if planning on a recorded cloud (DESIGN 7): the nearest point at a
// pose and the horizon the planner would fly from it, as a table or as one JSON object.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "plan_offline.hpp"
#include "saflip/config/planner_config.hpp"
#include "saflip/sim/point_cloud_io.hpp"

namespace saflip::tool {
namespace {

struct PlanOptions {
  std::string cloud;
  std::string pose;
  std::string params;
  int horizon = 0;  // 0: from the parameters
  int lateral_sign = 1;
  int vertical_sign = 0;
  std::string filter;  // empty: from the parameters
  bool json = false;
};

int bad_input(const std::string& message) {
  std::fprintf(stderr, "saflip plan: %s\n", message.c_str());
  return kExitBadInput;
}

bool parse_pose(const std::string& text, core::ViewPose& out) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    std::size_t used = 0;
    double d = 0.0;
    try {
      d = std::stod(item, &used);
    } catch (const std::exception&) {
      return false;
    }
    if (used != item.size() || !std::isfinite(d)) {
      return false;
    }
    v.push_back(d);
  }
  if (v.size() != 4 || text.back() == ',') {
    return false;
  }
  out.p_map_m = Eigen::Vector3d(v[0], v[1], v[2]);
  out.yaw_rad = core::deg_to_rad(v[3]);
  return true;
}

void print_text(const PlanOptions& o, const OfflinePlan& plan, const core::PlannerParams& params) {
  std::printf("cloud: %s (%llu points, %llu kept by filter %s)\n", o.cloud.c_str(),
              static_cast<unsigned long long>(plan.points), static_cast<unsigned long long>(plan.kept),
              params.filter.mode == core::FilterMode::kNone ? "none" : "cone");
  if (plan.steps.empty()) {
    std::printf("status: %s\n", core::to_string(plan.status));
    return;
  }
  const core::SurfaceFrame& f = plan.steps.front().frame;
  std::printf("nearest: %.3f %.3f %.3f (d = %.3f m)\n", f.p_nn_map_m.x(), f.p_nn_map_m.y(), f.p_nn_map_m.z(), f.d_m);
  std::printf("status: %s\n", core::to_string(plan.status));
  std::printf("%3s %10s %10s %10s %8s %8s %8s %8s %8s\n", "k", "x", "y", "z", "yaw_deg", "d", "d_hov", "d_vov",
              "d_insp");
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const core::ViewStep& s = plan.steps[k];
    std::printf("%3zu %10.3f %10.3f %10.3f %8.2f %8.3f %8.3f %8.3f %8.3f\n", k + 1, s.ref.p_map_m.x(),
                s.ref.p_map_m.y(), s.ref.p_map_m.z(), core::rad_to_deg(s.ref.yaw_rad), s.frame.d_m, s.d_hov_m,
                s.d_vov_m, s.d_insp_m);
  }
}

void print_json(const OfflinePlan& plan) {
  nlohmann::json j;
  j["status"] = core::to_string(plan.status);
  if (plan.steps.empty()) {
    j["nearest"] = nullptr;
  } else {
    const Eigen::Vector3d& p = plan.steps.front().frame.p_nn_map_m;
    j["nearest"] = {p.x(), p.y(), p.z()};
  }
  j["horizon"] = nlohmann::json::array();
  for (const core::ViewStep& s : plan.steps) {
    j["horizon"].push_back({{"x", s.ref.p_map_m.x()},
                            {"y", s.ref.p_map_m.y()},
                            {"z", s.ref.p_map_m.z()},
                            {"yaw_deg", core::rad_to_deg(s.ref.yaw_rad)},
                            {"d", s.frame.d_m},
                            {"d_hov", s.d_hov_m},
                            {"d_vov", s.d_vov_m},
                            {"d_insp", s.d_insp_m}});
  }
  std::printf("%s\n", j.dump().c_str());
}

int run(const PlanOptions& o) {
  core::ViewPose pose;
  if (!parse_pose(o.pose, pose)) {
    return bad_input("--pose '" + o.pose + "': expected X,Y,Z,YAW_DEG (four finite numbers, metres and degrees)");
  }
  core::PlannerParams params;
  std::string error;
  if (!o.params.empty() && !config::load_planner_params(o.params, params, error)) {
    return bad_input(error);
  }
  if (o.horizon != 0) {
    params.view.horizon = static_cast<std::uint32_t>(o.horizon);
  }
  if (!o.filter.empty()) {
    params.filter.mode = o.filter == "none" ? core::FilterMode::kNone : core::FilterMode::kCone;
  }
  sim::PointCloud cloud;
  if (!sim::read_point_cloud(o.cloud, cloud, error)) {
    return bad_input(error);
  }
  const OfflinePlan plan = plan_offline(cloud, pose, params, core::Signs{o.lateral_sign, o.vertical_sign});
  if (o.json) {
    print_json(plan);
  } else {
    print_text(o, plan, params);
  }
  return 0;
}

}  // namespace

void add_plan_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<PlanOptions>();
  auto* cmd = app.add_subcommand("plan", "Offline what-if planning: nearest point and horizon on a recorded cloud");
  cmd->add_option("--cloud", opts->cloud, "point cloud in map: PLY (ascii/binary) or PCD (ascii/binary), x y z")
      ->required();
  cmd->add_option("--pose", opts->pose, "vehicle pose X,Y,Z,YAW_DEG in map (ENU, metres, degrees)")->required();
  cmd->add_option("--params", opts->params, "planner parameter YAML (default: the paper's parameters)");
  cmd->add_option("--horizon", opts->horizon, "horizon length N (default: from the parameters, 5)")
      ->check(CLI::Range(1, static_cast<int>(core::kMaxHorizon)));
  cmd->add_option("--lateral-sign", opts->lateral_sign, "s_h: -1, 0 or 1 (default 1)")
      ->check(CLI::IsMember({-1, 0, 1}));
  cmd->add_option("--vertical-sign", opts->vertical_sign, "s_v: -1, 0 or 1 (default 0)")
      ->check(CLI::IsMember({-1, 0, 1}));
  cmd->add_option("--filter", opts->filter, "surface of interest: none (the paper's raw cloud) or cone")
      ->check(CLI::IsMember({"none", "cone"}));
  cmd->add_flag("--json", opts->json, "print one JSON object {status, nearest, horizon}");
  cmd->callback([opts, &exit_code] { exit_code = run(*opts); });
}

}  // namespace saflip::tool
