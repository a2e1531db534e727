#include "yaml_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace saflip::camera::detail {

using config::detail::Reader;

bool read_matrix(Reader& r, const YAML::Node& root, const char* key, int rows, int cols_min, int cols_max,
                 std::vector<double>& out) {
  const YAML::Node n = root[key];
  const std::string expected =
      "{rows: " + std::to_string(rows) + ", cols: " +
      (cols_min == cols_max ? std::to_string(cols_min) : std::to_string(cols_min) + ".." + std::to_string(cols_max)) +
      ", data: [numbers, row-major]}";
  if (!n) {
    return r.fail_missing(root, key, expected);
  }
  if (!n.IsMap() || !r.map_keys(n, key, {"rows", "cols", "data"})) {
    return r.error().empty() ? r.fail(n, key, "expected " + expected + ", got " + Reader::describe(n)) : false;
  }
  std::int64_t nr = -1;
  std::int64_t nc = -1;
  if (!r.integer(n, "rows", key, rows, rows, nr) || !r.integer(n, "cols", key, cols_min, cols_max, nc)) {
    return false;
  }
  if (nr < 0 || nc < 0) {
    return r.fail(n, key, "expected " + expected + " (rows and cols are required)");
  }
  const YAML::Node data = n["data"];
  const auto count = static_cast<std::size_t>(nr * nc);
  if (!data.IsSequence() || data.size() != count) {
    return r.fail(data.IsDefined() ? data : n, Reader::join(key, "data"),
                  "expected a list of " + std::to_string(count) + " numbers, got " + Reader::describe(data));
  }
  out.assign(count, 0.0);
  for (std::size_t i = 0; i < count; ++i) {
    if (!data[i].IsScalar() || !YAML::convert<double>::decode(data[i], out[i]) || !std::isfinite(out[i])) {
      return r.fail(data[i], Reader::join(key, "data") + "[" + std::to_string(i) + "]",
                    "expected a finite number, got " + Reader::describe(data[i]));
    }
  }
  return true;
}

bool read_whole_file(const std::string& path, const char* what, std::string& text, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open the " + what;
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

}  // namespace saflip::camera::detail
