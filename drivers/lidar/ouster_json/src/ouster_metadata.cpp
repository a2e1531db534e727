#include "saflip/ouster/ouster_metadata.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace saflip::drivers::ouster {
namespace {

using nlohmann::json;

// First of the given object paths that holds `key`, or nullptr.
const json* find(const json& root, std::initializer_list<const char*> parents, const char* key) {
  if (root.contains(key)) {
    return &root[key];
  }
  for (const char* p : parents) {
    if (root.contains(p) && root[p].is_object() && root[p].contains(key)) {
      return &root[p][key];
    }
  }
  return nullptr;
}

struct Ctx {
  const std::string& source;
  std::string& error;
  bool fail(const std::string& key, const std::string& expected) {
    error = source + ": key '" + key + "': expected " + expected;
    return false;
  }
};

bool number_array(Ctx& ctx, const json* v, const char* key, std::size_t min_size, std::vector<double>& out) {
  if (v == nullptr) {
    return ctx.fail(key, "an array of numbers (missing)");
  }
  if (!v->is_array() || v->size() < min_size) {
    return ctx.fail(key, "an array of numbers");
  }
  out.clear();
  for (const auto& e : *v) {
    if (!e.is_number()) {
      return ctx.fail(key, "numbers only");
    }
    out.push_back(e.get<double>());
  }
  return true;
}

double default_n_mm(const std::string& prod_line) {
  if (prod_line.rfind("OS-0-", 0) == 0) {
    return 27.67;
  }
  if (prod_line.rfind("OS-1-", 0) == 0) {
    return 15.806;
  }
  if (prod_line.rfind("OS-2-", 0) == 0) {
    return 13.762;
  }
  return 12.163;
}

bool parse_mode(const std::string& mode, std::uint32_t& width, double& hz) {
  unsigned w = 0;
  unsigned f = 0;
  char tail = 0;
  if (std::sscanf(mode.c_str(), "%ux%u%c", &w, &f, &tail) != 2 || f == 0) {
    return false;
  }
  width = w;
  hz = f;
  return true;
}

bool parse_json(const json& root, Ctx& ctx, SensorInfo& info, MetadataNotes& notes) {
  if (!root.is_object()) {
    return ctx.fail("(top level)", "a JSON object");
  }
  if (const json* v = find(root, {"sensor_info"}, "prod_line"); v != nullptr && v->is_string()) {
    info.prod_line = v->get<std::string>();
  }
  if (const json* v = find(root, {"sensor_info"}, "prod_sn"); v != nullptr) {
    if (v->is_string() && !v->get<std::string>().empty()) {
      const std::string& sn = v->get_ref<const std::string&>();
      const auto [end, ec] = std::from_chars(sn.data(), sn.data() + sn.size(), info.serial);
      if (ec != std::errc() || end != sn.data() + sn.size()) {
        return ctx.fail("prod_sn", "a decimal serial number");
      }
    } else if (v->is_number_unsigned()) {
      info.serial = v->get<std::uint64_t>();
    }
  }
  if (const json* v = find(root, {"sensor_info"}, "initialization_id"); v != nullptr) {
    if (!v->is_number_unsigned() || v->get<std::uint64_t>() > 0xFFFFFF) {
      return ctx.fail("initialization_id", "an unsigned 24-bit number");
    }
    info.init_id = v->get<std::uint32_t>();
  }
  if (!number_array(ctx, find(root, {"beam_intrinsics"}, "beam_altitude_angles"), "beam_altitude_angles", 1,
                    info.beam_altitude_deg) ||
      !number_array(ctx, find(root, {"beam_intrinsics"}, "beam_azimuth_angles"), "beam_azimuth_angles", 1,
                    info.beam_azimuth_deg)) {
    return false;
  }
  info.pixels_per_column = static_cast<std::uint32_t>(info.beam_altitude_deg.size());
  if (const json* v = find(root, {"beam_intrinsics"}, "lidar_origin_to_beam_origin_mm"); v != nullptr) {
    if (!v->is_number()) {
      return ctx.fail("lidar_origin_to_beam_origin_mm", "a number (mm)");
    }
    info.lidar_origin_to_beam_origin_mm = v->get<double>();
  } else {
    info.lidar_origin_to_beam_origin_mm = default_n_mm(info.prod_line);
  }
  if (const json* v = find(root, {"lidar_intrinsics"}, "lidar_to_sensor_transform"); v != nullptr) {
    std::vector<double> t;
    if (!number_array(ctx, v, "lidar_to_sensor_transform", 16, t) || t.size() != 16) {
      return ctx.fail("lidar_to_sensor_transform", "16 numbers (row-major 4x4, mm)");
    }
    std::copy(t.begin(), t.end(), info.lidar_to_sensor_transform.begin());
  }
  std::uint32_t width = 0;
  if (const json* v = find(root, {"config_params"}, "lidar_mode"); v != nullptr) {
    if (!v->is_string() || !parse_mode(v->get<std::string>(), width, info.frequency_hz)) {
      return ctx.fail("lidar_mode", "a string like \"1024x10\"");
    }
  }
  const json* fmt = find(root, {}, "data_format");
  if (fmt == nullptr) {
    fmt = find(root, {}, "lidar_data_format");
  }
  if (fmt != nullptr && !fmt->is_object()) {
    return ctx.fail("data_format", "an object");
  }
  auto fmt_uint = [&](const char* key, std::uint32_t& out) {
    if (fmt == nullptr || !fmt->contains(key)) {
      return true;
    }
    const json& v = (*fmt)[key];
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 65536) {
      return ctx.fail(std::string("data_format.") + key, "an unsigned number");
    }
    out = v.get<std::uint32_t>();
    return true;
  };
  std::uint32_t pixels = info.pixels_per_column;
  if (!fmt_uint("columns_per_frame", width) || !fmt_uint("columns_per_packet", info.columns_per_packet) ||
      !fmt_uint("pixels_per_column", pixels)) {
    return false;
  }
  if (width == 0) {
    return ctx.fail("lidar_mode", "present (or data_format.columns_per_frame)");
  }
  info.columns_per_frame = width;
  if (pixels != info.pixels_per_column) {
    return ctx.fail("data_format.pixels_per_column",
                    "the number of beam_altitude_angles (" + std::to_string(info.pixels_per_column) + ")");
  }
  info.column_window_first = 0;
  info.column_window_last = width - 1;
  if (fmt != nullptr && fmt->contains("column_window")) {
    const json& cw = (*fmt)["column_window"];
    if (!cw.is_array() || cw.size() != 2 || !cw[0].is_number_unsigned() || !cw[1].is_number_unsigned()) {
      return ctx.fail("data_format.column_window", "[first, last] column indices");
    }
    info.column_window_first = cw[0].get<std::uint32_t>();
    info.column_window_last = cw[1].get<std::uint32_t>();
  }
  if (fmt != nullptr && fmt->contains("pixel_shift_by_row")) {
    const json& ps = (*fmt)["pixel_shift_by_row"];
    if (!ps.is_array()) {
      return ctx.fail("data_format.pixel_shift_by_row", "an array of integers");
    }
    for (const auto& e : ps) {
      if (!e.is_number_integer()) {
        return ctx.fail("data_format.pixel_shift_by_row", "integers only");
      }
      info.pixel_shift_by_row.push_back(e.get<int>());
    }
  }
  const json* prof = fmt != nullptr && fmt->contains("udp_profile_lidar")
                         ? &(*fmt)["udp_profile_lidar"]
                         : find(root, {"config_params"}, "udp_profile_lidar");
  if (prof != nullptr) {
    const std::string p = prof->is_string() ? prof->get<std::string>() : "";
    if (p == "LEGACY") {
      info.profile = Profile::kLegacy;
    } else if (p == "RNG19_RFL8_SIG16_NIR16") {
      info.profile = Profile::kRng19Rfl8Sig16Nir16;
    } else {
      return ctx.fail("udp_profile_lidar", "LEGACY or RNG19_RFL8_SIG16_NIR16 (got \"" + p + "\")");
    }
    notes.profile_named = true;
  }
  auto port = [&](const char* key, std::uint16_t& out) {
    const json* v = find(root, {"config_params"}, key);
    if (v == nullptr || v->is_null()) {
      return true;
    }
    if (!v->is_number_unsigned() || v->get<std::uint64_t>() > 65535 || v->get<std::uint64_t>() == 0) {
      return ctx.fail(key, "a UDP port 1..65535");
    }
    out = v->get<std::uint16_t>();
    return true;
  };
  if (!port("udp_port_lidar", info.udp_port_lidar) || !port("udp_port_imu", info.udp_port_imu)) {
    return false;
  }
  const char* what = nullptr;
  if (!validate(info, what)) {
    ctx.error = ctx.source + ": " + what;
    return false;
  }
  return true;
}

}  // namespace

bool parse_sensor_info(std::string_view json_text, const std::string& source, SensorInfo& out, std::string& error,
                       MetadataNotes* notes) {
  const json root = json::parse(json_text.begin(), json_text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) {
    error = source + ": not valid JSON";
    return false;
  }
  SensorInfo info;
  MetadataNotes n;
  Ctx ctx{source, error};
  // Built without exceptions: parse_json checks every value's type before it reads it, so no
  // accessor of nlohmann-json can fail (one that did would end the program, not throw).
  if (!parse_json(root, ctx, info, n)) {
    return false;
  }
  out = std::move(info);
  if (notes != nullptr) {
    *notes = n;
  }
  return true;
}

bool load_sensor_info(const std::string& path, SensorInfo& out, std::string& error, MetadataNotes* notes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open metadata file";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_sensor_info(ss.str(), path, out, error, notes);
}

}  // namespace saflip::drivers::ouster
