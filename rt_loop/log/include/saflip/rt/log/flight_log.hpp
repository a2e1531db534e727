#pragma once
// flight.mcap of a mission, flown or simulated (issues 6, 10): JSON channels with Foxglove
// schemas, so the file opens in Foxglove's 3D, plot and log panels. All in frame "map" (ENU).
//
//   topic                    schema                  what
//   /vehicle/pose            foxglove.PoseInFrame    true vehicle pose (simulator only)
//   /vehicle/pose_estimate   foxglove.PoseInFrame    the autopilot's noisy estimate (planner input)
//   /planner/reference       foxglove.PoseInFrame    the reference sent to the autopilot
//   /planner/horizon         foxglove.PosesInFrame   the predicted horizon (N view poses)
//   /lidar/points            foxglove.PointCloud     the assembled scan in map (decimated)
//   /mission/landmarks       foxglove.SceneUpdate    operator landmarks (spheres + labels)
//   /mission/captures        foxglove.SceneUpdate    one entity per capture (camera arrow)
//   /mission/events          foxglove.Log            state changes with their reasons
//
// Non-real-time code: allocates, writes a file, may throw std::bad_alloc; saflip-fw's drainer
// thread or the simulator, never the real-time thread. One thread. A log cut by SIGKILL keeps
// every chunk that had closed (McapWriter), at most `chunk_duration_ns` of log time is lost.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "saflip/core/pose.hpp"
#include "saflip/rt/log/foxglove.hpp"
#include "saflip/rt/log/mcap_writer.hpp"

namespace saflip::rt::log {

class FlightLog {
 public:
  struct Options {
    std::size_t max_cloud_points = 20000;             // clouds are thinned to at most this many points
    std::size_t chunk_size = 1U << 20U;               // MCAP chunk size in bytes
    std::uint64_t chunk_duration_ns = 1'000'000'000;  // and at most this much log time per chunk
  };

  /// Creates the file and registers every channel above. False with a message naming the path.
  bool open(const std::string& path, const Options& options, std::string& error);
  bool open(const std::string& path, std::string& error) { return open(path, Options{}, error); }

  bool vehicle_pose(std::int64_t t_ns, const core::Pose& pose);
  bool pose_estimate(std::int64_t t_ns, const core::Pose& pose);
  bool reference(std::int64_t t_ns, const core::ViewPose& ref);
  bool horizon(std::int64_t t_ns, std::span<const core::ViewPose> horizon);
  /// Points in map; non-finite ones (no return) are dropped, then every k-th kept.
  bool scan(std::int64_t t_ns, std::span<const Eigen::Vector3f> points_map_m);
  /// Landmarks W_1..W_M as spheres labelled "W1".."WM" (send once, or again when they change).
  bool landmarks(std::int64_t t_ns, std::span<const Eigen::Vector3d> landmarks_m);
  /// Capture number `index` at its true pose; `color` e.g. by viewing-distance error.
  bool capture(std::int64_t t_ns, std::uint32_t index, const core::ViewPose& pose, const foxglove::Rgba& color);
  /// A mission state change: "FROM -> TO: reason" on /mission/events.
  bool event(std::int64_t t_ns, std::string_view from, std::string_view to, std::string_view reason,
             foxglove::LogLevel level = foxglove::LogLevel::kInfo);

  /// Closes the open chunk and hands it to the kernel (McapWriter::flush), e.g. when idle.
  bool flush() { return writer_.flush(); }
  bool close(std::string& error) { return writer_.close(error); }
  [[nodiscard]] const McapWriter& writer() const { return writer_; }

 private:
  bool put(std::uint16_t channel, std::int64_t t_ns, const nlohmann::json& message);

  McapWriter writer_;
  Options options_;
  std::uint16_t pose_ = 0, estimate_ = 0, reference_ = 0, horizon_ = 0, scan_ = 0, landmarks_ = 0, captures_ = 0,
                events_ = 0;
  std::vector<Eigen::Vector3f> thinned_;
};

}  // namespace saflip::rt::log
