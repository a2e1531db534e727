#include "saflip/config/qgc_plan.hpp"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "saflip/config/planner_config.hpp"
#include "saflip/core/planner_params.hpp"

namespace saflip::config {
namespace {

using nlohmann::json;

// MAVLink's MAV_CMD and MAV_FRAME values that a QGC plan uses (common.xml).
constexpr std::int64_t kCmdWaypoint = 16;
constexpr std::int64_t kCmdReturnToLaunch = 20;
constexpr std::int64_t kCmdTakeoff = 22;
constexpr std::int64_t kFrameGlobalAmsl = 0;
constexpr std::int64_t kFrameGlobalRelativeAlt = 3;

constexpr const char* kExpectedCommands =
    "16 (waypoint), 22 (take-off, before the first waypoint) or 20 (return to launch, last)";

// What a command QGC offers is and why it is not flown, for the message: the operator learns what
// to change. Empty for commands without a note.
std::string command_text(std::int64_t command) {
  switch (command) {
    case 17:
    case 18:
    case 19:
    case 31:
      return " (loiter) is not supported: saflip does not loiter at a landmark";
    case 21:
      return " (land) is not supported: saflip returns to where the mission started, the autopilot lands";
    case 93:
    case 112:
      return " (delay) is not supported: saflip does not wait at a landmark";
    case 177:
      return " (jump) is not supported: a route is flown once, in order";
    case 178:
      return " (change speed) is not supported: speed limits are the autopilot's and the vehicle's";
    case 195:
    case 201:
      return " (region of interest) is not supported: the camera points at the face the planner sees";
    case 203:
    case 206:
    case 2000:
    case 2001:
    case 2500:
    case 2501:
      return " (camera) is not supported: saflip takes its own images at the view poses it plans";
    case 205:
    case 1000:
      return " (gimbal) is not supported: saflip points the camera itself";
    default:
      return " is not supported";
  }
}

std::string frame_text(std::int64_t frame) {
  switch (frame) {
    case 10:
    case 11:
      return " (altitude above terrain: saflip has no terrain model to resolve it)";
    case 5:
    case 6:
      return " (an integer-coordinate frame, which a plan file does not use)";
    case 1:
    case 7:
    case 8:
      return " (a local frame: its origin is the autopilot's, not this mission's)";
    default:
      return "";
  }
}

std::string show(const json& v) {
  std::string s = v.dump();
  constexpr std::size_t kMaxShown = 60;
  return s.size() > kMaxShown ? s.substr(0, kMaxShown) + "..." : s;
}

// `obj[key]` for a message, or "nothing" when the key is not there.
std::string show_key(const json& obj, const char* key) {
  return obj.contains(key) ? show(obj[key]) : std::string("nothing");
}

// A JSON number that is a whole number (QGC writes integers; a float like 16.0 means the same).
bool whole_number(const json& v, std::int64_t& out) {
  if (v.is_number_integer()) {
    out = v.get<std::int64_t>();
    return true;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    constexpr double kLimit = 1e15;  // exact in a double, far beyond any MAVLink enum
    if (std::isfinite(d) && std::floor(d) == d && std::abs(d) < kLimit) {
      out = static_cast<std::int64_t>(d);
      return true;
    }
  }
  return false;
}

class PlanReader {
 public:
  PlanReader(std::string name, const Geodetic& origin) : name_(std::move(name)), enu_(origin) {}

  bool read(const json& root, core::MissionRoute& out);
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  bool fail(const std::string& where, const std::string& what) {
    error_ = name_ + ": " + where + ": " + what;
    return false;
  }
  bool read_header(const json& root);
  bool read_item(const json& item, std::size_t i, std::size_t count, core::MissionRoute& route);
  bool read_position(const json& item, const std::string& where, std::int64_t frame, Eigen::Vector3d& p_map_m);
  bool refuse_drawn(const json& root, const char* section, std::initializer_list<const char*> lists,
                    const std::string& why);

  std::string name_;
  EnuFrame enu_;
  std::string error_;
};

bool PlanReader::read_header(const json& root) {
  if (!root.is_object()) {
    return fail("(top level)", "expected a QGroundControl plan (a JSON object), got " + show(root));
  }
  if (!root.contains("fileType") || root["fileType"] != "Plan") {
    return fail("fileType", "expected \"Plan\" (a QGroundControl .plan file), got " + show_key(root, "fileType"));
  }
  std::int64_t version = 0;
  if (!root.contains("version") || !whole_number(root["version"], version) || version != 1) {
    return fail("version", "expected 1 (the plan format this reader knows), got " + show_key(root, "version"));
  }
  if (!root.contains("mission") || !root["mission"].is_object()) {
    return fail("mission", "expected the plan's mission object, got " + show_key(root, "mission"));
  }
  const json& m = root["mission"];
  std::int64_t mission_version = 2;
  if (m.contains("version") && (!whole_number(m["version"], mission_version) || mission_version != 2)) {
    return fail("mission.version", "expected 2 (QGC's mission format), got " + show(m["version"]));
  }
  if (!m.contains("items") || !m["items"].is_array() || m["items"].empty()) {
    return fail("mission.items",
                "expected a list of mission items with at least one waypoint, got " + show_key(m, "items"));
  }
  return true;
}

bool PlanReader::read_position(const json& item, const std::string& where, std::int64_t frame,
                               Eigen::Vector3d& p_map_m) {
  // QGC's current form has 7 params (x, y, z last); its older one 4 params and a `coordinate`.
  const json& params = item["params"];
  const bool has_coordinate = item.contains("coordinate");
  const std::size_t n_params = has_coordinate ? 4 : 7;
  if (params.size() != n_params) {
    return fail(where + ".params", "expected " + std::to_string(n_params) + " values" +
                                       (has_coordinate ? " beside `coordinate`" : "") + ", got " + show(params));
  }
  const json& lla = has_coordinate ? item["coordinate"] : params;
  const std::size_t first = has_coordinate ? 0 : 4;
  const std::string lla_key = has_coordinate ? where + ".coordinate" : where + ".params";
  if (!lla.is_array() || lla.size() < first + 3) {
    return fail(lla_key, "expected [latitude, longitude, altitude], got " + show(lla));
  }
  struct Field {
    const char* what;
    double lo;
    double hi;
  };
  constexpr Field kFields[3] = {{"a latitude in degrees", -90.0, 90.0},
                                {"a longitude in degrees", -180.0, 180.0},
                                {"an altitude in metres", -2000.0, 10000.0}};
  double v[3] = {0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < 3; ++k) {
    const json& x = lla[first + k];
    if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < kFields[k].lo ||
        x.get<double>() > kFields[k].hi) {
      std::ostringstream expected;
      expected << "expected " << kFields[k].what << " in [" << kFields[k].lo << ", " << kFields[k].hi << "], got "
               << show(x);
      return fail(lla_key + "[" + std::to_string(first + k) + "]", expected.str());
    }
    v[k] = x.get<double>();
  }
  // Relative altitudes are above home; the mission's origin is home (qgc_plan.hpp).
  const double h_m = frame == kFrameGlobalRelativeAlt ? enu_.origin().h_m + v[2] : v[2];
  p_map_m = enu_.to_enu({core::deg_to_rad(v[0]), core::deg_to_rad(v[1]), h_m});
  const double horizontal_m = std::hypot(p_map_m.x(), p_map_m.y());
  if (!(horizontal_m <= kQgcMaxDistanceFromOrigin_m)) {
    std::ostringstream s;
    s << "expected a waypoint within " << kQgcMaxDistanceFromOrigin_m / 1000.0
      << " km of the mission's origin, got one " << horizontal_m / 1000.0
      << " km away (is waypoints.origin this site's?)";
    return fail(lla_key, s.str());
  }
  return true;
}

bool PlanReader::read_item(const json& item, std::size_t i, std::size_t count, core::MissionRoute& route) {
  // QGC numbers the planned home 0 and the items from 1; every item before this one was simple.
  const std::string where = "mission.items[" + std::to_string(i) + "] (QGC item " + std::to_string(i + 1) + ")";
  if (!item.is_object()) {
    return fail(where, "expected a mission item (a JSON object), got " + show(item));
  }
  if (item.contains("type") && item["type"] == "ComplexItem") {
    const std::string kind = item.contains("complexItemType") ? show(item["complexItemType"]) : "?";
    return fail(where, "a ComplexItem (" + kind +
                           ") is not supported: saflip sweeps between the landmarks itself; draw the route as "
                           "waypoints (command 16)");
  }
  if (!item.contains("type") || item["type"] != "SimpleItem") {
    return fail(where + ".type", "expected \"SimpleItem\", got " + show_key(item, "type"));
  }
  std::int64_t command = 0;
  std::int64_t frame = 0;
  if (!item.contains("command") || !whole_number(item["command"], command)) {
    return fail(where + ".command", "expected a MAVLink command number, got " + show_key(item, "command"));
  }
  if (!item.contains("frame") || !whole_number(item["frame"], frame)) {
    return fail(where + ".frame", "expected a MAVLink frame number, got " + show_key(item, "frame"));
  }
  if (!item.contains("params") || !item["params"].is_array()) {
    return fail(where + ".params", "expected a list of the item's parameters, got " + show_key(item, "params"));
  }
  if (command == kCmdTakeoff) {
    return route.count == 0 || fail(where,
                                    "a take-off after a waypoint: expected take-off (22) only before the "
                                    "first waypoint");
  }
  if (command == kCmdReturnToLaunch) {
    return i + 1 == count || fail(where,
                                  "return to launch (20) before the end: expected it only as the last item "
                                  "(saflip returns to its start after the last waypoint)");
  }
  if (command != kCmdWaypoint) {
    return fail(where + ".command",
                "command " + std::to_string(command) + command_text(command) + "; expected " + kExpectedCommands);
  }
  if (frame != kFrameGlobalAmsl && frame != kFrameGlobalRelativeAlt) {
    return fail(where + ".frame", "frame " + std::to_string(frame) + frame_text(frame) +
                                      " is not supported for a waypoint: expected 0 (altitude above mean sea "
                                      "level) or 3 (altitude relative to home, the mission's origin)");
  }
  Eigen::Vector3d p_map_m;
  if (!read_position(item, where, frame, p_map_m)) {
    return false;
  }
  if (!route.add(p_map_m)) {
    return fail(where, "one waypoint too many: expected at most " + std::to_string(core::MissionRoute::kMaxWaypoints));
  }
  return true;
}

// A fence or rally points drawn in QGC would look enforced; the mission file's geofence is.
bool PlanReader::refuse_drawn(const json& root, const char* section, std::initializer_list<const char*> lists,
                              const std::string& why) {
  if (!root.contains(section) || !root[section].is_object()) {
    return true;
  }
  for (const char* list : lists) {
    const json& v = root[section].contains(list) ? root[section][list] : json::array();
    if (!v.is_array() || !v.empty()) {
      return fail(std::string(section) + "." + list, "expected none (an empty list): " + why);
    }
  }
  return true;
}

bool PlanReader::read(const json& root, core::MissionRoute& out) {
  if (!read_header(root)) {
    return false;
  }
  const json& items = root["mission"]["items"];
  core::MissionRoute route;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!read_item(items[i], i, items.size(), route)) {
      return false;
    }
  }
  if (route.count == 0) {
    return fail("mission.items", "no waypoint: expected 1.." + std::to_string(core::MissionRoute::kMaxWaypoints) +
                                     " waypoints (command 16)");
  }
  if (!refuse_drawn(root, "geoFence", {"polygons", "circles", "polygon"},
                    "saflip does not read QGC's fence; put it in the mission file's geofence (map, metres)") ||
      !refuse_drawn(root, "rallyPoints", {"points"},
                    "saflip returns to where the mission started; rally points are not flown")) {
    return false;
  }
  out = route;
  return true;
}

// nlohmann's messages start with "[json.exception.parse_error.101] "; the rest says where and why.
std::string without_exception_id(const std::string& what) {
  const std::size_t close = what.find("] ");
  return close == std::string::npos ? what : what.substr(close + 2);
}

}  // namespace

bool parse_qgc_plan(const std::string& json_text, const std::string& name, const Geodetic& origin,
                    core::MissionRoute& out, std::string& error) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {
    error = name + ": not valid JSON: " + without_exception_id(e.what());
    return false;
  }
  PlanReader reader(name, origin);
  try {
    if (!reader.read(root, out)) {
      error = reader.error();
      return false;
    }
  } catch (const json::exception& e) {  // a type this reader did not foresee: still a message, never a crash
    error = name + ": not a plan this reader understands: " + without_exception_id(e.what());
    return false;
  }
  return true;
}

bool load_qgc_plan(const std::string& path, const Geodetic& origin, core::MissionRoute& out, std::string& error) {
  std::string text;
  return read_file_text(path, text, error) && parse_qgc_plan(text, path, origin, out, error);
}

}  // namespace saflip::config
