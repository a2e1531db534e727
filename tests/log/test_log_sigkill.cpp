// A flight log cut by SIGKILL (issue 10, section 4): a writer process (mcap_kill_writer) is
// killed mid-log, and @mcap/core's stream reader must find every message of every chunk the
// writer had completed, in order, CRCs valid, and nothing of the chunk that was still open.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "node_reader.hpp"

namespace saflip::rt::log {
namespace {

test::RunResult read_stream(const std::string& mcap) {
  return test::run_node_reader(SAFLIP_MCAP_STREAM_SCRIPT, mcap);
}

// The writer's "chunk N" lines, read from its stdout until `stop_after` arrived (or EOF).
std::vector<std::uint64_t> read_reports(FILE* from_writer, std::size_t stop_after) {
  std::vector<std::uint64_t> boundaries;
  std::array<char, 128> line{};
  while (boundaries.size() < stop_after && std::fgets(line.data(), line.size(), from_writer) != nullptr) {
    unsigned long long n = 0;
    if (std::sscanf(line.data(), "chunk %llu", &n) == 1) {
      boundaries.push_back(n);
    }
  }
  return boundaries;
}

// The stream reader's messages must be 0, 1, ..., n-1.
void expect_sequence(const nlohmann::json& messages, std::uint64_t n) {
  ASSERT_EQ(messages.size(), n);
  for (std::uint64_t i = 0; i < n; ++i) {
    ASSERT_EQ(messages[i].get<std::uint64_t>(), i);
  }
}

TEST(McapSigkill, GivenAWriterKilledMidLogThenEveryMessageOfEveryCompleteChunkReadsBack) {
  const std::string path = (std::filesystem::temp_directory_path() / "saflip_test_sigkill.mcap").string();
  std::filesystem::remove(path);
  std::array<int, 2> out{};
  ASSERT_EQ(::pipe(out.data()), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[0]);
    ::close(out[1]);
    ::execl(SAFLIP_MCAP_KILL_WRITER, SAFLIP_MCAP_KILL_WRITER, path.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  FILE* from_writer = ::fdopen(out[0], "r");
  ASSERT_NE(from_writer, nullptr);
  std::vector<std::uint64_t> reported = read_reports(from_writer, 4);
  // Mid-chunk: the writer is a few messages into its fifth chunk (one message per ms).
  const timespec five_ms{0, 5'000'000};
  ::nanosleep(&five_ms, nullptr);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the writer ended by itself: " << status;
  for (const std::uint64_t n : read_reports(from_writer, 1000)) {  // reported before it died
    reported.push_back(n);
  }
  std::fclose(from_writer);
  ASSERT_GE(reported.size(), 4U);
  const std::uint64_t per_chunk = reported[1] - reported[0];  // 11: 50 ms of log time, 5 ms apart
  ASSERT_GT(per_chunk, 0U);

  const test::RunResult r = read_stream(path);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["done"].get<bool>());  // no footer: the file was cut, not closed
  // Every reported chunk is there; at most one more, which closed as the kill came.
  const std::uint64_t found = j["messages"].size();
  EXPECT_TRUE(found == reported.back() || found == reported.back() + per_chunk)
      << found << " messages, last report " << reported.back();
  expect_sequence(j["messages"], found);

  // Cut inside the last complete chunk's record (as a kill during its write would): that chunk
  // is lost, the ones before it read back whole. A chunk is ~3 kB, its message index ~0.2 kB.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 1500);
  const test::RunResult cut = read_stream(path);
  ASSERT_EQ(cut.status, 0) << cut.out;
  const auto jc = nlohmann::json::parse(cut.out);
  EXPECT_FALSE(jc["done"].get<bool>());
  expect_sequence(jc["messages"], found - per_chunk);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace saflip::rt::log
