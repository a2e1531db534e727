#include "captures_csv.hpp"

#include <cstdio>

#include "saflip/core/pose.hpp"

namespace saflip::fw {

bool CapturesCsv::open(const std::string& path, std::string& error) {
  out_.open(path, std::ios::trunc);
  if (!out_) {
    error = path + ": cannot create the file";
    return false;
  }
  out_ << "sequence,time_s,x_m,y_m,z_m,yaw_deg,landmark,sweep,ack,trigger_time_s\n";
  out_.flush();
  return true;
}

void CapturesCsv::add(const rt::CaptureEntry& e) {
  if (e.kind == rt::CaptureEntry::Kind::kRequest) {
    Row r;
    r.request = e;
    pending_.push_back(r);
    return;
  }
  const bool ack = e.camera.kind == rt::CameraEvent::Kind::kAck;
  for (Row& r : pending_) {
    if (ack && !r.acked && r.request.sent) {
      r.acked = true;
      r.ack = e.camera.result;
      return;
    }
    if (!ack && !r.triggered && r.request.sent) {
      r.triggered = true;
      r.trigger_t_ns = e.camera.t_ns;
      return;
    }
  }
  ++unmatched_;
}

void CapturesCsv::write(const Row& r) {
  const hal::CaptureRequest& q = r.request.request;
  char line[256];
  std::snprintf(line, sizeof line, "%u,%.6f,%.3f,%.3f,%.3f,%.2f,%u,%d,", q.sequence, static_cast<double>(q.t_ns) * 1e-9,
                q.pose.p_map_m.x(), q.pose.p_map_m.y(), q.pose.p_map_m.z(), core::rad_to_deg(q.pose.yaw_rad),
                q.landmark, q.sweep);
  out_ << line;
  if (!r.request.sent) {
    out_ << "unsent";
  } else if (r.acked) {
    out_ << static_cast<unsigned>(r.ack);
  }
  out_ << ',';
  if (r.triggered) {
    std::snprintf(line, sizeof line, "%.6f", static_cast<double>(r.trigger_t_ns) * 1e-9);
    out_ << line;
  }
  out_ << '\n';
  ++rows_;
}

void CapturesCsv::write_settled(std::int64_t now_ns) {
  bool wrote = false;
  while (!pending_.empty()) {
    const Row& r = pending_.front();
    const bool complete = !r.request.sent || (r.acked && r.triggered);
    if (!complete && now_ns - r.request.request.t_ns < settle_ns_) {
      break;
    }
    write(r);
    pending_.pop_front();
    wrote = true;
  }
  if (wrote) {
    out_.flush();
  }
}

void CapturesCsv::close() {
  if (!out_.is_open()) {
    return;
  }
  for (const Row& r : pending_) {
    write(r);
  }
  pending_.clear();
  out_.close();
}

}  // namespace saflip::fw
