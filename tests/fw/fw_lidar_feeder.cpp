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

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "wall_vlp16.hpp"

namespace {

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

  saflip::test::WallVlp16 wall(wall_x_m);
  double x = 0.0;
  double yaw = 0.0;
  auto next = std::chrono::steady_clock::now();
  while (!g_stop.load()) {
    std::array<char, 256> buf{};
    const ssize_t n = recv(rx, buf.data(), buf.size() - 1, 0);
    double y = 0.0;
    double z = 0.0;
    if (n > 0) {
      std::sscanf(buf.data(), "%lf %lf %lf %lf", &x, &y, &z, &yaw);  // a vertical wall: y, z do not matter
    }
    const std::span<const std::uint8_t> packet = wall.next(x, yaw);
    sendto(tx, packet.data(), packet.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    next += std::chrono::microseconds(static_cast<std::int64_t>(wall.packet_period_us()));
    std::this_thread::sleep_until(next);
  }
  close(tx);
  close(rx);
  return 0;
}
