// PLY (Greg Turk's format, as written by CloudCompare, Open3D, PCL, Meshlab): header lines up to
// end_header, then the elements in header order. Only the vertex element's x, y, z are kept;
// elements before it are skipped (with their lists), everything after it is ignored.
#include <charconv>
#include <optional>
#include <string>
#include <vector>

#include "saflip/sim/point_cloud_io.hpp"
#include "scalar_field.hpp"

namespace saflip::sim {
namespace {

using detail::LineCursor;
using detail::Scalar;

constexpr std::size_t kMaxHeaderBytes = 1 << 20;
constexpr std::uint64_t kMaxPoints = 200'000'000;

struct Property {
  std::string name;
  Scalar type = Scalar::kF32;
  bool is_list = false;
  Scalar count_type = Scalar::kU8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
};

enum class Encoding : std::uint8_t { kAscii, kLittle, kBig };

bool parse_count(std::string_view t, std::uint64_t& out) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
};

bool parse_header(std::span<const std::uint8_t> bytes, const std::string& name, Header& h, std::string& error) {
  LineCursor c(bytes);
  std::string_view line;
  if (!c.next(line) || line != "ply") {
    error = name + ": not a PLY file (expected 'ply' on the first line)";
    return false;
  }
  bool have_format = false;
  bool ended = false;
  while (!ended && c.offset() < kMaxHeaderBytes && c.next(line)) {
    const auto t = detail::split(line);
    const std::string where = name + ": header line " + std::to_string(c.line_number());
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") {
      continue;
    }
    if (t[0] == "end_header") {
      ended = true;
    } else if (t[0] == "format") {
      if (t.size() != 3 || t[2] != "1.0") {
        error = where + ": expected 'format ascii|binary_little_endian|binary_big_endian 1.0'";
        return false;
      }
      if (t[1] == "ascii") {
        h.encoding = Encoding::kAscii;
      } else if (t[1] == "binary_little_endian") {
        h.encoding = Encoding::kLittle;
      } else if (t[1] == "binary_big_endian") {
        h.encoding = Encoding::kBig;
      } else {
        error = where + ": unknown format '" + std::string(t[1]) +
                "' (expected ascii, binary_little_endian or binary_big_endian)";
        return false;
      }
      have_format = true;
    } else if (t[0] == "element") {
      Element e;
      if (t.size() != 3 || !parse_count(t[2], e.count)) {
        error = where + ": expected 'element NAME COUNT'";
        return false;
      }
      e.name = std::string(t[1]);
      h.elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (h.elements.empty()) {
        error = where + ": property before any element";
        return false;
      }
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        const auto ct = detail::ply_scalar(t[2]);
        const auto it = detail::ply_scalar(t[3]);
        if (!ct || !it || *ct == Scalar::kF32 || *ct == Scalar::kF64) {
          error = where + ": expected 'property list INTEGER_TYPE TYPE NAME'";
          return false;
        }
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        const auto ty = detail::ply_scalar(t[1]);
        if (!ty) {
          error = where + ": unknown property type '" + std::string(t[1]) + "'";
          return false;
        }
        p.type = *ty;
        p.name = std::string(t[2]);
      } else {
        error = where + ": expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'";
        return false;
      }
      h.elements.back().props.push_back(std::move(p));
    } else {
      error = where + ": unknown header keyword '" + std::string(t[0]) + "'";
      return false;
    }
  }
  if (!ended) {
    error = name + ": PLY header has no end_header line";
    return false;
  }
  if (!have_format) {
    error = name + ": PLY header has no format line";
    return false;
  }
  h.body_offset = c.offset();
  return true;
}

// Index of x, y, z among the vertex element's properties.
bool find_xyz(const Element& v, const std::string& name, int (&xyz)[3], std::string& error) {
  const char* want[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    xyz[k] = -1;
    for (std::size_t i = 0; i < v.props.size(); ++i) {
      if (v.props[i].name == want[k] && !v.props[i].is_list) {
        xyz[k] = static_cast<int>(i);
      }
    }
    if (xyz[k] < 0) {
      error = name + ": element 'vertex' has no scalar property '" + want[k] + "' (expected x, y, z)";
      return false;
    }
  }
  return true;
}

void keep(PointCloud& out, double x, double y, double z) {
  const Eigen::Vector3f p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  if (!p.allFinite()) {
    ++out.non_finite;
  }
  out.points.push_back(p);
}

bool read_binary(std::span<const std::uint8_t> body, const Header& h, std::size_t vertex, const int (&xyz)[3],
                 const std::string& name, PointCloud& out, std::string& error) {
  const bool big = h.encoding == Encoding::kBig;
  std::size_t pos = 0;
  auto truncated = [&](const Element& e, std::uint64_t item) {
    error = name + ": element '" + e.name + "' item " + std::to_string(item) + " of " + std::to_string(e.count) +
            ": the file ends early (truncated?)";
    return false;
  };
  for (std::size_t ei = 0; ei <= vertex; ++ei) {
    const Element& e = h.elements[ei];
    if (e.props.empty()) {
      continue;  // takes no bytes; a huge count must not turn into a long empty loop
    }
    bool fixed = true;
    std::size_t record = 0;
    for (const Property& p : e.props) {
      fixed = fixed && !p.is_list;
      record += detail::size_of(p.type);
    }
    if (fixed && record > 0 && e.count > (body.size() - pos) / record) {
      return truncated(e, (body.size() - pos) / record);
    }
    if (ei == vertex) {
      out.points.reserve(static_cast<std::size_t>(e.count));
    }
    for (std::uint64_t item = 0; item < e.count; ++item) {
      double v[3] = {0, 0, 0};
      for (std::size_t pi = 0; pi < e.props.size(); ++pi) {
        const Property& p = e.props[pi];
        std::uint64_t n = 1;
        if (p.is_list) {
          if (body.size() - pos < detail::size_of(p.count_type)) {
            return truncated(e, item);
          }
          const double c = detail::load(body.data() + pos, p.count_type, big);
          if (!(c >= 0.0) || c > 1e9) {
            error = name + ": element '" + e.name + "' item " + std::to_string(item) + ": bad list length";
            return false;
          }
          n = static_cast<std::uint64_t>(c);
          pos += detail::size_of(p.count_type);
        }
        const std::size_t bytes = detail::size_of(p.type);
        if (n > (body.size() - pos) / bytes) {
          return truncated(e, item);
        }
        if (ei == vertex && !p.is_list) {
          for (int k = 0; k < 3; ++k) {
            if (static_cast<std::size_t>(xyz[k]) == pi) {
              v[k] = detail::load(body.data() + pos, p.type, big);
            }
          }
        }
        pos += static_cast<std::size_t>(n) * bytes;
      }
      if (ei == vertex) {
        keep(out, v[0], v[1], v[2]);
      }
    }
  }
  return true;
}

bool read_ascii(std::span<const std::uint8_t> body, const Header& h, std::size_t vertex, const int (&xyz)[3],
                const std::string& name, std::size_t header_lines, PointCloud& out, std::string& error) {
  LineCursor c(body);
  std::string_view line;
  for (std::size_t ei = 0; ei <= vertex; ++ei) {
    const Element& e = h.elements[ei];
    if (ei == vertex) {
      // At least two bytes per value on a line: never reserve more than the body can hold.
      out.points.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, body.size() / 6 + 1)));
    }
    for (std::uint64_t item = 0; item < e.count; ++item) {
      if (!c.next(line)) {
        error = name + ": element '" + e.name + "' has " + std::to_string(item) + " lines, the header says " +
                std::to_string(e.count) + " (truncated?)";
        return false;
      }
      const auto t = detail::split(line);
      const std::string where = name + ": line " + std::to_string(header_lines + c.line_number());
      std::size_t ti = 0;
      double v[3] = {0, 0, 0};
      for (std::size_t pi = 0; pi < e.props.size(); ++pi) {
        const Property& p = e.props[pi];
        std::uint64_t n = 1;
        if (p.is_list) {
          double cnt = 0;
          if (ti >= t.size() || !detail::parse_number(t[ti], cnt) || !(cnt >= 0.0) || cnt > 1e9) {
            error = where + ": expected a list length for '" + p.name + "'";
            return false;
          }
          n = static_cast<std::uint64_t>(cnt);
          ++ti;
        }
        for (std::uint64_t k = 0; k < n; ++k, ++ti) {
          double val = 0;
          if (ti >= t.size() || !detail::parse_number(t[ti], val)) {
            error = where + ": expected a number for property '" + p.name + "' of element '" + e.name + "'" +
                    (ti < t.size() ? ", got '" + std::string(t[ti]) + "'" : ", the line ends");
            return false;
          }
          if (ei == vertex && !p.is_list) {
            for (int a = 0; a < 3; ++a) {
              if (static_cast<std::size_t>(xyz[a]) == pi) {
                v[a] = val;
              }
            }
          }
        }
      }
      if (ti != t.size()) {
        error = where + ": " + std::to_string(t.size() - ti) + " value(s) more than element '" + e.name + "' has";
        return false;
      }
      if (ei == vertex) {
        keep(out, v[0], v[1], v[2]);
      }
    }
  }
  return true;
}

}  // namespace

bool parse_ply(std::span<const std::uint8_t> bytes, const std::string& name, PointCloud& out, std::string& error) {
  Header h;
  if (!parse_header(bytes, name, h, error)) {
    return false;
  }
  std::size_t vertex = h.elements.size();
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    if (h.elements[i].name == "vertex") {
      vertex = i;
      break;
    }
  }
  if (vertex == h.elements.size()) {
    error = name + ": PLY header has no 'element vertex' (expected a point cloud with x, y, z)";
    return false;
  }
  int xyz[3];
  if (!find_xyz(h.elements[vertex], name, xyz, error)) {
    return false;
  }
  if (h.elements[vertex].count > kMaxPoints) {
    error = name + ": " + std::to_string(h.elements[vertex].count) + " vertices (expected at most " +
            std::to_string(kMaxPoints) + ")";
    return false;
  }
  PointCloud cloud;
  const auto body = bytes.subspan(h.body_offset);
  std::size_t header_lines = 0;
  for (std::size_t i = 0; i < h.body_offset; ++i) {
    header_lines += bytes[i] == '\n' ? 1U : 0U;
  }
  const bool ok = h.encoding == Encoding::kAscii ? read_ascii(body, h, vertex, xyz, name, header_lines, cloud, error)
                                                 : read_binary(body, h, vertex, xyz, name, cloud, error);
  if (!ok) {
    return false;
  }
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  out = std::move(cloud);
  return true;
}

}  // namespace saflip::sim
