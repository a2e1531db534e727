#pragma once
// Reads an Ouster metadata JSON (sensor_info as the sensor's HTTP API or the SDK writes it) into a
// SensorInfo, at start-up. Accepts the flat layout of firmware 1.x/2.x (beam_altitude_angles,
// data_format, lidar_mode at the top level; as in ../shared/data/lidar/ouster) and the nested
// layout of newer SDKs (beam_intrinsics, lidar_intrinsics, lidar_data_format, config_params,
// sensor_info). Missing optional fields take the SDK's defaults: lidar_origin_to_beam_origin_mm by
// product line (OS-0 27.67, OS-1 15.806, OS-2 13.762, else 12.163), lidar_to_sensor_transform a
// 180 deg turn about z plus 36.18 mm up, 16 columns per packet, the full column window, width and
// rate from lidar_mode. Host/start-up only: allocates, uses nlohmann-json.

#include <string>
#include <string_view>

#include "saflip/ouster/ouster_packet.hpp"

namespace saflip::drivers::ouster {

struct MetadataNotes {
  bool profile_named = false;  // udp_profile_lidar present; otherwise LEGACY was assumed
};

/// Parses `json_text`. On failure returns false and `error` names the key and what was expected
/// (prefixed by `source`, e.g. the file name). The result passes validate().
bool parse_sensor_info(std::string_view json_text, const std::string& source, SensorInfo& out, std::string& error,
                       MetadataNotes* notes = nullptr);
/// Reads and parses a file.
bool load_sensor_info(const std::string& path, SensorInfo& out, std::string& error, MetadataNotes* notes = nullptr);

}  // namespace saflip::drivers::ouster
