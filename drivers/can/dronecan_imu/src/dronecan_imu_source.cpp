#include "saflip/can_imu/dronecan_imu_source.hpp"

#include <algorithm>

#include "saflip/core/frames.hpp"

namespace saflip::drivers::can::dronecan {
namespace {

Eigen::Vector3d vec(const std::array<float, 3>& v) {
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}

hal::ImuHealth from_node_health(std::uint8_t h) {
  switch (h) {
    case NodeStatus::kHealthOk:
      return hal::ImuHealth::kOk;
    case NodeStatus::kHealthWarning:
      return hal::ImuHealth::kWarning;
    case NodeStatus::kHealthError:
      return hal::ImuHealth::kError;
    default:
      return hal::ImuHealth::kCritical;
  }
}

}  // namespace

bool DroneCanImuSource::valid(const ImuSourceConfig& cfg) {
  return cfg.imu_node_id >= 1 && cfg.imu_node_id <= 127 && cfg.own_node_id <= 127 &&
         cfg.own_node_id != cfg.imu_node_id && cfg.stale_after_ns > 0 && cfg.node_offline_after_ns > 0;
}

DroneCanImuSource::DroneCanImuSource(hal::CanBus& bus, const ImuSourceConfig& cfg, std::int64_t start_ns)
    : bus_(bus), cfg_(cfg), publisher_(cfg.own_node_id, start_ns) {
  (void)reassembler_.add_type(type_info<RawImu>());
  (void)reassembler_.add_type(type_info<NodeStatus>());
}

void DroneCanImuSource::push(const hal::ImuSample& s) {
  if (ring_size_ == kRing) {  // keep the newest: drop the oldest
    ring_head_ = (ring_head_ + 1) % kRing;
    --ring_size_;
    ++counters_.ring_overflows;
  }
  ring_[(ring_head_ + ring_size_) % kRing] = s;
  ++ring_size_;
}

void DroneCanImuSource::on_transfer(const RxTransfer& t) {
  if (t.data_type_id == NodeStatus::kId) {
    NodeStatus ns;
    if (t.source_node_id != cfg_.imu_node_id) {
      return;
    }
    if (!decode(t.payload, ns)) {
      ++counters_.decode_failures;
      return;
    }
    node_status_ = ns;
    node_status_t_ns_ = t.t_ns;
    ++counters_.node_status_received;
    return;
  }
  if (t.data_type_id != RawImu::kId) {
    return;
  }
  if (t.source_node_id != cfg_.imu_node_id) {
    ++counters_.other_nodes;
    return;
  }
  RawImu m;
  if (!decode(t.payload, m)) {
    ++counters_.decode_failures;
    return;
  }
  ++counters_.raw_imu_transfers;
  if (last_tid_) {
    // Transfer IDs count modulo 32; a gap of g means g - 1 transfers never arrived complete.
    const auto gap = static_cast<std::uint8_t>((t.transfer_id - *last_tid_) & 0x1FU);
    counters_.lost_transfers += gap == 0 ? 0U : gap - 1U;
  }
  last_tid_ = t.transfer_id;
  hal::ImuSample s;
  s.t_ns = t.t_ns;
  s.omega_flu_rad_s = core::frd_to_flu(vec(m.rate_gyro_latest));
  s.f_flu_m_s2 = core::frd_to_flu(vec(m.accelerometer_latest));
  s.health = node_status_ ? from_node_health(node_status_->health) : hal::ImuHealth::kOk;
  last_sample_t_ns_ = t.t_ns;
  ++samples_;
  push(s);
}

std::size_t DroneCanImuSource::poll(std::int64_t now_ns, std::span<hal::ImuSample> out) {
  for (;;) {
    const int n = bus_.receive(frames_);
    if (n <= 0) {
      break;
    }
    for (int i = 0; i < n; ++i) {
      RxTransfer t;
      if (reassembler_.accept(frames_[static_cast<std::size_t>(i)], t)) {
        on_transfer(t);
      }
    }
    if (static_cast<std::size_t>(n) < frames_.size()) {
      break;
    }
  }
  reassembler_.expire(now_ns);
  if (cfg_.own_node_id != 0) {
    const hal::ImuStatus st = status(now_ns);
    NodeStatus own;
    own.health = st.health == hal::ImuHealth::kOk ? NodeStatus::kHealthOk : NodeStatus::kHealthWarning;
    (void)publisher_.poll(now_ns, bus_, own);
  }
  const std::size_t n_out = std::min(out.size(), ring_size_);
  for (std::size_t i = 0; i < n_out; ++i) {
    out[i] = ring_[ring_head_];
    ring_head_ = (ring_head_ + 1) % kRing;
  }
  ring_size_ -= n_out;
  return n_out;
}

hal::ImuStatus DroneCanImuSource::status(std::int64_t now_ns) const {
  hal::ImuStatus st;
  st.samples = samples_;
  st.dropped = counters_.lost_transfers + counters_.decode_failures + counters_.ring_overflows;
  st.last_sample_t_ns = last_sample_t_ns_;
  if (samples_ == 0) {
    st.health = hal::ImuHealth::kNoData;
  } else if (now_ns - last_sample_t_ns_ > cfg_.stale_after_ns) {
    st.health = hal::ImuHealth::kStale;
  } else if (!node_status_ || now_ns - node_status_t_ns_ > cfg_.node_offline_after_ns) {
    // Samples flow but the node is silent about its health: usable, with a warning.
    st.health = hal::ImuHealth::kWarning;
  } else {
    st.health = from_node_health(node_status_->health);
  }
  return st;
}

}  // namespace saflip::drivers::can::dronecan
