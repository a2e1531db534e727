// Writes fuzz_mavlink's seed corpus into the build tree at test time (a ctest fixture), from the
// golden frames in ../shared/data/mavlink/golden.json (never copied into the repository): each
// frame as a datagram, all of them in one datagram, all as a serial stream, the same frames
// signed with the fuzzer's key, and a MAVLink 1 frame. Usage: fuzz_mavlink_seed GOLDEN.json DIR
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuzz_mavlink_key.hpp"
#include "saflip/mavlink/fields.hpp"

namespace mv = saflip::drivers::mavlink;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes from_hex(const std::string& hex) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

void append_datagram(Bytes& out, const Bytes& d) {
  out.push_back(static_cast<std::uint8_t>(d.size()));
  out.push_back(static_cast<std::uint8_t>(d.size() >> 8U));
  out.insert(out.end(), d.begin(), d.end());
}

bool write(const std::string& path, const Bytes& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  return static_cast<bool>(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_mavlink_seed GOLDEN.json DIR\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "fuzz_mavlink_seed: cannot open %s\n", argv[1]);
    return 2;
  }
  const nlohmann::json golden = nlohmann::json::parse(in);
  const std::string dir = argv[2];
  Bytes all;
  Bytes all_signed;
  mv::FrameWriter signer(1, 1);
  signer.set_signing(saflip::fuzz::kMavlinkFuzzKey, 1);
  std::uint64_t ts = 1;
  int k = 0;
  for (const auto& c : golden["cases"]) {
    const Bytes frame = from_hex(c["frame_hex"].get<std::string>());
    Bytes one = {0};
    append_datagram(one, frame);
    if (!write(dir + "/" + c["name"].get<std::string>(), one)) {
      std::fprintf(stderr, "fuzz_mavlink_seed: cannot write into %s\n", dir.c_str());
      return 1;
    }
    all.insert(all.end(), frame.begin(), frame.end());
    // The same message, signed: parse it and write it again through a signing writer.
    mv::Parser p;
    mv::Frame f;
    std::span<const std::uint8_t> s(frame);
    if (p.parse(s, f) == mv::ParseEvent::kFrame) {
      mv::FrameBuffer buf{};
      std::size_t n = 0;
      mv::visit_frame(f, [&](const auto& m) { n = signer.write(m, buf, ts++); });
      all_signed.insert(all_signed.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    }
    ++k;
  }
  Bytes d = {0};
  append_datagram(d, all);
  Bytes serial = {2, 7};
  serial.insert(serial.end(), all.begin(), all.end());
  Bytes keyed = {1};
  append_datagram(keyed, all_signed);
  // MAVLink 1 HEARTBEAT then the first golden frame.
  Bytes v1 = {0xFE, 9, 0, 1, 1, 0, 0, 0, 6, 0, 2, 12, 157, 4, 3, 0x12, 0x34};
  const Bytes first = from_hex(golden["cases"][0]["frame_hex"].get<std::string>());
  v1.insert(v1.end(), first.begin(), first.end());
  Bytes mixed = {0};
  append_datagram(mixed, v1);
  const bool ok = write(dir + "/all_in_one_datagram", d) && write(dir + "/serial_stream", serial) &&
                  write(dir + "/signed", keyed) && write(dir + "/mavlink1_then_v2", mixed);
  std::printf("fuzz_mavlink_seed: %d golden frames, 4 combined inputs in %s\n", k, dir.c_str());
  return ok ? 0 : 1;
}
