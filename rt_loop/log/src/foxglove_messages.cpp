// Foxglove messages as JSON, matching the schemas in foxglove_schemas.cpp.
#include <cstring>
#include <vector>

#include "saflip/rt/log/foxglove.hpp"

namespace saflip::rt::log::foxglove {
namespace {

using nlohmann::json;

json xyz(const Eigen::Vector3d& p) {
  return {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}};
}
json rgba(const Rgba& c) {
  return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}};
}

}  // namespace

json time(std::int64_t t_ns) {
  const std::int64_t t = t_ns < 0 ? 0 : t_ns;
  return {{"sec", t / 1'000'000'000}, {"nsec", t % 1'000'000'000}};
}

json pose(const core::Pose& p) {
  const Eigen::Quaterniond q = p.q_map_base.normalized();
  return {{"position", xyz(p.p_map_m)}, {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json pose_in_frame(std::int64_t t_ns, std::string_view frame_id, const core::Pose& p) {
  return {{"timestamp", time(t_ns)}, {"frame_id", frame_id}, {"pose", pose(p)}};
}

json poses_in_frame(std::int64_t t_ns, std::string_view frame_id, std::span<const core::Pose> poses) {
  json arr = json::array();
  for (const auto& p : poses) {
    arr.push_back(pose(p));
  }
  return {{"timestamp", time(t_ns)}, {"frame_id", frame_id}, {"poses", arr}};
}

json point_cloud(std::int64_t t_ns, std::string_view frame_id, std::span<const Eigen::Vector3f> points) {
  std::vector<std::uint8_t> data;
  data.reserve(points.size() * 12);
  for (const auto& p : points) {
    if (!p.allFinite()) {
      continue;
    }
    const float v[3] = {p.x(), p.y(), p.z()};
    std::uint8_t bytes[12];
    std::memcpy(bytes, v, sizeof bytes);  // little-endian host (x86-64, aarch64), as the schema wants
    data.insert(data.end(), bytes, bytes + 12);
  }
  constexpr int kFloat32 = 7;
  json fields = json::array({{{"name", "x"}, {"offset", 0}, {"type", kFloat32}},
                             {{"name", "y"}, {"offset", 4}, {"type", kFloat32}},
                             {{"name", "z"}, {"offset", 8}, {"type", kFloat32}}});
  return {{"timestamp", time(t_ns)}, {"frame_id", frame_id}, {"pose", pose(core::Pose{})},
          {"point_stride", 12},      {"fields", fields},     {"data", base64(data)}};
}

json scene_update(std::int64_t t_ns, std::string_view frame_id, std::span<const Entity> entities) {
  json out_entities = json::array();
  for (const auto& e : entities) {
    json spheres = json::array();
    for (const auto& s : e.spheres) {
      spheres.push_back({{"pose", pose(core::Pose{s.p_m, Eigen::Quaterniond::Identity()})},
                         {"size", xyz(Eigen::Vector3d::Constant(s.diameter_m))},
                         {"color", rgba(s.color)}});
    }
    json arrows = json::array();
    for (const auto& a : e.arrows) {
      arrows.push_back({{"pose", pose(a.tail)},
                        {"shaft_length", 0.8 * a.length_m},
                        {"shaft_diameter", 0.05 * a.length_m},
                        {"head_length", 0.2 * a.length_m},
                        {"head_diameter", 0.12 * a.length_m},
                        {"color", rgba(a.color)}});
    }
    json texts = json::array();
    for (const auto& t : e.texts) {
      texts.push_back({{"pose", pose(core::Pose{t.p_m, Eigen::Quaterniond::Identity()})},
                       {"billboard", true},
                       {"font_size", 14.0},
                       {"scale_invariant", true},
                       {"color", rgba(t.color)},
                       {"text", t.text}});
    }
    json metadata = json::array();
    for (const auto& [k, v] : e.metadata) {
      metadata.push_back({{"key", k}, {"value", v}});
    }
    out_entities.push_back({{"timestamp", time(t_ns)},
                            {"frame_id", frame_id},
                            {"id", e.id},
                            {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                            {"frame_locked", false},
                            {"metadata", metadata},
                            {"arrows", arrows},
                            {"cubes", json::array()},
                            {"spheres", spheres},
                            {"cylinders", json::array()},
                            {"lines", json::array()},
                            {"triangles", json::array()},
                            {"texts", texts},
                            {"models", json::array()}});
  }
  return {{"deletions", json::array()}, {"entities", out_entities}};
}

json log(std::int64_t t_ns, LogLevel level, std::string_view name, std::string_view message) {
  return {{"timestamp", time(t_ns)},
          {"level", static_cast<int>(level)},
          {"message", message},
          {"name", name},
          {"file", ""},
          {"line", 0}};
}

std::string base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v =
        (static_cast<std::uint32_t>(bytes[i]) << 16U) | (static_cast<std::uint32_t>(bytes[i + 1]) << 8U) | bytes[i + 2];
    out += kAlphabet[(v >> 18U) & 63U];
    out += kAlphabet[(v >> 12U) & 63U];
    out += kAlphabet[(v >> 6U) & 63U];
    out += kAlphabet[v & 63U];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t v = static_cast<std::uint32_t>(bytes[i]) << 16U;
    if (rest == 2) {
      v |= static_cast<std::uint32_t>(bytes[i + 1]) << 8U;
    }
    out += kAlphabet[(v >> 18U) & 63U];
    out += kAlphabet[(v >> 12U) & 63U];
    out += rest == 2 ? kAlphabet[(v >> 6U) & 63U] : '=';
    out += '=';
  }
  return out;
}

}  // namespace saflip::rt::log::foxglove
