#pragma once
// Thin file loader for the capture readers: the whole file into memory (captures for tests and
// host tools are a few MB). Host/start-up use only: allocates.

#include <cstdint>
#include <string>
#include <vector>

namespace saflip::drivers::pcap {

/// Reads `path` into `out`. Returns false with a message naming the file and the reason.
bool load_file(const std::string& path, std::vector<std::uint8_t>& out, std::string& error);

}  // namespace saflip::drivers::pcap
