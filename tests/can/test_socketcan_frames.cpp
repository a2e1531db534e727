// SocketCAN's pure parts: kernel frame conversion and error frames as health. The socket itself
// needs a CAN-capable kernel and is covered by tests/hil.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include "saflip/socketcan/frame_codec.hpp"
#include "saflip/socketcan/socketcan.hpp"

namespace sc = saflip::drivers::can;
using saflip::hal::CanBusHealth;
using saflip::hal::CanBusState;
using saflip::hal::CanFrame;

TEST(SocketCanFrames, GivenExtendedClassicFrame_WhenRoundTripped_ThenIdentical) {
  CanFrame f;
  f.id = 0x1001552A;
  f.extended = true;
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) {
    f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  }
  canfd_frame k{};
  ASSERT_EQ(sc::to_kernel(f, false, k), CAN_MTU);
  EXPECT_EQ(k.can_id, 0x1001552AU | CAN_EFF_FLAG);
  CanFrame back;
  ASSERT_TRUE(sc::from_kernel(k, CAN_MTU, back));
  EXPECT_EQ(back.id, f.id);
  EXPECT_TRUE(back.extended);
  EXPECT_FALSE(back.fd);
  EXPECT_EQ(back.len, 8);
  EXPECT_EQ(back.data, f.data);
}

TEST(SocketCanFrames, GivenFdFrame_WhenConverted_ThenNeedsFdAndValidLength) {
  CanFrame f;
  f.id = 0x123;
  f.fd = true;
  f.brs = true;
  f.len = 48;
  canfd_frame k{};
  EXPECT_EQ(sc::to_kernel(f, false, k), 0U);  // bus without FD
  ASSERT_EQ(sc::to_kernel(f, true, k), CANFD_MTU);
  EXPECT_EQ(k.flags & CANFD_BRS, CANFD_BRS);
  CanFrame back;
  ASSERT_TRUE(sc::from_kernel(k, CANFD_MTU, back));
  EXPECT_TRUE(back.fd);
  EXPECT_TRUE(back.brs);
  EXPECT_EQ(back.len, 48);
  f.len = 13;  // not an FD length
  EXPECT_EQ(sc::to_kernel(f, true, k), 0U);
}

TEST(SocketCanFrames, GivenMalformedInput_WhenConverted_ThenRejected) {
  CanFrame f;
  f.id = 0x800;  // 12 bits in an 11-bit frame
  canfd_frame k{};
  EXPECT_EQ(sc::to_kernel(f, true, k), 0U);
  f.id = 1;
  f.len = 9;
  EXPECT_EQ(sc::to_kernel(f, true, k), 0U);
  k = canfd_frame{};
  k.len = 9;
  CanFrame out;
  EXPECT_FALSE(sc::from_kernel(k, CAN_MTU, out));  // classic with 9 bytes
  k.len = 8;
  EXPECT_FALSE(sc::from_kernel(k, 20, out));  // neither MTU
  k.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  EXPECT_FALSE(sc::from_kernel(k, CAN_MTU, out));  // error frames are not data
}

TEST(SocketCanErrors, GivenErrorFrames_WhenApplied_ThenStateAndCountersFollow) {
  CanBusHealth h;
  h.state = CanBusState::kActive;
  canfd_frame e{};
  e.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  e.data[1] = CAN_ERR_CRTL_TX_WARNING;
  sc::apply_error_frame(e, h);
  EXPECT_EQ(h.state, CanBusState::kWarning);
  e.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  sc::apply_error_frame(e, h);
  EXPECT_EQ(h.state, CanBusState::kPassive);
  e = canfd_frame{};
  e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  sc::apply_error_frame(e, h);
  EXPECT_EQ(h.state, CanBusState::kBusOff);
  e.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  sc::apply_error_frame(e, h);
  EXPECT_EQ(h.state, CanBusState::kActive);
  EXPECT_EQ(h.error_frames, 4U);
  EXPECT_EQ(h.controller_problems, 2U);
  EXPECT_EQ(h.bus_off_events, 1U);
  EXPECT_EQ(h.restarted_events, 1U);
}

TEST(SocketCanOpen, GivenBadOrMissingInterface_WhenOpened_ThenRefusedAndBusDown) {
  sc::SocketCan bus;
  EXPECT_EQ(bus.open(""), sc::OpenResult::kBadName);
  EXPECT_EQ(bus.open("a_name_far_too_long_for_ifnamsiz"), sc::OpenResult::kBadName);
  // Without CAN in the kernel the socket call fails; with it, the name does not exist.
  const sc::OpenResult r = bus.open("saflipnone0");
  EXPECT_TRUE(r == sc::OpenResult::kNoCanSupport || r == sc::OpenResult::kNoSuchInterface) << sc::open_result_name(r);
  EXPECT_EQ(bus.health().state, CanBusState::kDown);
  std::array<CanFrame, 4> out{};
  EXPECT_LT(bus.receive(out), 0);
  EXPECT_LT(bus.send(CanFrame{}), 0);
}
