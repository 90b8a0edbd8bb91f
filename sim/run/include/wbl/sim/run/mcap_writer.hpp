#pragma once
/// @file mcap_writer.hpp
/// A small writer of MCAP files (the log container that Foxglove and PlotJuggler open; format: the MCAP
/// specification, major version 0, mcap.dev/spec). What it writes:
///   magic, Header, Schema and Channel records (data section, before any message), the messages in uncompressed
///   Chunks of about `chunk_bytes` each, every Chunk followed by one Message Index per channel in it, Data End (CRC
///   of the data section), then the summary: Schemas, Channels, Statistics, Chunk Indexes, one Summary Offset per
///   group, and the Footer (summary CRC) and magic.
/// So a reader can seek by time without scanning the file. All CRCs are CRC-32 (the zlib one, wbl::model::crc32).
/// Integers are little-endian; times are nanoseconds (this project: since the start of the run).
/// Host code: it allocates (the chunk buffer and the indexes); every record is written through one buffered FILE.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wbl::sim::run::mcap {

using Metadata = std::vector<std::pair<std::string, std::string>>;

class Writer {
 public:
  explicit Writer(std::size_t chunk_bytes = std::size_t{1} << 20) : chunk_bytes_(chunk_bytes) {}
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Creates `path` and writes the magic and the Header record. false + *error if the file cannot be created.
  [[nodiscard]] bool open(const std::string& path, std::string_view profile, std::string_view library,
                          std::string* error);
  /// Registers a schema (ids from 1) and writes its record. Call before the first message.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Registers a channel (ids from 1) on `schema_id` (0 = none) and writes its record. Call before the first message.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const Metadata& metadata = {});
  /// One message; log_time = publish_time = `time_ns`. Messages are expected in time order.
  void write(std::uint16_t channel_id, std::uint64_t time_ns, std::string_view data);
  /// Writes the last chunk, Data End, the summary and the footer, and closes the file. false + *error on I/O failure
  /// (also of any earlier write).
  [[nodiscard]] bool close(std::string* error);

  [[nodiscard]] std::uint64_t message_count() const noexcept { return message_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    Metadata metadata;
    std::uint64_t messages = 0;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, records_size;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;  ///< channel -> Message Index offset
  };

  /// Appends to the file (and the running data-section or summary CRC, whichever section is open).
  void emit(const std::string& bytes);
  void flush_chunk();

  std::size_t chunk_bytes_;
  std::FILE* file_ = nullptr;
  std::string path_;
  bool io_error_ = false;
  std::uint64_t position_ = 0;  ///< bytes written so far
  std::uint32_t crc_ = 0;       ///< running CRC of the section being written
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;  ///< per channel: time, offset
  // Statistics.
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

}  // namespace wbl::sim::run::mcap
