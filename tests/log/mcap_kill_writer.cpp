// A flight-log writer for the SIGKILL test (test_log_sigkill.cpp): writes one message every
// millisecond until it is killed, 5 ms of log time apart, with chunks of at most 50 ms of log
// time. After each chunk closes it prints "chunk <messages in complete chunks>" on stdout and
// flushes, so the test knows what the file must hold when it kills this process.
// Usage: mcap_kill_writer FILE.mcap
#include <time.h>

#include <cstdio>
#include <string>

#include "saflip/rt/log/mcap_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mcap_kill_writer FILE.mcap\n");
    return 2;
  }
  saflip::rt::log::McapWriter writer;
  saflip::rt::log::McapWriter::Options options;
  options.chunk_duration_ns = 50'000'000;
  std::string error;
  if (!writer.open(argv[1], options, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const std::uint16_t channel =
      writer.add_channel(writer.add_schema("saflip.test.Seq", "jsonschema", R"({"type":"object"})"), "/seq", "json");
  const std::string pad(200, 'x');  // a few kB per chunk, so a chunk takes more than one write
  const timespec one_ms{0, 1'000'000};
  for (std::uint64_t seq = 0;; ++seq) {
    const std::string message = R"({"seq":)" + std::to_string(seq) + R"(,"pad":")" + pad + "\"}";
    const std::size_t chunks_before = writer.chunk_count();
    if (!writer.write(channel, seq * 5'000'000, seq * 5'000'000, message)) {
      std::fprintf(stderr, "%s: write failed\n", argv[1]);
      return 1;
    }
    if (writer.chunk_count() != chunks_before) {
      std::printf("chunk %llu\n", static_cast<unsigned long long>(writer.message_count()));
      std::fflush(stdout);
    }
    nanosleep(&one_ms, nullptr);
  }
}
