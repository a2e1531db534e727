#pragma once
// Waypoints from a QGroundControl plan file (`.plan`, JSON; QGC's "Plan File Format"), mapped to
// `map` (ENU, metres) about a geodetic origin (DESIGN 8): operators draw routes in QGC.
//
// What is read (everything else is refused with the item's index and what was expected):
//   fileType "Plan", version 1; mission.version 2 (or absent); mission.items, in order:
//   - SimpleItem command 16 (waypoint), frame 0 (altitude above mean sea level) or 3 (altitude
//     relative to home, which here is the origin: z above origin.h_m). Latitude, longitude and
//     altitude are params[4..6] (QGC's current form) or `coordinate` beside 4 params (QGC's older
//     form). Each waypoint is a landmark: its hold time, acceptance and pass radii, yaw and
//     autoContinue are not used (saflip plans the view poses, the yaw and the images itself).
//   - command 22 (take-off), only before the first waypoint: not a landmark, saflip climbs from
//     wherever the vehicle starts (issue 14, section 3); its position is not read.
//   - command 20 (return to launch), only as the last item: saflip returns to its start anyway.
//   Refused: ComplexItem (survey, corridor scan: saflip sweeps between the landmarks itself), any
//   other command (land, loiter, delay, jump, speed, camera and gimbal: they would be silently not
//   flown), terrain frames (no terrain model here), a waypoint more than 10 km from the origin (a
//   wrong origin), a non-empty geoFence or rallyPoints (the mission file's geofence is the fence:
//   a fence drawn in QGC must not look enforced when it is not), no waypoint, more than 256.
//   Latitudes [-90, 90] deg, longitudes [-180, 180] deg, altitudes [-2000, 10000] m, all finite
//   (QGC writes NaN as null: refused where a position needs it).
//
// The origin's and the AMSL waypoints' heights are both above mean sea level and are converted as
// ellipsoidal heights (wgs84_enu.hpp: the geoid's offset cancels to centimetres across a site).
//
// Messages: "FILE: mission.items[3] (QGC item 4): ... expected ..., got ...". Host and start-up code
// only: allocates, uses nlohmann-json (exceptions caught here). Never throws; thread-safe. O(items).

#include <string>

#include "saflip/config/wgs84_enu.hpp"
#include "saflip/core/mission.hpp"

namespace saflip::config {

/// How far from the origin a waypoint may be: an inspection route spans a pit, not a country, so a
/// waypoint beyond this means the origin (or the plan) is not the site's.
inline constexpr double kQgcMaxDistanceFromOrigin_m = 10'000.0;

/// Reads the plan at `path`; on success replaces `out`'s waypoints, on failure leaves `out` as it
/// was and fills `error`.
bool load_qgc_plan(const std::string& path, const Geodetic& origin, core::MissionRoute& out, std::string& error);
/// The same from JSON text; `name` stands for the file in messages.
bool parse_qgc_plan(const std::string& json_text, const std::string& name, const Geodetic& origin,
                    core::MissionRoute& out, std::string& error);

}  // namespace saflip::config
