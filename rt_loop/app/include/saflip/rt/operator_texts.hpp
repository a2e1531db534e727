#pragma once
// Rate-limited text to the operator (STATUSTEXT, DESIGN 6): the application queues short lines;
// at most one is sent per min_interval_ns, failures before events (a WARNING or worse jumps the
// queue of INFO lines), and a line equal to the one sent last within repeat_window_ns is dropped
// (a flapping HOLD does not flood the ground station). A full queue drops (and counts) the new
// line, unless it is more severe than a queued one, which it then replaces. Ground stations show the text as it is:
// lines start with "saflip: ".
//
// Threading: one thread (the real-time one). No allocation; O(capacity) per call at most.

#include <array>
#include <cstdint>
#include <string_view>

#include "saflip/hal/autopilot.hpp"

namespace saflip::rt {

/// A STATUSTEXT's worth of characters, built without allocation.
class TextLine {
 public:
  static constexpr std::size_t kMax = 50;  // STATUSTEXT.text
  TextLine& add(std::string_view s);
  TextLine& add(std::uint64_t v);
  [[nodiscard]] std::string_view view() const { return {chars_.data(), size_}; }

 private:
  std::array<char, kMax> chars_{};
  std::size_t size_ = 0;
};

struct TextCounters {
  std::uint64_t sent = 0;
  std::uint64_t send_failures = 0;  // the sink refused (counted, not retried)
  std::uint64_t queue_full = 0;
  std::uint64_t repeats_dropped = 0;
};

struct TextLimits {
  std::int64_t min_interval_ns = 500'000'000;
  std::int64_t repeat_window_ns = 5'000'000'000;
};

class OperatorTexts {
 public:
  static constexpr std::size_t kCapacity = 16;
  OperatorTexts() = default;
  explicit OperatorTexts(const TextLimits& limits) : limits_(limits) {}

  /// Queues a line; false when it was dropped (queue full of lines at least as severe).
  bool queue(hal::TextSeverity severity, const TextLine& line);
  /// Sends at most one queued line when the interval allows. O(kCapacity).
  void service(std::int64_t now_ns, hal::OperatorText& sink);
  [[nodiscard]] std::size_t pending() const { return count_; }
  [[nodiscard]] const TextCounters& counters() const { return counters_; }

 private:
  struct Entry {
    hal::TextSeverity severity = hal::TextSeverity::kInfo;
    TextLine line{};
  };
  TextLimits limits_{};
  std::array<Entry, kCapacity> entries_{};  // in order of queueing
  std::size_t count_ = 0;
  bool sent_any_ = false;
  std::int64_t last_sent_ns_ = 0;
  TextLine last_line_{};
  TextCounters counters_{};
};

}  // namespace saflip::rt
