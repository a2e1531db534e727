#pragma once
// The flight application: what the executive runs once per period in saflip-fw (DESIGN 6,
// notes/mavlink.md). Per cycle:
//
//   driver.poll -> autopilot gating -> FlightCycle::step -> camera trigger + capture record at each
//   view pose reached -> camera feedback into the capture ring -> operator text (rate-limited)
//   -> driver.service (heartbeat carrying the companion's state, setpoint stream)
//
// Gating. The mission advances only while the autopilot is armed and in the companion's mode
// (PX4 OFFBOARD, ArduPilot GUIDED: AutopilotStatus::companion_mode). In any other mode, and before
// the first heartbeat, the cycle is paused: it streams a hold at the vehicle's current pose, so
// PX4 sees setpoints before it may switch to OFFBOARD and the vehicle stays where it is when it
// does; when control comes back the mission resumes where it stopped (same state, same landmark).
// saflip never arms, takes off or changes the mode itself.
//
// Heartbeat lost (none for heartbeat_timeout_ns after one was heard): the mission is paused (HOLD
// at the current pose) and the operator is told. With link_lost_action kReturn, once the loss has
// lasted the safety hold_timeout the mission flies home (FlightCycle::command_return), streaming
// its references in case only the autopilot's direction of the link failed; the autopilot's own
// offboard-loss failsafe covers the other direction. With kHold it keeps holding. When heartbeats
// come back the gating above decides again.
//
// Captures: a view pose reached in TRANSIT or INSPECT (the sim's definition, DESIGN 7.1) is one
// CameraTrigger::trigger and one CaptureRecord in the capture ring; the camera's COMMAND_ACK and
// CAMERA_TRIGGER go into the same ring for the non-real-time side to match (in order).
//
// Finished: DONE or ABORT, and the autopilot has taken control back (or its link is gone): the
// application asks the executive to stop. Until then it holds and keeps streaming.
//
// Threading: init() at start-up (no allocation of its own); run_cycle() and the rest on the
// real-time thread: no allocation, no OS call (guard-tested).

#include <array>
#include <cstdint>

#include "saflip/hal/autopilot.hpp"
#include "saflip/rt/autopilot_driver.hpp"
#include "saflip/rt/cycle_task.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/rt/flight_cycle.hpp"
#include "saflip/rt/operator_texts.hpp"
#include "saflip/rt/spsc_ring.hpp"

namespace saflip::rt {

enum class LinkLostAction : std::uint8_t { kHold, kReturn };

struct AppConfig {
  std::int64_t heartbeat_timeout_ns = 3'000'000'000;
  LinkLostAction link_lost_action = LinkLostAction::kHold;
  TextLimits text_limits{};
};

/// One entry of the capture ring: an image request at a view pose, or what the camera said.
struct CaptureEntry {
  enum class Kind : std::uint8_t { kRequest, kCamera };
  Kind kind = Kind::kRequest;
  hal::CaptureRequest request{};  // kRequest
  bool sent = false;              // kRequest: CameraTrigger::trigger accepted it
  CameraEvent camera{};           // kCamera
};
inline constexpr std::size_t kCaptureRing = 256;
using CaptureRing = SpscRing<CaptureEntry, kCaptureRing>;

struct AppIo {
  FlightCycle* cycle = nullptr;  // initialised by the caller
  hal::AutopilotLink* autopilot = nullptr;
  hal::CameraTrigger* camera = nullptr;
  hal::OperatorText* text = nullptr;
  AutopilotDriver* driver = nullptr;
  CaptureRing* captures = nullptr;  // optional
  Executive* executive = nullptr;   // optional: asked to stop when the mission has finished
};

struct AppCounters {
  std::uint64_t cycles = 0;
  std::uint64_t pauses = 0;  // control taken away (or never given) while the mission could fly
  std::uint64_t resumes = 0;
  std::uint64_t link_losses = 0;   // heartbeat timeouts
  std::uint64_t link_returns = 0;  // RETURN commanded after a loss
  std::uint64_t captures = 0;
  std::uint64_t capture_send_failures = 0;
  std::uint64_t camera_events = 0;
};

class FlightApp final : public CycleTask {
 public:
  /// False when an interface is missing.
  bool init(const AppConfig& cfg, const AppIo& io);

  void run_cycle(std::int64_t now_ns) override;
  /// After the executive stopped (a signal): one last cycle that streams a hold at the current pose
  /// and tells the operator. No allocation.
  void stop_with_hold(std::int64_t now_ns);

  /// DONE or ABORT and no longer in control: the program may end.
  [[nodiscard]] bool finished() const { return finished_; }
  [[nodiscard]] bool in_control() const { return in_control_; }
  [[nodiscard]] bool link_lost() const { return link_lost_; }
  [[nodiscard]] const AppCounters& counters() const { return counters_; }
  [[nodiscard]] const OperatorTexts& texts() const { return texts_; }
  [[nodiscard]] CompanionState companion_state() const { return state_; }

 private:
  void gate(std::int64_t now_ns, const hal::AutopilotStatus& status);
  void note_events(core::MissionState state_before);
  void capture(std::int64_t now_ns, core::MissionState state_before);
  void say(hal::TextSeverity severity, const TextLine& line) { texts_.queue(severity, line); }
  [[nodiscard]] CompanionState derive_state() const;

  AppConfig cfg_{};
  AppIo io_{};
  OperatorTexts texts_{};
  bool ready_ = false;
  bool heard_ = false;
  bool in_control_ = false;
  bool link_lost_ = false;
  bool returning_on_loss_ = false;
  std::int64_t lost_since_ns_ = 0;
  bool finished_ = false;
  std::uint32_t next_capture_ = 1;
  std::int32_t sweep_ = 0;  // horizontal sweeps begun (the first needs no event), as the simulator counts
  bool vertical_switch_ = false;
  CompanionState state_ = CompanionState::kStandby;
  AppCounters counters_{};
};

}  // namespace saflip::rt
