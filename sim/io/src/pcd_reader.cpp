// PCD v0.7 (Point Cloud Library): header keywords VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH,
// HEIGHT, VIEWPOINT, POINTS, DATA (last), '#' comments; then the points, row-major, one record
// per point (binary: fields packed in FIELDS order; ascii: one line per point).
#include <charconv>
#include <string>
#include <vector>

#include "saflip/sim/point_cloud_io.hpp"
#include "scalar_field.hpp"

namespace saflip::sim {
namespace {

using detail::LineCursor;
using detail::Scalar;

constexpr std::uint64_t kMaxPoints = 200'000'000;
constexpr std::size_t kMaxHeaderLines = 1000;

struct Field {
  std::string name;
  std::size_t size = 0;
  char type = 'F';
  std::uint64_t count = 1;
  Scalar scalar = Scalar::kF32;
  std::size_t offset = 0;  // bytes into a binary record
};

bool parse_uint(std::string_view t, std::uint64_t& out) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

}  // namespace

bool parse_pcd(std::span<const std::uint8_t> bytes, const std::string& name, PointCloud& out, std::string& error) {
  LineCursor c(bytes);
  std::string_view line;
  std::vector<Field> fields;
  bool have_size = false, have_type = false, have_count = false, have_points = false;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false;
  std::string data;
  while (data.empty() && c.line_number() < kMaxHeaderLines && c.next(line)) {
    const auto t = detail::split(line);
    if (t.empty() || t[0].front() == '#') {
      continue;
    }
    const std::string where =
        name + ": header line " + std::to_string(c.line_number()) + " (" + std::string(t[0]) + ")";
    const std::size_t n = t.size() - 1;
    if (t[0] == "VERSION" || t[0] == "VIEWPOINT") {
      continue;
    }
    if (t[0] == "FIELDS") {
      fields.assign(n, Field{});
      for (std::size_t i = 0; i < n; ++i) {
        fields[i].name = std::string(t[i + 1]);
      }
      continue;
    }
    if ((t[0] == "SIZE" || t[0] == "TYPE" || t[0] == "COUNT") && (fields.empty() || n != fields.size())) {
      error = where + ": expected one value per field of FIELDS (" + std::to_string(fields.size()) + "), got " +
              std::to_string(n);
      return false;
    }
    if (t[0] == "SIZE") {
      for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t v = 0;
        if (!parse_uint(t[i + 1], v) || (v != 1 && v != 2 && v != 4 && v != 8)) {
          error = where + ": expected sizes 1, 2, 4 or 8, got '" + std::string(t[i + 1]) + "'";
          return false;
        }
        fields[i].size = static_cast<std::size_t>(v);
      }
      have_size = true;
    } else if (t[0] == "TYPE") {
      for (std::size_t i = 0; i < n; ++i) {
        if (t[i + 1].size() != 1 || (t[i + 1][0] != 'F' && t[i + 1][0] != 'I' && t[i + 1][0] != 'U')) {
          error = where + ": expected types F, I or U, got '" + std::string(t[i + 1]) + "'";
          return false;
        }
        fields[i].type = t[i + 1][0];
      }
      have_type = true;
    } else if (t[0] == "COUNT") {
      for (std::size_t i = 0; i < n; ++i) {
        if (!parse_uint(t[i + 1], fields[i].count) || fields[i].count == 0 || fields[i].count > 1'000'000) {
          error = where + ": expected counts 1..1000000, got '" + std::string(t[i + 1]) + "'";
          return false;
        }
      }
      have_count = true;
    } else if (t[0] == "WIDTH" || t[0] == "HEIGHT" || t[0] == "POINTS") {
      std::uint64_t v = 0;
      if (n != 1 || !parse_uint(t[1], v)) {
        error = where + ": expected one non-negative integer";
        return false;
      }
      (t[0] == "WIDTH" ? width : t[0] == "HEIGHT" ? height : points) = v;
      have_width = have_width || t[0] == "WIDTH";
      have_points = have_points || t[0] == "POINTS";
    } else if (t[0] == "DATA") {
      if (n != 1) {
        error = where + ": expected 'DATA ascii' or 'DATA binary'";
        return false;
      }
      data = std::string(t[1]);
    } else {
      error = where +
              ": unknown header keyword (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, "
              "VIEWPOINT, POINTS or DATA)";
      return false;
    }
  }
  if (data.empty()) {
    error = name + ": PCD header has no DATA line";
    return false;
  }
  if (data != "ascii" && data != "binary") {
    error = name + ": DATA " + data + " is not supported (expected ascii or binary)";
    return false;
  }
  if (fields.empty() || !have_size || !have_type || !have_width) {
    error = name + ": PCD header needs FIELDS, SIZE, TYPE and WIDTH before DATA";
    return false;
  }
  if (!have_count) {
    for (Field& f : fields) {
      f.count = 1;
    }
  }
  if (!have_points) {
    points = width * height;
  }
  if (height == 0 || width > kMaxPoints || height > kMaxPoints || points != width * height) {
    error = name + ": POINTS " + std::to_string(points) + " is not WIDTH x HEIGHT (" + std::to_string(width) + " x " +
            std::to_string(height) + ")";
    return false;
  }
  if (points > kMaxPoints) {
    error = name + ": " + std::to_string(points) + " points (expected at most " + std::to_string(kMaxPoints) + ")";
    return false;
  }
  std::size_t record = 0;
  std::size_t values = 0;
  int xyz[3] = {-1, -1, -1};
  const char* want[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    const auto s = detail::pcd_scalar(f.type, f.size);
    if (!s) {
      error = name + ": field '" + f.name + "' has TYPE " + f.type + " with SIZE " + std::to_string(f.size) +
              " (F needs 4 or 8)";
      return false;
    }
    f.scalar = *s;
    f.offset = record;
    record += f.size * static_cast<std::size_t>(f.count);
    values += static_cast<std::size_t>(f.count);
    for (int k = 0; k < 3; ++k) {
      if (f.name == want[k]) {
        xyz[k] = static_cast<int>(i);
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (xyz[k] < 0 || fields[static_cast<std::size_t>(xyz[k])].count != 1) {
      error = name + ": PCD has no single-valued field '" + want[k] + "' (expected x, y, z)";
      return false;
    }
  }

  PointCloud cloud;
  cloud.width = static_cast<std::uint32_t>(width);
  cloud.height = static_cast<std::uint32_t>(height);
  const auto body = bytes.subspan(c.offset());
  auto keep = [&cloud](double x, double y, double z) {
    const Eigen::Vector3f p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    cloud.non_finite += p.allFinite() ? 0U : 1U;
    cloud.points.push_back(p);
  };
  if (data == "binary") {
    if (points > body.size() / record) {
      error = name + ": DATA binary needs " + std::to_string(points) + " x " + std::to_string(record) +
              " bytes, the file has " + std::to_string(body.size()) + " after the header (truncated?)";
      return false;
    }
    cloud.points.reserve(static_cast<std::size_t>(points));
    for (std::uint64_t i = 0; i < points; ++i) {
      const std::uint8_t* r = body.data() + i * record;
      double v[3];
      for (int k = 0; k < 3; ++k) {
        const Field& f = fields[static_cast<std::size_t>(xyz[k])];
        v[k] = detail::load(r + f.offset, f.scalar, false);  // PCL writes host order: little endian
      }
      keep(v[0], v[1], v[2]);
    }
  } else {
    LineCursor body_lines(body);
    cloud.points.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(points, body.size() / 6 + 1)));
    for (std::uint64_t i = 0; i < points; ++i) {
      std::string_view l;
      std::vector<std::string_view> t;
      while (t.empty() && body_lines.next(l)) {
        t = detail::split(l);  // blank lines between points are tolerated
      }
      const std::string where = name + ": point " + std::to_string(i) + " (line " +
                                std::to_string(c.line_number() + body_lines.line_number()) + ")";
      if (t.empty()) {
        error = name + ": DATA ascii has " + std::to_string(i) + " points, the header says " + std::to_string(points) +
                " (truncated?)";
        return false;
      }
      if (t.size() != values) {
        error = where + ": expected " + std::to_string(values) + " values, got " + std::to_string(t.size());
        return false;
      }
      double v[3];
      for (int k = 0; k < 3; ++k) {
        std::size_t ti = 0;
        for (int f = 0; f < xyz[k]; ++f) {
          ti += static_cast<std::size_t>(fields[static_cast<std::size_t>(f)].count);
        }
        if (!detail::parse_number(t[ti], v[k])) {
          error = where + ": expected a number for field '" + want[k] + "', got '" + std::string(t[ti]) + "'";
          return false;
        }
      }
      keep(v[0], v[1], v[2]);
    }
  }
  out = std::move(cloud);
  return true;
}

}  // namespace saflip::sim
