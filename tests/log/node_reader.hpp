#pragma once
// Runs one of the @mcap/core reader scripts (tests/log/mcap_reader/*.cjs) on Node.js over an MCAP
// file and returns its exit status and stdout (JSON). The build passes the node executable and the
// node_modules the fixture log.InstallOfficialMcapReader installs.
#include <array>
#include <cstdio>
#include <string>

namespace saflip::rt::log::test {

struct RunResult {
  int status = -1;
  std::string out;
};

inline RunResult run_node_reader(const std::string& script, const std::string& mcap) {
  const std::string cmd = std::string("NODE_PATH='") + SAFLIP_MCAP_NODE_MODULES + "' '" + SAFLIP_NODE_EXECUTABLE +
                          "' '" + script + "' '" + mcap + "'";
  RunResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) {
    r.out.append(buf.data(), n);
  }
  r.status = ::pclose(p);
  return r;
}

}  // namespace saflip::rt::log::test
