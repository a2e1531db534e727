#include "saflip/sim/point_cloud_io.hpp"

#include <fstream>
#include <iterator>
#include <string_view>

#include "scalar_field.hpp"

namespace saflip::sim {

CloudFormat detect_cloud_format(std::span<const std::uint8_t> bytes) {
  detail::LineCursor c(bytes);
  std::string_view line;
  if (!c.next(line)) {
    return CloudFormat::kUnknown;
  }
  if (line == "ply") {
    return CloudFormat::kPly;
  }
  // PCD: optional '#' comments, then a header keyword.
  for (int i = 0; i < 64; ++i) {
    const auto t = detail::split(line);
    if (!t.empty() && t[0].front() != '#') {
      const std::string_view k = t[0];
      return k == "VERSION" || k == "FIELDS" ? CloudFormat::kPcd : CloudFormat::kUnknown;
    }
    if (!c.next(line)) {
      break;
    }
  }
  return CloudFormat::kUnknown;
}

bool read_point_cloud(const std::string& path, PointCloud& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open the file";
    return false;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    error = path + ": cannot read the file";
    return false;
  }
  switch (detect_cloud_format(bytes)) {
    case CloudFormat::kPly:
      return parse_ply(bytes, path, out, error);
    case CloudFormat::kPcd:
      return parse_pcd(bytes, path, out, error);
    case CloudFormat::kUnknown:
      break;
  }
  error = path + ": not a point cloud (expected a PLY file starting 'ply' or a PCD file with a VERSION/FIELDS header)";
  return false;
}

}  // namespace saflip::sim
