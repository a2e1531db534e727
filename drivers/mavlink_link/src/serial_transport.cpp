#include "saflip/mavlink_link/serial_transport.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace saflip::drivers::mavlink_link {
namespace {

struct BaudRate {
  std::uint32_t baud;
  speed_t speed;
};
constexpr BaudRate kRates[] = {
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000},
};

bool speed_of(std::uint32_t baud, speed_t& out) {
  for (const BaudRate& r : kRates) {
    if (r.baud == baud) {
      out = r.speed;
      return true;
    }
  }
  return false;
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

}  // namespace

bool serial_baud_supported(std::uint32_t baud) {
  speed_t s{};
  return speed_of(baud, s);
}

SerialTransport::~SerialTransport() {
  close();
}

void SerialTransport::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

bool SerialTransport::open(const SerialTransportConfig& cfg, std::string& error) {
  close();
  counters_ = {};
  speed_t speed{};
  if (!speed_of(cfg.baud, speed)) {
    error = "mavlink serial: baud " + std::to_string(cfg.baud) +
            " is not a rate termios supports (9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, "
            "576000, 921600, 1000000, 1152000, 1500000, 2000000, 3000000, 4000000)";
    return false;
  }
  if (cfg.read_bytes == 0) {
    error = "mavlink serial: read_bytes must be positive";
    return false;
  }
  fd_ = ::open(cfg.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    error = "mavlink serial: device " + cfg.device + ": " + std::strerror(errno);
    return false;
  }
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) {
    error = "mavlink serial: device " + cfg.device + " is not a terminal: " + std::strerror(errno);
    close();
    return false;
  }
  cfmakeraw(&tio);  // 8 data bits, no parity, no echo, no line editing, no CR/LF translation
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB);
  if (cfg.flow_control) {
    tio.c_cflag |= CRTSCTS;
  } else {
    tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
  }
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0 || tcsetattr(fd_, TCSANOW, &tio) != 0) {
    error = "mavlink serial: device " + cfg.device + ": cannot set " + std::to_string(cfg.baud) +
            " baud raw mode: " + std::strerror(errno);
    close();
    return false;
  }
  tcflush(fd_, TCIOFLUSH);
  read_bytes_ = cfg.read_bytes;
  buffer_.assign(static_cast<std::size_t>(cfg.read_bytes) * kReadsPerReceive, 0);
  return true;
}

int SerialTransport::receive() {
  if (fd_ < 0) {
    return -1;
  }
  int got = 0;
  for (std::size_t i = 0; i < kReadsPerReceive; ++i) {
    std::uint8_t* dst = buffer_.data() + i * read_bytes_;
    const ssize_t n = ::read(fd_, dst, read_bytes_);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
        break;
      }
      ++counters_.rx_errors;
      return got > 0 ? got : -1;
    }
    if (n == 0) {
      break;
    }
    // Serial has no kernel receive timestamp: the read time stands for the arrival time.
    chunks_[i] = RxChunk{{dst, static_cast<std::size_t>(n)}, mono_ns(), false, 0, 0};
    ++got;
    ++counters_.chunks;
    counters_.rx_bytes += static_cast<std::uint64_t>(n);
    if (static_cast<std::uint32_t>(n) < read_bytes_) {
      break;  // drained
    }
  }
  return got;
}

bool SerialTransport::send(std::span<const std::uint8_t> frame) {
  if (fd_ < 0) {
    ++counters_.tx_no_peer;
    return false;
  }
  // A short write would leave half a frame on the line; the receiver's parser resynchronises.
  const ssize_t n = ::write(fd_, frame.data(), frame.size());
  if (n != static_cast<ssize_t>(frame.size())) {
    ++counters_.tx_failed;
    return false;
  }
  ++counters_.tx_frames;
  counters_.tx_bytes += frame.size();
  return true;
}

}  // namespace saflip::drivers::mavlink_link
