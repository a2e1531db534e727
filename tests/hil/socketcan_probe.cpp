// hil_socketcan_probe: saflip's SocketCAN driver on a real vcan (run by HIL scenario 3, as root in
// the guest). Each check prints one line; exit 0 only when all pass.
//   classic and FD frames with kernel receive timestamps; filters; the kernel drop counter
//   (SO_RXQ_OVFL); error frames as health (bus-off, controller problem, restarted); ENOBUFS with a
//   bounded retry and a counter (tc plug qdisc holds the queue); reopening after the interface
//   goes down and up, and after it is deleted and created again; send and batched receive make
//   no heap allocation (allocation guard).
#include <linux/can.h>
#include <linux/can/error.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "saflip/socketcan/socketcan.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace sc = saflip::drivers::can;
using saflip::hal::CanBusState;
using saflip::hal::CanFrame;

namespace {

std::string g_iface;
int g_failures = 0;

void check(const char* what, bool ok, const std::string& detail = "") {
  std::printf("%s %s %s\n", ok ? "ok  " : "FAIL", what, detail.c_str());
  g_failures += ok ? 0 : 1;
}

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_ms(int ms) {
  timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1'000'000};
  nanosleep(&ts, nullptr);
}

bool sh(const std::string& cmd) {
  return std::system(cmd.c_str()) == 0;
}

// Receives until `n` frames arrived or `ms` passed.
int receive_n(sc::SocketCan& bus, std::span<CanFrame> out, int n, int ms = 1000) {
  int got = 0;
  const std::int64_t end = now_ns() + static_cast<std::int64_t>(ms) * 1'000'000;
  while (got < n && now_ns() < end) {
    pollfd p{bus.fd(), POLLIN, 0};
    (void)::poll(&p, 1, 10);
    const int r = bus.receive(out.subspan(static_cast<std::size_t>(got)));
    got += r > 0 ? r : 0;
  }
  return got;
}

CanFrame frame(std::uint32_t id, bool ext, std::uint8_t len, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  f.fd = fd;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) {
    f.data[i] = static_cast<std::uint8_t>(i * 3 + 1);
  }
  return f;
}

bool open_ok(sc::SocketCan& bus) {
  return bus.open(g_iface) == sc::OpenResult::kOk;
}

void classic_fd_timestamps() {
  sc::SocketCan tx;
  sc::SocketCan rx;
  if (!open_ok(tx) || !open_ok(rx)) {
    check("open", false);
    return;
  }
  check("fd_enabled_on_vcan_mtu72", tx.fd_enabled() && rx.fd_enabled());
  const std::int64_t before = now_ns();
  check("send_classic", tx.send(frame(0x1001552A, true, 8)) == 1);
  check("send_fd64", tx.send(frame(0x123, false, 64, true)) == 1);
  std::array<CanFrame, 4> got{};
  const int n = receive_n(rx, got, 2);
  const std::int64_t after = now_ns();
  check("received_two", n == 2, std::to_string(n));
  if (n == 2) {
    check("classic_intact", got[0].id == 0x1001552A && got[0].extended && !got[0].fd && got[0].len == 8 &&
                                got[0].data == frame(0x1001552A, true, 8).data);
    check("fd_intact", got[1].fd && got[1].len == 64 && got[1].data == frame(0x123, false, 64, true).data);
    check("timestamps_monotonic_in_window",
          got[0].t_ns >= before - 1'000'000 && got[0].t_ns <= after && got[1].t_ns >= got[0].t_ns,
          std::to_string(got[0].t_ns - before) + " ns after send");
  }
  CanFrame bad = frame(0x123, false, 13, true);
  check("invalid_fd_length_refused", tx.send(bad) < 0 && tx.health().tx_errors == 1);
}

void no_allocation() {
  sc::SocketCan tx;
  sc::SocketCan rx;
  if (!open_ok(tx) || !open_ok(rx)) {
    check("open", false);
    return;
  }
  std::array<CanFrame, 40> got{};
  const CanFrame f = frame(0x0803EB0A, true, 8);
  const auto run = [&] {
    int n = 0;
    for (int i = 0; i < 32; ++i) {
      n += tx.send(f);
    }
    for (int tries = 0; tries < 100 && n > 0; ++tries) {
      const int r = rx.receive(got);
      n -= r > 0 ? r : 0;
    }
    return n == 0;
  };
  (void)run();  // warm up
  saflip::test::AllocGuard guard;
  const bool ok = run();
  const saflip::test::AllocStats st = guard.stop();
  check("send_receive_no_allocation", ok && st.allocations == 0 && st.deallocations == 0,
        std::to_string(st.allocations) + " allocations");
}

void filters() {
  sc::SocketCanConfig cfg;
  cfg.filters[0] = {0x0803EB0A, 0x1FFFFFFF, true};
  cfg.n_filters = 1;
  sc::SocketCan rx(cfg);
  sc::SocketCan tx;
  if (!open_ok(tx) || !open_ok(rx)) {
    check("open", false);
    return;
  }
  (void)tx.send(frame(0x0803EB0B, true, 8));
  (void)tx.send(frame(0x0803EB0A, true, 8));
  (void)tx.send(frame(0x0A, false, 8));  // same low bits, standard id
  std::array<CanFrame, 4> got{};
  const int n = receive_n(rx, got, 3, 300);
  check("filter_passes_only_exact_eff_id", n == 1 && got[0].id == 0x0803EB0A && got[0].extended, std::to_string(n));
}

void kernel_drops() {
  sc::SocketCanConfig cfg;
  cfg.rcvbuf_bytes = 4096;  // tiny: the kernel must drop while we do not read
  sc::SocketCan rx(cfg);
  sc::SocketCan tx;
  if (!open_ok(tx) || !open_ok(rx)) {
    check("open", false);
    return;
  }
  constexpr int kSent = 2000;
  int sent = 0;
  for (int i = 0; i < kSent; ++i) {
    sent += tx.send(frame(0x100, false, 8)) == 1 ? 1 : 0;
  }
  std::array<CanFrame, 64> got{};
  int n = 0;
  for (int r = 1; r > 0;) {
    r = rx.receive(got);
    n += r > 0 ? r : 0;
  }
  // The kernel reports its running drop count with the next frame it queues: send one more.
  sent += tx.send(frame(0x101, false, 8)) == 1 ? 1 : 0;
  n += receive_n(rx, got, 1, 200);
  const auto dropped = rx.health().rx_kernel_dropped;
  check("kernel_drops_counted",
        dropped > 0 && static_cast<std::uint64_t>(n) + dropped == static_cast<std::uint64_t>(sent),
        "sent " + std::to_string(sent) + " received " + std::to_string(n) + " dropped " + std::to_string(dropped));
}

void error_frames() {
  sc::SocketCan rx;
  if (!open_ok(rx)) {
    check("open", false);
    return;
  }
  // vcan has no controller: inject error frames the way can-utils' canerrsim does.
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(g_iface.c_str()));
  if (s < 0 || ::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    check("raw_socket", false);
    return;
  }
  const auto inject = [s](canid_t cls, std::uint8_t d1) {
    can_frame e{};
    e.can_id = CAN_ERR_FLAG | cls;
    e.len = CAN_ERR_DLC;
    e.data[1] = d1;
    return ::write(s, &e, sizeof(e)) == static_cast<ssize_t>(sizeof(e));
  };
  std::array<CanFrame, 4> got{};
  check("inject", inject(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  (void)receive_n(rx, got, 1, 200);
  check("controller_warning", rx.health().state == CanBusState::kWarning && rx.health().controller_problems == 1);
  (void)inject(CAN_ERR_BUSOFF, 0);
  (void)receive_n(rx, got, 1, 200);
  check("bus_off", rx.health().state == CanBusState::kBusOff && rx.health().bus_off_events == 1);
  (void)inject(CAN_ERR_RESTARTED, 0);
  (void)receive_n(rx, got, 1, 200);
  check("restarted", rx.health().state == CanBusState::kActive && rx.health().restarted_events == 1 &&
                         rx.health().error_frames == 3 && rx.health().rx_frames == 0);
  ::close(s);
}

void enobufs() {
  sc::SocketCanConfig cfg;
  cfg.send_retries = 2;
  cfg.send_retry_wait_ns = 2'000'000;
  sc::SocketCan tx(cfg);
  if (!open_ok(tx) || !sh("tc qdisc add dev " + g_iface + " root plug limit 400")) {
    check("plug_qdisc", false);
    return;
  }
  int sent = 0;
  int refused = 0;
  const std::int64_t t0 = now_ns();
  for (int i = 0; i < 50; ++i) {
    const int r = tx.send(frame(0x200, false, 8));
    sent += r == 1 ? 1 : 0;
    refused += r == 0 ? 1 : 0;
  }
  const double ms = static_cast<double>(now_ns() - t0) / 1e6;
  const auto h = tx.health();
  check("enobufs_refused_and_counted",
        refused > 0 && h.tx_would_block == static_cast<std::uint64_t>(refused) &&
            h.tx_enobufs_retries == 2U * static_cast<std::uint64_t>(refused),
        "sent " + std::to_string(sent) + " refused " + std::to_string(refused) + " in " + std::to_string(ms) + " ms");
  check("enobufs_bounded_wait", ms < 50.0 * 3 * 2 + 100);  // never more than retries x wait per frame
  (void)sh("tc qdisc del dev " + g_iface + " root");
  check("send_after_queue_drains", tx.send(frame(0x201, false, 8)) == 1);
}

void reopen() {
  sc::SocketCanConfig cfg;
  cfg.reopen_interval_ns = 20'000'000;
  sc::SocketCan rx(cfg);
  sc::SocketCan tx(cfg);
  if (!open_ok(tx) || !open_ok(rx)) {
    check("open", false);
    return;
  }
  std::array<CanFrame, 8> got{};
  const auto flows = [&](const char* what) {
    bool ok = false;
    for (int i = 0; i < 50 && !ok; ++i) {  // up to ~1 s for the driver to notice and recover
      (void)tx.send(frame(0x300, false, 2));
      ok = receive_n(rx, got, 1, 20) == 1;
    }
    check(what, ok,
          "reopens rx=" + std::to_string(rx.health().reopen_count) + " tx=" + std::to_string(tx.health().reopen_count));
  };
  flows("flows_before");
  (void)sh("ip link set " + g_iface + " down");
  sleep_ms(50);
  const int r = rx.receive(got);
  check("down_reported", r < 0 && rx.health().state == CanBusState::kDown, std::to_string(r));
  (void)sh("ip link set " + g_iface + " up");
  flows("flows_after_down_up");
  (void)sh("ip link del " + g_iface + " && ip link add dev " + g_iface + " type vcan && ip link set " + g_iface +
           " up");
  flows("flows_after_delete_and_recreate");
  check("reopened_once", rx.health().reopen_count == 1 && tx.health().reopen_count == 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hil_socketcan_probe IFACE\n");
    return 2;
  }
  g_iface = argv[1];
  classic_fd_timestamps();
  filters();
  no_allocation();
  kernel_drops();
  error_frames();
  enobufs();
  reopen();  // last: it deletes and recreates the interface
  std::printf("%d failures\n", g_failures);
  return g_failures == 0 ? 0 : 1;
}
