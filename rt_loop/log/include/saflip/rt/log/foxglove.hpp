#pragma once
// Foxglove message types as JSON (https://docs.foxglove.dev/docs/sdk/schemas): the JSON Schemas
// a channel declares (schema encoding "jsonschema") and builders for the messages (message
// encoding "json"). Foxglove picks its 3D and Log panels by the schema name; `bytes` fields
// travel as base64 strings, which the schema marks with contentEncoding "base64".
//
// The schemas here are written for saflip and cover the fields saflip sends.
// Host code: allocates; any thread.

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "saflip/core/pose.hpp"

namespace saflip::rt::log::foxglove {

enum class Schema { kPoseInFrame, kPosesInFrame, kPointCloud, kSceneUpdate, kLog };

/// "foxglove.PoseInFrame" etc.
std::string_view schema_name(Schema s);
/// The JSON Schema document (compact JSON text).
std::string schema_text(Schema s);

struct Rgba {
  double r = 1.0, g = 1.0, b = 1.0, a = 1.0;
};

/// {"sec", "nsec"} from nanoseconds (negative times clamp to 0: the schema's time is unsigned).
nlohmann::json time(std::int64_t t_ns);
nlohmann::json pose(const core::Pose& p);
nlohmann::json pose_in_frame(std::int64_t t_ns, std::string_view frame_id, const core::Pose& p);
nlohmann::json poses_in_frame(std::int64_t t_ns, std::string_view frame_id, std::span<const core::Pose> poses);
/// x, y, z as FLOAT32, stride 12; non-finite points (no return) are left out.
nlohmann::json point_cloud(std::int64_t t_ns, std::string_view frame_id, std::span<const Eigen::Vector3f> points);

/// One scene entity: spheres, arrows (pose x axis) and texts are the primitives saflip draws.
struct Entity {
  std::string id;
  struct Sphere {
    Eigen::Vector3d p_m;
    double diameter_m;
    Rgba color;
  };
  struct Arrow {
    core::Pose tail;
    double length_m;
    Rgba color;
  };
  struct Text {
    Eigen::Vector3d p_m;
    std::string text;
    Rgba color;
  };
  std::vector<Sphere> spheres;
  std::vector<Arrow> arrows;
  std::vector<Text> texts;
  std::vector<std::pair<std::string, std::string>> metadata;
};
nlohmann::json scene_update(std::int64_t t_ns, std::string_view frame_id, std::span<const Entity> entities);

/// foxglove.Log levels.
enum class LogLevel : int { kDebug = 1, kInfo = 2, kWarning = 3, kError = 4, kFatal = 5 };
nlohmann::json log(std::int64_t t_ns, LogLevel level, std::string_view name, std::string_view message);

/// RFC 4648 base64 with padding.
std::string base64(std::span<const std::uint8_t> bytes);

}  // namespace saflip::rt::log::foxglove
