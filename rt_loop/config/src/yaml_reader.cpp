#include "saflip/config/yaml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

namespace saflip::config::detail {
namespace {

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string options_text(std::span<const char* const> options) {
  std::string s;
  for (const char* o : options) {
    s += s.empty() ? "" : ", ";
    s += o;
  }
  return s;
}

// yaml-cpp's decode accepts "0x10" and "1e3" for numbers; it also accepts "nan" and "inf", which no
// file here means, so those are refused as out of range by the callers' finite checks.
bool decode_double(const YAML::Node& n, double& out) {
  return n.IsScalar() && YAML::convert<double>::decode(n, out);
}

}  // namespace

std::string yaml_syntax_message(const std::string& file, const YAML::ParserException& e) {
  return file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
         ": not valid YAML: " + e.msg;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) {
    return false;
  }
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::text() const {
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
}

bool Reader::fail(const YAML::Node& at, const std::string& key_path, const std::string& what) {
  if (error_.empty()) {
    std::string where = file_;
    if (at.IsDefined()) {  // a missing node has no position (and Mark() would throw)
      const YAML::Mark m = at.Mark();
      if (m.line >= 0) {
        where += ":" + std::to_string(m.line + 1);
      }
    }
    error_ = where + ": key '" + key_path + "': " + what;
  }
  return false;
}

bool Reader::fail_missing(const YAML::Node& parent, const std::string& key_path, const std::string& expected) {
  if (error_.empty()) {
    std::string where = file_;
    // The map the key belongs in; an empty document has no position, so the file's first line.
    int line = 1;
    if (parent.IsDefined() && !parent.IsNull()) {
      const YAML::Mark m = parent.Mark();
      line = m.line >= 0 ? m.line + 1 : 1;
    }
    where += ":" + std::to_string(line);
    error_ = where + ": key '" + key_path + "': missing, expected " + expected;
  }
  return false;
}

std::string Reader::join(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

std::string Reader::describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing";
  }
  return "something else";
}

bool Reader::map_keys(const YAML::Node& n, const std::string& path, std::span<const char* const> allowed) {
  if (!n.IsMap()) {
    return fail(n, path.empty() ? "(top level)" : path, "expected a map of keys, got " + describe(n));
  }
  std::set<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) {
      return fail(kv.first, path.empty() ? "(top level)" : path, "expected plain key names, got " + describe(kv.first));
    }
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const char* a : allowed) {
      known = known || key == a;
    }
    if (!known) {
      return fail(kv.first, join(path, key.c_str()), "unknown key (expected one of: " + options_text(allowed) + ")");
    }
    if (!seen.insert(key).second) {
      return fail(kv.first, join(path, key.c_str()), "given twice (expected each key once)");
    }
  }
  return true;
}

bool Reader::number(const YAML::Node& map, const char* key, const std::string& path, const Range& r, double& out) {
  const YAML::Node n = map[key];
  if (!n) {
    return true;
  }
  double v = 0.0;
  if (!decode_double(n, v)) {
    return fail(n, join(path, key), "expected a number in " + r.text() + ", got " + describe(n));
  }
  if (!r.contains(v)) {
    return fail(n, join(path, key), "expected a number in " + r.text() + ", got " + n.Scalar());
  }
  out = v;
  return true;
}

bool Reader::integer(const YAML::Node& map, const char* key, const std::string& path, std::int64_t lo, std::int64_t hi,
                     std::int64_t& out) {
  const YAML::Node n = map[key];
  if (!n) {
    return true;
  }
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
    return fail(n, join(path, key), "expected " + expected + ", got " + describe(n));
  }
  if (v < lo || v > hi) {
    return fail(n, join(path, key), "expected " + expected + ", got " + n.Scalar());
  }
  out = v;
  return true;
}

bool Reader::boolean(const YAML::Node& map, const char* key, const std::string& path, bool& out) {
  const YAML::Node n = map[key];
  if (!n) {
    return true;
  }
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) {
    out = n.Scalar() == "true";
    return true;
  }
  return fail(n, join(path, key), "expected true or false, got " + describe(n));
}

bool Reader::choice(const YAML::Node& map, const char* key, const std::string& path,
                    std::initializer_list<const char*> options, std::string& out) {
  const YAML::Node n = map[key];
  if (!n) {
    return true;
  }
  if (n.IsScalar()) {
    for (const char* o : options) {
      if (n.Scalar() == o) {
        out = o;
        return true;
      }
    }
  }
  return fail(n, join(path, key),
              "expected one of: " + options_text(std::span<const char* const>(options.begin(), options.size())) +
                  ", got " + describe(n));
}

bool Reader::tuples(const YAML::Node& map, const char* key, const std::string& path, std::size_t dims,
                    std::size_t min_count, std::size_t max_count, std::vector<std::vector<double>>& out) {
  const YAML::Node n = map[key];
  const std::string expected = "a list of " + std::to_string(min_count) + ".." + std::to_string(max_count) + " [" +
                               std::to_string(dims) + " numbers] entries";
  if (!n.IsSequence()) {
    return fail(n, join(path, key), "expected " + expected + ", got " + describe(n));
  }
  if (n.size() < min_count || n.size() > max_count) {
    return fail(n, join(path, key), "expected " + expected + ", got " + std::to_string(n.size()) + " entries");
  }
  out.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string item = join(path, key) + "[" + std::to_string(i) + "]";
    if (!e.IsSequence() || e.size() != dims) {
      return fail(e, item, "expected a list of " + std::to_string(dims) + " numbers, got " + describe(e));
    }
    std::vector<double> t(dims);
    for (std::size_t k = 0; k < dims; ++k) {
      if (!decode_double(e[k], t[k]) || !std::isfinite(t[k])) {
        return fail(e[k], item, "expected a finite number, got " + describe(e[k]));
      }
    }
    out.push_back(std::move(t));
  }
  return true;
}

std::string resolve_path(const std::string& base_dir, const std::string& p) {
  const std::filesystem::path path(p);
  if (path.is_absolute() || base_dir.empty()) {
    return path.lexically_normal().string();
  }
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace saflip::config::detail
