#pragma once
// A writer for MCAP (https://mcap.dev/spec), the log format Foxglove opens.
//
// Why hand-written: Debian packages no C++ MCAP library (DESIGN 2 allows only Debian's), and the
// parts saflip needs are small: magic, Header, Schema, Channel, Message in uncompressed Chunks
// with their Message Index records, Data End with the data-section CRC, and a Summary (Schemas,
// Channels, Statistics, Chunk Indexes) with Summary Offsets and a Footer carrying the summary
// CRC. The test reads files back with the official @mcap/core reader, CRCs checked.
//
// Survives SIGKILL: records go out in chunks that each hold at most `chunk_size` bytes or
// `chunk_duration_ns` of log time, and every chunk (with its message indexes) is handed to the
// kernel (fflush) as it closes. A process killed mid-log leaves a file without summary and footer
// whose every complete chunk a streaming reader (@mcap/core's McapStreamReader) still reads: all
// messages but those of the chunk that was open. A schema or channel goes into the open chunk
// when it is registered, so it is in the file before any message on it.
// Power loss is another matter: the kernel writes pages back when it chooses (no fsync here).
//
// Non-real-time code: allocates, does file I/O and may throw std::bad_alloc; runs on the
// firmware's drainer thread or in the simulator, never on the real-time thread. One thread.

#include <cstdint>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace saflip::rt::log {

/// CRC-32 (IEEE 802.3, reflected, as zlib) continued from `crc` (0 to start). O(n), no allocation.
std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> data);

class McapWriter {
 public:
  struct Options {
    std::string profile;  // "" : no well-known profile (JSON channels need none)
    std::string library = "saflip";
    std::size_t chunk_size = 1U << 20U;  // close a chunk once its records reach this many bytes
    // ... or once its messages span this much log time, so a SIGKILL loses at most about this
    // much of the log (0: no time bound).
    std::uint64_t chunk_duration_ns = 1'000'000'000;
  };

  McapWriter() = default;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  ~McapWriter();  // closes an open file

  /// Creates `path` and writes magic and Header. False with a message naming the path.
  bool open(const std::string& path, const Options& options, std::string& error);
  bool open(const std::string& path, std::string& error) { return open(path, Options{}, error); }

  /// Registers a schema; returns its id (>= 1), or 0 when the writer is not open.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Registers a channel on a schema returned by add_schema (0: no schema); returns its id, or
  /// 0xFFFF when the writer is not open or the schema is unknown.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});

  /// Appends a message (sequence numbers count per channel). False for an unknown channel or a
  /// closed writer (counted in refused_messages()).
  bool write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns, std::string_view data);

  /// Closes the open chunk now and hands it to the kernel, so everything written so far survives
  /// a SIGKILL (a drainer calls this when its input goes quiet). False on an I/O error. O(chunk).
  bool flush();

  /// Flushes the last chunk, writes Data End, Summary, Summary Offsets, Footer and magic.
  /// False with a message on an I/O error. Idempotent.
  bool close(std::string& error);

  [[nodiscard]] bool is_open() const { return file_ != nullptr; }
  [[nodiscard]] std::uint64_t message_count() const { return message_count_; }
  [[nodiscard]] std::uint64_t refused_messages() const { return refused_messages_; }
  /// Chunks written to the file so far.
  [[nodiscard]] std::size_t chunk_count() const { return chunk_indexes_.size(); }

 private:
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0, records_size = 0;
  };
  bool put(std::span<const std::uint8_t> bytes);
  bool flush_chunk();

  std::FILE* file_ = nullptr;
  std::string path_;
  Options options_;
  bool io_error_ = false;
  std::uint64_t offset_ = 0;    // bytes written so far
  std::uint32_t data_crc_ = 0;  // running CRC while in the data section
  bool in_data_section_ = true;

  std::vector<std::vector<std::uint8_t>> schema_records_;   // for the summary, by id - 1
  std::vector<std::vector<std::uint8_t>> channel_records_;  // by channel id
  std::vector<std::uint32_t> sequence_;                     // next sequence per channel
  std::vector<std::uint64_t> channel_counts_;

  std::vector<std::uint8_t> chunk_;  // uncompressed records of the open chunk
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>>
      chunk_index_;  // channel -> (time, offset)
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<ChunkIndex> chunk_indexes_;

  std::uint64_t message_count_ = 0, refused_messages_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
};

}  // namespace saflip::rt::log
