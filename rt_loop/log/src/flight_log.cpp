#include "saflip/rt/log/flight_log.hpp"

#include <algorithm>

namespace saflip::rt::log {
namespace {

constexpr std::string_view kFrame = "map";

}  // namespace

bool FlightLog::open(const std::string& path, const Options& options, std::string& error) {
  options_ = options;
  McapWriter::Options writer_options;
  writer_options.chunk_size = options.chunk_size;
  writer_options.chunk_duration_ns = options.chunk_duration_ns;
  if (!writer_.open(path, writer_options, error)) {
    return false;
  }
  using foxglove::Schema;
  auto schema = [&](Schema s) {
    return writer_.add_schema(foxglove::schema_name(s), "jsonschema", foxglove::schema_text(s));
  };
  const std::uint16_t pose_schema = schema(Schema::kPoseInFrame);
  const std::uint16_t poses_schema = schema(Schema::kPosesInFrame);
  const std::uint16_t cloud_schema = schema(Schema::kPointCloud);
  const std::uint16_t scene_schema = schema(Schema::kSceneUpdate);
  const std::uint16_t log_schema = schema(Schema::kLog);
  pose_ = writer_.add_channel(pose_schema, "/vehicle/pose", "json");
  estimate_ = writer_.add_channel(pose_schema, "/vehicle/pose_estimate", "json");
  reference_ = writer_.add_channel(pose_schema, "/planner/reference", "json");
  horizon_ = writer_.add_channel(poses_schema, "/planner/horizon", "json");
  scan_ = writer_.add_channel(cloud_schema, "/lidar/points", "json");
  landmarks_ = writer_.add_channel(scene_schema, "/mission/landmarks", "json");
  captures_ = writer_.add_channel(scene_schema, "/mission/captures", "json");
  events_ = writer_.add_channel(log_schema, "/mission/events", "json");
  return true;
}

bool FlightLog::put(std::uint16_t channel, std::int64_t t_ns, const nlohmann::json& message) {
  const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(t_ns, 0));
  return writer_.write(channel, t, t, message.dump());
}

bool FlightLog::vehicle_pose(std::int64_t t_ns, const core::Pose& pose) {
  return put(pose_, t_ns, foxglove::pose_in_frame(t_ns, kFrame, pose));
}

bool FlightLog::pose_estimate(std::int64_t t_ns, const core::Pose& pose) {
  return put(estimate_, t_ns, foxglove::pose_in_frame(t_ns, kFrame, pose));
}

bool FlightLog::reference(std::int64_t t_ns, const core::ViewPose& ref) {
  return put(reference_, t_ns, foxglove::pose_in_frame(t_ns, kFrame, ref.to_pose()));
}

bool FlightLog::horizon(std::int64_t t_ns, std::span<const core::ViewPose> horizon) {
  std::vector<core::Pose> poses;
  poses.reserve(horizon.size());
  for (const auto& v : horizon) {
    poses.push_back(v.to_pose());
  }
  return put(horizon_, t_ns, foxglove::poses_in_frame(t_ns, kFrame, poses));
}

bool FlightLog::scan(std::int64_t t_ns, std::span<const Eigen::Vector3f> points_map_m) {
  std::size_t finite = 0;
  for (const auto& p : points_map_m) {
    finite += p.allFinite() ? 1U : 0U;
  }
  const std::size_t keep_every = std::max<std::size_t>(
      1, (finite + options_.max_cloud_points - 1) / std::max<std::size_t>(options_.max_cloud_points, 1));
  thinned_.clear();
  std::size_t k = 0;
  for (const auto& p : points_map_m) {
    if (!p.allFinite()) {
      continue;
    }
    if (k++ % keep_every == 0) {
      thinned_.push_back(p);
    }
  }
  return put(scan_, t_ns, foxglove::point_cloud(t_ns, kFrame, thinned_));
}

bool FlightLog::landmarks(std::int64_t t_ns, std::span<const Eigen::Vector3d> landmarks_m) {
  std::vector<foxglove::Entity> entities;
  for (std::size_t i = 0; i < landmarks_m.size(); ++i) {
    foxglove::Entity e;
    e.id = "W" + std::to_string(i + 1);
    e.spheres.push_back({landmarks_m[i], 1.5, {1.0, 0.6, 0.0, 0.9}});
    e.texts.push_back({landmarks_m[i] + Eigen::Vector3d(0, 0, 1.5), e.id, {1.0, 1.0, 1.0, 1.0}});
    entities.push_back(std::move(e));
  }
  return put(landmarks_, t_ns, foxglove::scene_update(t_ns, kFrame, entities));
}

bool FlightLog::capture(std::int64_t t_ns, std::uint32_t index, const core::ViewPose& pose,
                        const foxglove::Rgba& color) {
  foxglove::Entity e;
  e.id = "capture-" + std::to_string(index);
  e.arrows.push_back({pose.to_pose(), 3.0, color});
  e.spheres.push_back({pose.p_map_m, 0.6, color});
  e.metadata.emplace_back("index", std::to_string(index));
  return put(captures_, t_ns, foxglove::scene_update(t_ns, kFrame, std::span(&e, 1)));
}

bool FlightLog::event(std::int64_t t_ns, std::string_view from, std::string_view to, std::string_view reason,
                      foxglove::LogLevel level) {
  std::string text;
  text.append(from).append(" -> ").append(to).append(": ").append(reason);
  return put(events_, t_ns, foxglove::log(t_ns, level, "mission", text));
}

}  // namespace saflip::rt::log
