#include "saflip/rt/log/mcap_writer.hpp"

#include <algorithm>
#include <array>

namespace saflip::rt::log {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) {
      c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
    }
    t[i] = c;
  }
  return t;
}

// Little-endian serialisation of MCAP's field types into a byte vector.
class Bytes {
 public:
  std::vector<std::uint8_t> v;
  void u8(std::uint8_t x) { v.push_back(x); }
  void u16(std::uint16_t x) { le(x, 2); }
  void u32(std::uint32_t x) { le(x, 4); }
  void u64(std::uint64_t x) { le(x, 8); }
  void raw(std::string_view s) { v.insert(v.end(), s.begin(), s.end()); }
  void raw(std::span<const std::uint8_t> s) { v.insert(v.end(), s.begin(), s.end()); }
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s);
  }
  void string_map(const std::map<std::string, std::string>& m) {
    Bytes inner;
    for (const auto& [k, val] : m) {
      inner.str(k);
      inner.str(val);
    }
    u32(static_cast<std::uint32_t>(inner.v.size()));
    raw(inner.v);
  }

 private:
  void le(std::uint64_t x, int n) {
    for (int i = 0; i < n; ++i) {
      v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
    }
  }
};

std::vector<std::uint8_t> record(std::uint8_t op, const Bytes& body) {
  Bytes r;
  r.u8(op);
  r.u64(body.v.size());
  r.raw(body.v);
  return std::move(r.v);
}

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> data) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  std::uint32_t c = ~crc;
  for (const std::uint8_t b : data) {
    c = table[(c ^ b) & 0xFFU] ^ (c >> 8U);
  }
  return ~c;
}

McapWriter::~McapWriter() {
  std::string ignored;
  close(ignored);
}

bool McapWriter::put(std::span<const std::uint8_t> bytes) {
  if (file_ == nullptr || io_error_) {
    return false;
  }
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    io_error_ = true;
    return false;
  }
  if (in_data_section_) {
    data_crc_ = crc32_update(data_crc_, bytes);
  }
  offset_ += bytes.size();
  return true;
}

bool McapWriter::open(const std::string& path, const Options& options, std::string& error) {
  if (file_ != nullptr) {
    error = path + ": this writer is already open on " + path_;
    return false;
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error = path + ": cannot create the MCAP file";
    return false;
  }
  path_ = path;
  options_ = options;
  io_error_ = false;
  offset_ = 0;
  data_crc_ = 0;
  in_data_section_ = true;
  schema_records_.clear();
  channel_records_.clear();
  sequence_.clear();
  channel_counts_.clear();
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  chunk_indexes_.clear();
  message_count_ = refused_messages_ = 0;
  start_time_ = end_time_ = 0;
  put(kMagic);
  Bytes h;
  h.str(options_.profile);
  h.str(options_.library);
  put(record(kHeader, h));
  if (std::fflush(file_) != 0) {
    io_error_ = true;
  }
  if (io_error_) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (file_ == nullptr || schema_records_.size() >= 0xFFFEU) {
    return 0;
  }
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes b;
  b.u16(id);
  b.str(name);
  b.str(encoding);
  b.str(data);  // uint32 length-prefixed bytes: the same layout as a string
  auto rec = record(kSchema, b);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());  // before any message that needs it
  schema_records_.push_back(std::move(rec));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (file_ == nullptr || schema_id > schema_records_.size() || channel_records_.size() >= 0xFFFEU) {
    return 0xFFFF;
  }
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  Bytes b;
  b.u16(id);
  b.u16(schema_id);
  b.str(topic);
  b.str(message_encoding);
  b.string_map(metadata);
  auto rec = record(kChannel, b);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  channel_records_.push_back(std::move(rec));
  sequence_.push_back(0);
  channel_counts_.push_back(0);
  return id;
}

bool McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                       std::string_view data) {
  if (file_ == nullptr || io_error_ || channel_id >= channel_records_.size()) {
    ++refused_messages_;
    return false;
  }
  Bytes b;
  b.u16(channel_id);
  b.u32(sequence_[channel_id]++);
  b.u64(log_time_ns);
  b.u64(publish_time_ns);
  b.raw(data);
  const std::uint64_t offset_in_chunk = chunk_.size();
  const auto rec = record(kMessage, b);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  chunk_index_[channel_id].emplace_back(log_time_ns, offset_in_chunk);
  if (!chunk_has_messages_) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  if (message_count_ == 0) {
    start_time_ = end_time_ = log_time_ns;
  }
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
  const bool chunk_full = chunk_.size() >= options_.chunk_size;
  const bool chunk_old =
      options_.chunk_duration_ns > 0 && chunk_end_time_ - chunk_start_time_ >= options_.chunk_duration_ns;
  if (chunk_full || chunk_old) {
    return flush_chunk();
  }
  return true;
}

bool McapWriter::flush() {
  if (file_ == nullptr) {
    return false;
  }
  return flush_chunk();
}

bool McapWriter::flush_chunk() {
  if (chunk_.empty()) {
    return true;
  }
  ChunkIndex ci;
  ci.start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  ci.end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  ci.offset = offset_;
  ci.records_size = chunk_.size();
  Bytes b;
  b.u64(ci.start_time);
  b.u64(ci.end_time);
  b.u64(chunk_.size());
  b.u32(crc32_update(0, chunk_));
  b.str("");  // no compression: readers need no codec, and the sim's logs are small
  b.u64(chunk_.size());
  b.raw(chunk_);
  const auto rec = record(kChunk, b);
  ci.length = rec.size();
  put(rec);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Bytes m;
    m.u16(channel);
    m.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      m.u64(t);
      m.u64(off);
    }
    ci.message_index_offsets[channel] = offset_;
    put(record(kMessageIndex, m));
  }
  ci.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  // To the kernel now: a process killed after this line still leaves this chunk in the file.
  if (std::fflush(file_) != 0) {
    io_error_ = true;
  }
  return !io_error_;
}

bool McapWriter::close(std::string& error) {
  if (file_ == nullptr) {
    return true;
  }
  flush_chunk();
  // Data End carries the CRC of every byte before it, leading magic included.
  Bytes de;
  de.u32(data_crc_);
  put(record(kDataEnd, de));
  in_data_section_ = false;

  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto put_summary = [&](const std::vector<std::uint8_t>& rec) {
    summary_crc = crc32_update(summary_crc, rec);
    put(rec);
  };
  auto group = [&](std::uint8_t op, const std::vector<std::vector<std::uint8_t>>& recs) {
    if (recs.empty()) {
      return;
    }
    const std::uint64_t start = offset_;
    for (const auto& r : recs) {
      put_summary(r);
    }
    groups.push_back({op, start, offset_ - start});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  Bytes st;
  st.u64(message_count_);
  st.u16(static_cast<std::uint16_t>(schema_records_.size()));
  st.u32(static_cast<std::uint32_t>(channel_records_.size()));
  st.u32(0);  // attachments
  st.u32(0);  // metadata
  st.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
  st.u64(message_count_ > 0 ? start_time_ : 0);
  st.u64(message_count_ > 0 ? end_time_ : 0);
  Bytes counts;
  for (std::size_t c = 0; c < channel_counts_.size(); ++c) {
    counts.u16(static_cast<std::uint16_t>(c));
    counts.u64(channel_counts_[c]);
  }
  st.u32(static_cast<std::uint32_t>(counts.v.size()));
  st.raw(counts.v);
  group(kStatistics, {record(kStatistics, st)});
  std::vector<std::vector<std::uint8_t>> index_records;
  for (const auto& ci : chunk_indexes_) {
    Bytes b;
    b.u64(ci.start_time);
    b.u64(ci.end_time);
    b.u64(ci.offset);
    b.u64(ci.length);
    Bytes offsets;
    for (const auto& [channel, off] : ci.message_index_offsets) {
      offsets.u16(channel);
      offsets.u64(off);
    }
    b.u32(static_cast<std::uint32_t>(offsets.v.size()));
    b.raw(offsets.v);
    b.u64(ci.message_index_length);
    b.str("");
    b.u64(ci.records_size);  // compressed size = uncompressed size without compression
    b.u64(ci.records_size);
    index_records.push_back(record(kChunkIndex, b));
  }
  group(kChunkIndex, index_records);

  const std::uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Bytes so;
    so.u8(g.op);
    so.u64(g.start);
    so.u64(g.length);
    put_summary(record(kSummaryOffset, so));
  }
  // The footer's CRC covers the summary sections and the footer up to summary_offset_start.
  Bytes footer_head;
  footer_head.u8(kFooter);
  footer_head.u64(8 + 8 + 4);
  footer_head.u64(summary_start);
  footer_head.u64(summary_offset_start);
  summary_crc = crc32_update(summary_crc, footer_head.v);
  Bytes crc;
  crc.u32(summary_crc);
  put(footer_head.v);
  put(crc.v);
  put(kMagic);
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (io_error_ || !flushed || !closed) {
    error = path_ + ": write failed";
    return false;
  }
  return true;
}

}  // namespace saflip::rt::log
