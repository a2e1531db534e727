#pragma once
// One file written whole, with the error naming it (metrics.json, image_scores.csv). Host code:
// allocates; one thread.

#include <fstream>
#include <string>

namespace saflip::sim::detail {

inline bool write_file(const std::string& path, const std::string& text, std::string& error) {
  std::ofstream f(path);
  if (!f) {
    error = path + ": cannot open for writing";
    return false;
  }
  f << text;
  f.close();
  if (!f) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace saflip::sim::detail
