#include "cmd_can_profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace saflip::tool::can {

ImuProfile ImuProfile::builtin() {
  ImuProfile p;
  p.keys_ = {
      {0.0, {0.10, -0.20, 0.30}, {0.50, -0.25, 9.80665}}, {1.0, {0.30, -0.10, 0.20}, {0.80, 0.25, 9.60}},
      {2.0, {-0.20, 0.15, 0.40}, {0.20, 0.50, 10.00}},    {3.0, {-0.10, 0.25, 0.10}, {-0.40, 0.10, 9.90}},
      {4.0, {0.10, -0.20, 0.30}, {0.50, -0.25, 9.80665}},
  };
  return p;
}

bool ImuProfile::load(const std::string& path, ImuProfile& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::string line;
  std::getline(in, line);
  if (line.rfind("t_s,omega_x,omega_y,omega_z,f_x,f_y,f_z", 0) != 0) {
    error = path + ":1: expected the header t_s,omega_x,omega_y,omega_z,f_x,f_y,f_z";
    return false;
  }
  std::vector<ProfileKey> keys;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    std::stringstream ss(line);
    std::array<double, 7> v{};
    std::string cell;
    std::size_t n = 0;
    bool ok = true;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      ok = ok && n < v.size() && end != cell.c_str() && std::isfinite(x);
      if (n < v.size()) {
        v[n] = x;
      }
      ++n;
    }
    if (!ok || n != v.size()) {
      error = path + ":" + std::to_string(lineno) + ": expected 7 finite numbers";
      return false;
    }
    if ((keys.empty() && v[0] != 0.0) || (!keys.empty() && v[0] <= keys.back().t_s)) {
      error = path + ":" + std::to_string(lineno) + ": t_s must start at 0 and strictly increase";
      return false;
    }
    keys.push_back({v[0], {v[1], v[2], v[3]}, {v[4], v[5], v[6]}});
  }
  if (keys.size() < 2) {
    error = path + ": expected at least two keyframes";
    return false;
  }
  out.keys_ = std::move(keys);
  return true;
}

ProfileKey ImuProfile::at(std::int64_t t_ns) const {
  const double period = keys_.back().t_s;
  const auto period_ns = static_cast<std::int64_t>(std::llround(period * 1e9));
  const double t = static_cast<double>(t_ns % period_ns) * 1e-9;
  std::size_t i = 1;
  while (i + 1 < keys_.size() && keys_[i].t_s <= t) {
    ++i;
  }
  const ProfileKey& a = keys_[i - 1];
  const ProfileKey& b = keys_[i];
  const double u = std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
  return {t, a.omega_flu_rad_s + u * (b.omega_flu_rad_s - a.omega_flu_rad_s),
          a.f_flu_m_s2 + u * (b.f_flu_m_s2 - a.f_flu_m_s2)};
}

}  // namespace saflip::tool::can
