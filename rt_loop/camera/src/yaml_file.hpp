#pragma once
// What the camera-file and extrinsics-file readers share: reading a file whole, parsing a YAML
// document with file:line: key messages, and the ROS-style matrix {rows: R, cols: C, data: [R*C
// numbers, row-major]} both formats use. Internal to saflip_camera; start-up code (allocates).

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "saflip/config/yaml_reader.hpp"

namespace saflip::camera::detail {

/// Reads root[key] with exactly `rows` rows and cols_min..cols_max columns of finite numbers into
/// `out` (row-major). On failure the reader's error names the line, key and what was expected.
/// Allocates; O(rows * cols).
bool read_matrix(config::detail::Reader& r, const YAML::Node& root, const char* key, int rows, int cols_min,
                 int cols_max, std::vector<double>& out);

/// Reads `path` whole into `text`; false with "PATH: cannot open the WHAT" in `error`.
bool read_whole_file(const std::string& path, const char* what, std::string& text, std::string& error);

/// Parses `text` as one YAML document and hands its root to `parse(root, reader)`; on failure
/// `error` holds the reader's message (file:line: key) or yaml-cpp's, naming `source`.
template <typename Parse>
bool parse_document(const std::string& text, const std::string& source, std::string& error, Parse&& parse) {
  config::detail::Reader r(source);
  const bool ok = config::detail::catching_yaml_errors(source, error, [&] {
    const YAML::Node root = YAML::Load(text);
    return parse(root, r);
  });
  if (!ok && error.empty()) {
    error = r.error();
  }
  return ok;
}

}  // namespace saflip::camera::detail
