#pragma once
// captures.csv beside the flight log (issue 10): one row per image request at a view pose, so a
// photogrammetry tool can match images to poses. The camera's COMMAND_ACK and CAMERA_TRIGGER
// carry no request number, so each is matched to the oldest request still without one (the
// camera answers in order). A row is written once both have come, or after `settle_ns` without
// them, or at close (empty fields: none came).
//
//   sequence,time_s,x_m,y_m,z_m,yaw_deg,landmark,sweep,ack,trigger_time_s
//
// time_s and trigger_time_s are CLOCK_MONOTONIC seconds (the flight log's clock); x, y, z and yaw
// in map (ENU) from the pose estimate at the request; landmark 0-based; sweep -1 outside a
// horizontal sweep; ack is MAV_RESULT (0 accepted) or "unsent" when the link refused the request.
//
// Non-real-time (the drainer thread): allocates and writes a file. One thread.

#include <cstdint>
#include <deque>
#include <fstream>
#include <string>

#include "saflip/rt/flight_app.hpp"

namespace saflip::fw {

class CapturesCsv {
 public:
  bool open(const std::string& path, std::string& error);
  /// One entry of the capture ring.
  void add(const rt::CaptureEntry& e);
  /// Writes the rows that are complete, or older than settle_ns at now_ns.
  void write_settled(std::int64_t now_ns);
  /// Writes everything still pending and closes the file.
  void close();
  [[nodiscard]] std::uint64_t rows() const { return rows_; }
  [[nodiscard]] std::uint64_t unmatched_camera_events() const { return unmatched_; }

 private:
  struct Row {
    rt::CaptureEntry request{};
    bool acked = false;
    std::uint8_t ack = 0;
    bool triggered = false;
    std::int64_t trigger_t_ns = 0;
  };
  void write(const Row& r);

  std::ofstream out_;
  std::deque<Row> pending_;
  std::int64_t settle_ns_ = 5'000'000'000;
  std::uint64_t rows_ = 0;
  std::uint64_t unmatched_ = 0;
};

}  // namespace saflip::fw
