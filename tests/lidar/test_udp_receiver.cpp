// UDP receive over real loopback sockets (127.0.0.1 only, port 0 = kernel-assigned): batches,
// timestamps on CLOCK_MONOTONIC, the source filter, truncation, kernel overflow, configuration
// errors, and no allocation on receive.
#include <gtest/gtest.h>

#include <ctime>
#include <numeric>
#include <vector>

#include "saflip/net/udp_receiver.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace net = saflip::drivers::net;

namespace {

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

net::UdpConfig loopback() {
  net::UdpConfig c;
  c.bind_address = "127.0.0.1";
  c.port = 0;
  return c;
}

// Receives until `want` datagrams arrived; loopback delivery is synchronous, so a few polls
// suffice (bounded by count, not by time).
std::vector<std::vector<std::uint8_t>> drain(net::UdpReceiver& rx, std::size_t want,
                                             std::vector<std::int64_t>* t = nullptr) {
  std::vector<std::vector<std::uint8_t>> out;
  for (int polls = 0; polls < 1000 && out.size() < want; ++polls) {
    const int n = rx.receive();
    for (int i = 0; i < n; ++i) {
      const auto& d = rx.datagram(static_cast<std::size_t>(i));
      out.emplace_back(d.payload.begin(), d.payload.end());
      if (t != nullptr) {
        t->push_back(d.t_ns);
      }
    }
  }
  return out;
}

}  // namespace

TEST(UdpReceiver, GivenDatagramsOnLoopback_WhenReceived_ThenPayloadsArriveInOrderWithMonotonicTimestamps) {
  net::UdpReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(loopback(), err)) << err;
  ASSERT_NE(rx.local_port(), 0);
  net::UdpSender tx;
  ASSERT_TRUE(tx.open("127.0.0.1", rx.local_port(), err)) << err;
  const std::int64_t before = mono_ns();
  for (std::uint8_t k = 0; k < 40; ++k) {
    std::vector<std::uint8_t> p(1206, k);
    ASSERT_TRUE(tx.send(p));
  }
  std::vector<std::int64_t> t;
  const auto got = drain(rx, 40, &t);
  const std::int64_t after = mono_ns();
  ASSERT_EQ(got.size(), 40U);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].size(), 1206U);
    EXPECT_EQ(got[k][0], k);
    // Kernel time, converted from CLOCK_REALTIME, lies between the sends and the last receive.
    EXPECT_GE(t[k], before - 1'000'000);
    EXPECT_LE(t[k], after + 1'000'000);
  }
  EXPECT_EQ(rx.counters().datagrams, 40U);
  EXPECT_EQ(rx.counters().missing_timestamps, 0U);
  EXPECT_GE(rx.counters().calls, 2U);  // batch of 32: at least two calls for 40
}

TEST(UdpReceiver, GivenASourceFilter_WhenAnotherHostSends_ThenItsDatagramsAreCountedAndDropped) {
  net::UdpConfig cfg = loopback();
  cfg.bind_address = "0.0.0.0";
  cfg.source_address = "127.0.0.2";  // the whole 127/8 is loopback on Linux
  net::UdpReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(cfg, err)) << err;
  net::UdpSender good, bad;
  ASSERT_TRUE(good.open("127.0.0.1", rx.local_port(), err, "127.0.0.2")) << err;
  ASSERT_TRUE(bad.open("127.0.0.1", rx.local_port(), err, "127.0.0.1")) << err;
  const std::vector<std::uint8_t> p(10, 1);
  ASSERT_TRUE(bad.send(p));
  ASSERT_TRUE(good.send(p));
  ASSERT_TRUE(bad.send(p));
  const auto got = drain(rx, 1);
  drain(rx, 1);  // let the last datagram be seen and dropped
  EXPECT_EQ(got.size(), 1U);
  EXPECT_EQ(rx.counters().wrong_source, 2U);
  EXPECT_EQ(rx.counters().datagrams, 1U);
}

TEST(UdpReceiver, GivenADatagramLargerThanTheSlot_WhenReceived_ThenItIsCountedAsTruncated) {
  net::UdpConfig cfg = loopback();
  cfg.max_datagram_bytes = 1206;
  net::UdpReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(cfg, err)) << err;
  net::UdpSender tx;
  ASSERT_TRUE(tx.open("127.0.0.1", rx.local_port(), err));
  ASSERT_TRUE(tx.send(std::vector<std::uint8_t>(1207, 0)));
  ASSERT_TRUE(tx.send(std::vector<std::uint8_t>(1206, 0)));
  const auto got = drain(rx, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].size(), 1206U);
  EXPECT_EQ(rx.counters().truncated, 1U);
}

TEST(UdpReceiver, GivenATinyReceiveBufferAndABurst_WhenReceived_ThenKernelDropsAreCountedAndTheSysctlNamed) {
  net::UdpConfig cfg = loopback();
  cfg.receive_buffer_bytes = 1 << 30;  // beyond any rmem_max
  cfg.force_receive_buffer = false;
  net::UdpReceiver capped;
  std::string err;
  ASSERT_TRUE(capped.open(cfg, err)) << err;
  ASSERT_FALSE(capped.warnings().empty());
  EXPECT_NE(capped.warnings()[0].find("net.core.rmem_max"), std::string::npos) << capped.warnings()[0];

  cfg.receive_buffer_bytes = 4096;  // the kernel's minimum is a few KB: a 1206-byte burst overflows
  net::UdpReceiver rx;
  ASSERT_TRUE(rx.open(cfg, err)) << err;
  net::UdpSender tx;
  ASSERT_TRUE(tx.open("127.0.0.1", rx.local_port(), err));
  int sent = 0;
  for (int k = 0; k < 200; ++k) {
    sent += tx.send(std::vector<std::uint8_t>(1206, 1)) ? 1 : 0;
  }
  const auto got = drain(rx, 200);
  EXPECT_LT(got.size(), static_cast<std::size_t>(sent));
  // The kernel reports the socket's drop count with the next datagram it queues after them.
  ASSERT_TRUE(tx.send(std::vector<std::uint8_t>(10, 1)));
  ASSERT_EQ(drain(rx, 1).size(), 1U);
  EXPECT_EQ(rx.counters().kernel_dropped, static_cast<std::uint64_t>(sent) - got.size());
}

TEST(UdpReceiver, GivenBadSettings_WhenOpened_ThenTheErrorNamesTheSetting) {
  net::UdpReceiver rx;
  std::string err;
  net::UdpConfig cfg = loopback();
  cfg.bind_address = "localhost";
  EXPECT_FALSE(rx.open(cfg, err));
  EXPECT_NE(err.find("bind_address"), std::string::npos);
  cfg = loopback();
  cfg.multicast_group = "10.1.2.3";
  EXPECT_FALSE(rx.open(cfg, err));
  EXPECT_NE(err.find("multicast_group"), std::string::npos);
  cfg = loopback();
  cfg.source_address = "300.1.1.1";
  EXPECT_FALSE(rx.open(cfg, err));
  EXPECT_NE(err.find("source_address"), std::string::npos);
  // A port already bound without SO_REUSEADDR semantics for the same address still binds (reuse),
  // but binding a non-local address fails with the address in the message.
  cfg = loopback();
  cfg.bind_address = "192.0.2.1";
  EXPECT_FALSE(rx.open(cfg, err));
  EXPECT_NE(err.find("192.0.2.1"), std::string::npos) << err;
}

TEST(UdpReceiver, GivenAnOpenReceiver_WhenReceivingBatches_ThenNothingIsAllocated) {
  net::UdpReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(loopback(), err)) << err;
  net::UdpSender tx;
  ASSERT_TRUE(tx.open("127.0.0.1", rx.local_port(), err));
  const std::vector<std::uint8_t> p(1206, 2);
  for (int k = 0; k < 8; ++k) {
    tx.send(p);
  }
  drain(rx, 8);  // warm-up: first touch of the batch buffers
  for (int k = 0; k < 8; ++k) {
    tx.send(p);
  }
  int got = 0;
  saflip::test::AllocGuard guard;
  for (int polls = 0; polls < 100 && got < 8; ++polls) {
    got += rx.receive();
  }
  EXPECT_TRUE(saflip::test::no_alloc(guard.stop()));
  EXPECT_EQ(got, 8);
}

TEST(UdpReceiver, GivenAMulticastGroup_WhenJoinedOnLoopback_ThenDatagramsSentToTheGroupArrive) {
  net::UdpConfig cfg;
  cfg.bind_address = "0.0.0.0";
  cfg.multicast_group = "239.255.76.67";
  cfg.multicast_interface = "127.0.0.1";
  net::UdpReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(cfg, err)) << err;
  net::UdpSender tx;
  ASSERT_TRUE(tx.open(cfg.multicast_group, rx.local_port(), err, "127.0.0.1")) << err;
  ASSERT_TRUE(tx.send(std::vector<std::uint8_t>(48, 9)));
  const auto got = drain(rx, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].size(), 48U);
}
