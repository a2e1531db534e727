#include "saflip/sim/run/memory_links.hpp"

#include <algorithm>

namespace saflip::sim {

MemoryDatagramLink::MemoryDatagramLink(std::size_t slots, std::size_t max_bytes, std::size_t batch)
    : slots_(std::max<std::size_t>(slots, 1)),
      max_bytes_(max_bytes),
      batch_(std::max<std::size_t>(batch, 1)),
      bytes_(slots_ * max_bytes),
      lengths_(slots_),
      times_(slots_) {}

bool MemoryDatagramLink::send(std::span<const std::uint8_t> payload, std::int64_t t_ns) {
  if (payload.size() > max_bytes_ || head_ - tail_ >= slots_) {
    ++dropped_;
    return false;
  }
  const std::size_t slot = static_cast<std::size_t>(head_ % slots_);
  std::copy(payload.begin(), payload.end(), bytes_.begin() + static_cast<std::ptrdiff_t>(slot * max_bytes_));
  lengths_[slot] = payload.size();
  times_[slot] = t_ns;
  ++head_;
  ++sent_;
  return true;
}

int MemoryDatagramLink::receive() {
  // The previous batch is released only now: its payload views stay valid until this call.
  batch_first_ = tail_;
  batch_count_ = static_cast<std::size_t>(std::min<std::uint64_t>(batch_, head_ - tail_));
  tail_ += batch_count_;
  return static_cast<int>(batch_count_);
}

hal::Datagram MemoryDatagramLink::datagram(std::size_t i) const {
  const std::size_t slot = static_cast<std::size_t>((batch_first_ + i) % slots_);
  return {std::span<const std::uint8_t>(bytes_.data() + slot * max_bytes_, lengths_[slot]), times_[slot], 0, 0};
}

MemoryCanBus::MemoryCanBus(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {
  to_a_.frames.resize(capacity_);
  to_b_.frames.resize(capacity_);
  a_.bus_ = this;
  a_.side_ = 0;
  b_.bus_ = this;
  b_.side_ = 1;
  a_.health_.state = hal::CanBusState::kActive;
  b_.health_.state = hal::CanBusState::kActive;
}

int MemoryCanBus::End::send(const hal::CanFrame& frame) {
  if (frame.fd || frame.len > hal::CanFrame::kMaxClassicLen) {
    ++health_.tx_errors;
    return -1;
  }
  Queue& q = side_ == 0 ? bus_->to_b_ : bus_->to_a_;
  if (q.head - q.tail >= bus_->capacity_) {
    ++health_.tx_would_block;
    return 0;
  }
  hal::CanFrame& slot = q.frames[static_cast<std::size_t>(q.head % bus_->capacity_)];
  slot = frame;
  slot.t_ns = (side_ == 0 ? bus_->b_ : bus_->a_).t_ns_;  // arrives as it is sent: the peer's time now
  ++q.head;
  ++health_.tx_frames;
  return 1;
}

int MemoryCanBus::End::receive(std::span<hal::CanFrame> out) {
  Queue& q = side_ == 0 ? bus_->to_a_ : bus_->to_b_;
  std::size_t n = 0;
  while (n < out.size() && q.tail < q.head) {
    out[n] = q.frames[static_cast<std::size_t>(q.tail % bus_->capacity_)];
    ++q.tail;
    ++n;
  }
  health_.rx_frames += n;
  return static_cast<int>(n);
}

}  // namespace saflip::sim
