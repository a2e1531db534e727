#pragma once
// The flight application's AutopilotDriver over the MAVLink link (drivers/mavlink_link): poll and
// service pass through (the companion's state becomes the heartbeat's system_status); the link's
// events are split into the camera's feedback, which the application matches to its captures,
// and the rest (peer learned, mode changes, pose resets, timesync), which go into a ring for the
// flight log. Real-time thread; no allocation.

#include "saflip/mavlink_link/mavlink_autopilot.hpp"
#include "saflip/rt/autopilot_driver.hpp"
#include "saflip/rt/spsc_ring.hpp"

namespace saflip::fw {

inline constexpr std::size_t kLinkEventRing = 128;
using LinkEventRing = rt::SpscRing<drivers::mavlink_link::LinkEvent, kLinkEventRing>;

class MavlinkDriver final : public rt::AutopilotDriver {
 public:
  MavlinkDriver(drivers::mavlink_link::MavlinkAutopilot& link, LinkEventRing& log) : link_(link), log_(log) {}

  void poll(std::int64_t now_ns) override { link_.poll(now_ns); }
  void service(std::int64_t now_ns, rt::CompanionState state) override {
    drivers::mavlink_link::LinkHealth h;
    h.state = static_cast<drivers::mavlink_link::CompanionState>(static_cast<std::uint8_t>(state));
    link_.service(now_ns, h);
  }
  bool pop_camera_event(rt::CameraEvent& out) override {
    using Kind = drivers::mavlink_link::LinkEventKind;
    constexpr std::uint16_t kImageStartCapture = 2000;
    drivers::mavlink_link::LinkEvent e;
    while (link_.pop_event(e)) {
      if (e.kind == Kind::kCommandAck && e.command == kImageStartCapture) {
        out = rt::CameraEvent{rt::CameraEvent::Kind::kAck, e.t_ns, e.result, 0};
        return true;
      }
      if (e.kind == Kind::kCameraTrigger) {
        out = rt::CameraEvent{rt::CameraEvent::Kind::kTrigger, e.t_ns, 0, e.camera_seq};
        return true;
      }
      log_.try_push(e);
    }
    return false;
  }

 private:
  drivers::mavlink_link::MavlinkAutopilot& link_;
  LinkEventRing& log_;
};

}  // namespace saflip::fw
