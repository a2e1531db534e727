// A VLP-16 on loopback for saflip-fw's end-to-end test: byte-exact data packets (the simulator's
// encoder, drivers/velodyne) of a flat vertical wall x = wall_x_m in map, seen from the pose the
// fake autopilot last reported. The fake autopilot (node-mavlink) sends "x y z yaw_rad" (map, ENU)
// in a datagram to --pose-port whenever its vehicle moves; this program streams 754 packets/s to
// 127.0.0.1:--port, as the sensor does at 600 rpm, until SIGTERM.
//
//   fw_lidar_feeder --port P --pose-port Q [--wall-x 25]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <thread>

#include "saflip/velodyne/velodyne_encoder.hpp"

namespace {

namespace vel = saflip::drivers::velodyne;

std::atomic<bool> g_stop{false};

void on_signal(int /*sig*/) {
  g_stop.store(true);
}

int udp_socket(std::uint16_t bind_port) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    return -1;
  }
  if (bind_port != 0) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(bind_port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
      close(fd);
      return -1;
    }
  }
  return fd;
}

}  // namespace

int main(int argc, char** argv) {
  int port = 0;
  int pose_port = 0;
  double wall_x_m = 25.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--port") {
      port = std::atoi(argv[i + 1]);
    } else if (flag == "--pose-port") {
      pose_port = std::atoi(argv[i + 1]);
    } else if (flag == "--wall-x") {
      wall_x_m = std::atof(argv[i + 1]);
    }
  }
  if (port <= 0 || port > 65535 || pose_port <= 0 || pose_port > 65535) {
    std::fprintf(stderr, "usage: fw_lidar_feeder --port P --pose-port Q [--wall-x 25]\n");
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const int tx = udp_socket(0);
  const int rx = udp_socket(static_cast<std::uint16_t>(pose_port));
  if (tx < 0 || rx < 0) {
    std::perror("fw_lidar_feeder: socket");
    return 1;
  }
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);

  // Rings by elevation, lowest first (the decoded scan's order).
  const vel::ModelInfo& info = vel::model_info(vel::Model::kVlp16);
  std::array<float, vel::kLasers> ring_deg = info.vertical_deg;
  std::sort(ring_deg.begin(), ring_deg.end());

  const vel::EncoderConfig enc{};
  const std::uint32_t columns = vel::columns_per_packet(enc.mode);
  const double step_cdeg = vel::azimuth_step_per_packet_cdeg(enc);
  const double period_us = vel::packet_period_us(enc.mode);
  std::array<float, 24 * vel::kLasers> ranges{};
  std::array<std::uint8_t, 24 * vel::kLasers> intensity{};
  std::array<std::uint8_t, vel::kPacketBytes> packet{};
  double x = 0.0;
  double y = 0.0;
  double z = 10.0;
  double yaw = 0.0;
  double azimuth_cdeg = 0.0;
  double t_us = 0.0;
  auto next = std::chrono::steady_clock::now();
  while (!g_stop.load()) {
    std::array<char, 256> buf{};
    const ssize_t n = recv(rx, buf.data(), buf.size() - 1, 0);
    if (n > 0) {
      std::sscanf(buf.data(), "%lf %lf %lf %lf", &x, &y, &z, &yaw);
    }
    for (std::uint32_t c = 0; c < columns; ++c) {
      const double az = (azimuth_cdeg + step_cdeg * c / columns) * 0.01 * std::numbers::pi / 180.0;
      for (std::size_t r = 0; r < vel::kLasers; ++r) {
        const double w = ring_deg[r] * std::numbers::pi / 180.0;
        // REP-103: x toward azimuth 0, azimuth clockwise seen from above.
        const double dx = std::cos(w) * std::cos(az);
        const double dy = -std::cos(w) * std::sin(az);
        const double mx = std::cos(yaw) * dx - std::sin(yaw) * dy;  // direction in map
        const std::size_t i = c * vel::kLasers + r;
        ranges[i] = 0.0F;
        intensity[i] = 0;
        if (mx > 1e-6) {
          const double range = (wall_x_m - x) / mx;
          if (range > 0.5 && range < 120.0) {
            ranges[i] = static_cast<float>(range);
            intensity[i] = 100;
          }
        }
      }
    }
    vel::encode_ranges(enc, static_cast<std::uint32_t>(std::fmod(t_us, 3.6e9)), azimuth_cdeg, ranges, intensity, {}, {},
                       packet);
    sendto(tx, packet.data(), packet.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    azimuth_cdeg = std::fmod(azimuth_cdeg + step_cdeg, 36000.0);
    t_us += period_us;
    next += std::chrono::microseconds(static_cast<std::int64_t>(period_us));
    std::this_thread::sleep_until(next);
  }
  close(tx);
  close(rx);
  return 0;
}
