// `saflip lidar decode|stats` end to end on the real captures: the CSV contract, the JSON figures,
// and exit code 2 with a message naming the problem for every kind of bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr together
};

Result saflip(const std::string& args) {
  const std::string cmd = std::string(SAFLIP_CLI) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) {
    r.out.append(buf.data(), n);
  }
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string data(const std::string& rel) {
  return std::string(SAFLIP_SHARED_DATA) + "/lidar/" + rel;
}
std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "saflip_lidar_cli_" + name;
}

nlohmann::json stats(const std::string& args) {
  const Result r = saflip("lidar stats " + args);
  EXPECT_EQ(r.code, 0) << r.out;
  return nlohmann::json::parse(r.out, nullptr, false);
}

}  // namespace

TEST(LidarCli, GivenVeloviewCapture_WhenStats_ThenJsonReportsPacketsScansRpmAndMode) {
  const auto j = stats("--model vlp16 --input " + data("velodyne/veloview-vlp-16-test-90deg-1-50-frames.pcap"));
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["packets"]["lidar"], 1902);
  EXPECT_EQ(j["packets"]["decoded"], 1902);
  EXPECT_EQ(j["packets"]["position"], 367);
  EXPECT_EQ(j["scans"]["complete"], 50);
  EXPECT_EQ(j["scans"]["partial"], 2);
  EXPECT_EQ(j["points_per_scan"].size(), 52U);
  EXPECT_NEAR(j["rpm"].get<double>(), 1200.0, 6.0);
  EXPECT_EQ(j["return_mode"], "strongest");
  EXPECT_EQ(j["product_id"], "0x21");
  EXPECT_EQ(j["drops"]["wrong_size"], 0);
}

TEST(LidarCli, GivenOusterCaptures_WhenStats_ThenOneCompleteScanAt600RpmWithTheProfileFound) {
  const auto j32 = stats("--model ouster --metadata " + data("ouster/OS-1-32-G_v2.1.1_1024x10.json") + " --input " +
                         data("ouster/OS-1-32-G_v2.1.1_1024x10.pcap"));
  EXPECT_EQ(j32["scans"]["complete"], 1);
  EXPECT_EQ(j32["profile"], "LEGACY");
  EXPECT_EQ(j32["points_per_scan"][0], 32 * 1024 - 5458);
  EXPECT_NEAR(j32["rpm"].get<double>(), 600.0, 1.0);
  const auto j128 = stats("--model ouster --metadata " + data("ouster/OS-2-128-U1_v2.3.0_1024x10.json") + " --input " +
                          data("ouster/OS-2-128-U1_v2.3.0_1024x10.pcap"));
  EXPECT_EQ(j128["profile"], "RNG19_RFL8_SIG16_NIR16");
  EXPECT_EQ(j128["packets"]["imu"], 10);
  EXPECT_EQ(j128["scans"]["complete"], 1);
}

TEST(LidarCli, GivenOneScan_WhenDecodedToCsv_ThenTheHeaderIsExactAndThereIsOneRowPerValidPoint) {
  const std::string in = data("velodyne/einride-vlp16-recording.bin");
  const auto j = stats("--model vlp16 --input " + in);
  const std::string out = tmp("scan2.csv");
  const Result r = saflip("lidar decode --model vlp16 --input " + in + " --scan 2 --output " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(out);
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  EXPECT_EQ(line, "scan,ring,column,x,y,z,range_m,intensity,t_offset_ns");
  std::size_t rows = 0;
  while (std::getline(f, line)) {
    ++rows;
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      v.push_back(std::stod(cell));
    }
    ASSERT_EQ(v.size(), 9U) << line;
    EXPECT_EQ(v[0], 2.0);
    EXPECT_LT(v[1], 16.0);
    EXPECT_NEAR(std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]), v[6], 2e-4);
    EXPECT_GT(v[6], 0.0);
    EXPECT_LT(v[8], 101e6);  // within one revolution at 600 rpm
  }
  EXPECT_EQ(rows, j["points_per_scan"][2].get<std::size_t>());
}

TEST(LidarCli, GivenAllScans_WhenDecodedToPly_ThenTheVertexCountIsTheSumOfValidPoints) {
  const std::string in = data("velodyne/rust-lidar-utils-velodyne_vlp16.pcap");
  const auto j = stats("--model vlp16 --input " + in);
  std::size_t total = 0;
  for (const auto& n : j["points_per_scan"]) {
    total += n.get<std::size_t>();
  }
  const std::string out = tmp("all.ply");
  ASSERT_EQ(saflip("lidar decode --model vlp16 --input " + in + " --output " + out).code, 0);
  std::ifstream f(out);
  std::string line;
  std::size_t declared = 0, lines = 0;
  bool body = false;
  while (std::getline(f, line)) {
    if (body) {
      ++lines;
    } else if (line.rfind("element vertex ", 0) == 0) {
      declared = std::stoul(line.substr(15));
    } else if (line == "end_header") {
      body = true;
    }
  }
  EXPECT_EQ(declared, total);
  EXPECT_EQ(lines, total);
}

TEST(LidarCli, GivenBadInputs_WhenRun_ThenExitCode2AndTheMessageNamesTheProblem) {
  struct Case {
    std::string args, expect;
  };
  // A pcap cut in the middle of a record.
  {
    std::ifstream src(data("velodyne/rust-lidar-utils-velodyne_vlp16.pcap"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(src)), {});
    std::ofstream(tmp("cut.pcap"), std::ios::binary) << bytes.substr(0, 50000);
  }
  const std::vector<Case> cases = {
      {"lidar stats --model vlp16 --input " + tmp("missing.pcap"), "cannot open"},
      {"lidar stats --model vlp16 --input " + data("ouster/VLI-16-one-packet.pcap"), "wrong_size"},
      {"lidar stats --model vlp16-hires --input " + data("velodyne/veloview-vlp-16-test-90deg-1-50-frames.pcap"),
       "wrong_model"},
      {"lidar stats --model ouster --metadata " + data("ouster/OS-1-32-G_v2.1.1_1024x10.json") + " --input " +
           data("ouster/OS-1-64_1024x10_fw20.pcap"),
       "metadata does not match"},
      {"lidar stats --model ouster --input " + data("ouster/OS-1-32-G_v2.1.1_1024x10.pcap"), "--metadata"},
      {"lidar stats --model ouster --metadata " + data("SOURCES.md") + " --input " +
           data("ouster/OS-1-32-G_v2.1.1_1024x10.pcap"),
       "not valid JSON"},
      {"lidar stats --model vlp16 --input " + tmp("cut.pcap"), "truncated pcap record at byte offset"},
      {"lidar stats --model vlp16 --input " + data("velodyne/veloview-VLP-16.xml"), "--format"},
      {"lidar stats --model vlp16 --format raw --input " + data("velodyne/veloview-VLP-16.xml"), "1206-byte"},
      {"lidar stats --model hdl64 --input " + data("velodyne/einride-vlp16-packet.bin"), "--model"},
      {"lidar decode --model vlp16 --input " + data("velodyne/einride-vlp16-packet.bin") + " --scan 5 --output " +
           tmp("x.csv"),
       "--scan 5"},
      {"lidar decode --model vlp16 --input " + data("velodyne/einride-vlp16-packet.bin") + " --output " + tmp("x.las"),
       "--output"},
      {"lidar stats --model vlp16 --input " + data("ouster/OS-1-32-G_v2.1.1_1024x10.pcap"),
       "no packets on UDP port 2368"},
  };
  for (const Case& c : cases) {
    const Result r = saflip(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
  }
}
