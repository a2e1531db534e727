#pragma once
// Checked reading of YAML nodes: every accessor either stores a valid value or records one message
// "FILE:LINE: key 'a.b': expected ..., got ..." and returns false. Shared by saflip's YAML loaders (planner, mission,
// simulator).

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace saflip::config::detail {

/// A closed or open interval for messages and checks.
struct Range {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
  [[nodiscard]] bool contains(double v) const;
  [[nodiscard]] std::string text() const;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  /// Records the first error only: later ones are consequences.
  bool fail(const YAML::Node& at, const std::string& key_path, const std::string& what);
  /// `parent` is the map the key is missing from: its first line is the message's line (a missing
  /// key has no position of its own).
  bool fail_missing(const YAML::Node& parent, const std::string& key_path, const std::string& expected);
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const std::string& file() const { return file_; }

  /// `n` must be a map whose keys are all in `allowed`, none twice.
  bool map_keys(const YAML::Node& n, const std::string& path, std::span<const char* const> allowed);
  bool map_keys(const YAML::Node& n, const std::string& path, std::initializer_list<const char*> allowed) {
    return map_keys(n, path, std::span<const char* const>(allowed.begin(), allowed.size()));
  }
  /// Optional keys: absent leaves `out` unchanged and succeeds.
  bool number(const YAML::Node& map, const char* key, const std::string& path, const Range& r, double& out);
  bool integer(const YAML::Node& map, const char* key, const std::string& path, std::int64_t lo, std::int64_t hi,
               std::int64_t& out);
  /// Only `true` or `false`: YAML 1.1's yes/no/on/off are refused, so a typo is never a setting.
  bool boolean(const YAML::Node& map, const char* key, const std::string& path, bool& out);
  bool choice(const YAML::Node& map, const char* key, const std::string& path,
              std::initializer_list<const char*> options, std::string& out);
  /// A sequence of `dims`-number sequences, between min_count and max_count entries.
  bool tuples(const YAML::Node& map, const char* key, const std::string& path, std::size_t dims, std::size_t min_count,
              std::size_t max_count, std::vector<std::vector<double>>& out);

  static std::string join(const std::string& path, const char* key);
  static std::string describe(const YAML::Node& n);

 private:
  std::string file_;
  std::string error_;
};

/// A file a configuration names, relative to the folder of the file that names it (`base_dir`;
/// empty: the working directory); absolute paths stay. Lexically normalised. Host code, allocates.
std::string resolve_path(const std::string& base_dir, const std::string& p);

/// Runs `read` (a loader that records its own errors and returns false) and turns what yaml-cpp
/// throws into a message naming `file`: a syntax error with its line and column, anything else as
/// yaml-cpp words it. Host code.
std::string yaml_syntax_message(const std::string& file, const YAML::ParserException& e);
template <typename Read>
bool catching_yaml_errors(const std::string& file, std::string& error, Read&& read) {
  try {
    return read();
  } catch (const YAML::ParserException& e) {
    error = yaml_syntax_message(file, e);
  } catch (const YAML::Exception& e) {
    error = file + ": " + e.what();
  }
  return false;
}

}  // namespace saflip::config::detail
