#include "saflip/rt/operator_texts.hpp"

#include <algorithm>
#include <charconv>

namespace saflip::rt {

TextLine& TextLine::add(std::string_view s) {
  const std::size_t n = std::min(s.size(), kMax - size_);
  std::copy_n(s.data(), n, chars_.data() + size_);
  size_ += n;
  return *this;
}

TextLine& TextLine::add(std::uint64_t v) {
  std::array<char, 20> digits{};
  const auto r = std::to_chars(digits.data(), digits.data() + digits.size(), v);
  return add(std::string_view(digits.data(), static_cast<std::size_t>(r.ptr - digits.data())));
}

bool OperatorTexts::queue(hal::TextSeverity severity, const TextLine& line) {
  if (count_ >= kCapacity) {
    ++counters_.queue_full;
    // A failure must not be lost behind routine lines: it takes the newest of the least severe.
    std::size_t victim = 0;
    for (std::size_t i = 1; i < count_; ++i) {
      if (entries_[i].severity >= entries_[victim].severity) {
        victim = i;
      }
    }
    if (entries_[victim].severity <= severity) {
      return false;
    }
    entries_[victim] = Entry{severity, line};
    return true;
  }
  entries_[count_++] = Entry{severity, line};
  return true;
}

void OperatorTexts::service(std::int64_t now_ns, hal::OperatorText& sink) {
  while (count_ > 0) {
    if (sent_any_ && now_ns - last_sent_ns_ < limits_.min_interval_ns) {
      return;
    }
    // The most severe line first (MAV_SEVERITY: smaller is worse); among equals the oldest.
    std::size_t pick = 0;
    for (std::size_t i = 1; i < count_; ++i) {
      if (entries_[i].severity < entries_[pick].severity) {
        pick = i;
      }
    }
    const Entry e = entries_[pick];
    std::move(entries_.begin() + static_cast<std::ptrdiff_t>(pick) + 1,
              entries_.begin() + static_cast<std::ptrdiff_t>(count_),
              entries_.begin() + static_cast<std::ptrdiff_t>(pick));
    --count_;
    if (sent_any_ && e.line.view() == last_line_.view() && now_ns - last_sent_ns_ < limits_.repeat_window_ns) {
      ++counters_.repeats_dropped;
      continue;  // costs no slot: look at the next one
    }
    if (sink.send_text(e.severity, e.line.view())) {
      ++counters_.sent;
    } else {
      ++counters_.send_failures;
    }
    sent_any_ = true;
    last_sent_ns_ = now_ns;
    last_line_ = e.line;
    return;
  }
}

}  // namespace saflip::rt
