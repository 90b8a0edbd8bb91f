#include "wbl/sim/run/mcap_writer.hpp"

#include <algorithm>

#include "wbl/model/crc32.hpp"

namespace wbl::sim::run::mcap {
namespace {

// Record opcodes (MCAP specification, "Records").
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
constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Little-endian serialization (specification, "Serialization").
void put_u8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
void put_le(std::string& b, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void put_u16(std::string& b, std::uint16_t v) { put_le(b, v, 2); }
void put_u32(std::string& b, std::uint32_t v) { put_le(b, v, 4); }
void put_u64(std::string& b, std::uint64_t v) { put_le(b, v, 8); }
/// String and uint32-length-prefixed Bytes.
void put_str(std::string& b, std::string_view s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}
/// <opcode><uint64 content length><content>
std::string record(Op op, const std::string& content) {
  std::string r;
  r.reserve(content.size() + 9);
  put_u8(r, op);
  put_u64(r, content.size());
  r += content;
  return r;
}
std::uint32_t crc(const std::string& b, std::uint32_t running) {
  return model::crc32(reinterpret_cast<const std::uint8_t*>(b.data()), b.size(), running);
}

}  // namespace

Writer::~Writer() {
  if (file_ != nullptr) std::fclose(file_);
}

bool Writer::open(const std::string& path, std::string_view profile, std::string_view library, std::string* error) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    if (error) *error = path + ": cannot open for writing";
    return false;
  }
  path_ = path;
  std::string header;
  put_str(header, profile);
  put_str(header, library);
  emit(std::string(kMagic, sizeof kMagic) + record(kHeader, header));
  return true;
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, std::string(name), std::string(encoding), std::string(data)});
  std::string c;
  put_u16(c, id);
  put_str(c, name);
  put_str(c, encoding);
  put_str(c, data);
  emit(record(kSchema, c));
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const Metadata& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, std::string(topic), std::string(message_encoding), metadata, 0});
  chunk_messages_.resize(channels_.size() + 1);
  std::string c, map;
  put_u16(c, id);
  put_u16(c, schema_id);
  put_str(c, topic);
  put_str(c, message_encoding);
  for (const auto& [k, v] : metadata) {
    put_str(map, k);
    put_str(map, v);
  }
  put_str(c, map);  // Map<string, string>: uint32 byte length + entries
  emit(record(kChannel, c));
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t time_ns, std::string_view data) {
  if (channel_id == 0 || channel_id > channels_.size()) return;
  if (chunk_.empty()) chunk_start_ = chunk_end_ = time_ns;
  chunk_start_ = std::min(chunk_start_, time_ns);
  chunk_end_ = std::max(chunk_end_, time_ns);
  chunk_messages_[channel_id].emplace_back(time_ns, chunk_.size());
  std::string c;
  c.reserve(22 + data.size());
  put_u16(c, channel_id);
  put_u32(c, static_cast<std::uint32_t>(channels_[channel_id - 1].messages));  // sequence: per-channel counter
  put_u64(c, time_ns);  // log_time
  put_u64(c, time_ns);  // publish_time
  c.append(data);
  chunk_ += record(kMessage, c);
  ++channels_[channel_id - 1].messages;
  if (message_count_ == 0) first_time_ = last_time_ = time_ns;
  first_time_ = std::min(first_time_, time_ns);
  last_time_ = std::max(last_time_, time_ns);
  ++message_count_;
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ix{};
  ix.start_time = chunk_start_;
  ix.end_time = chunk_end_;
  ix.offset = position_;
  ix.records_size = chunk_.size();
  std::string c;
  c.reserve(chunk_.size() + 40);
  put_u64(c, chunk_start_);
  put_u64(c, chunk_end_);
  put_u64(c, chunk_.size());    // uncompressed_size
  put_u32(c, crc(chunk_, 0));   // uncompressed_crc
  put_str(c, "");               // compression: none
  put_u64(c, chunk_.size());    // records: uint64 length-prefixed
  c += chunk_;
  const std::string rec = record(kChunk, c);
  ix.length = rec.size();
  emit(rec);
  const std::uint64_t index_start = position_;
  for (std::uint16_t ch = 1; ch < chunk_messages_.size(); ++ch) {
    auto& msgs = chunk_messages_[ch];
    if (msgs.empty()) continue;
    std::string m, arr;
    put_u16(m, ch);
    for (const auto& [t, off] : msgs) {
      put_u64(arr, t);
      put_u64(arr, off);
    }
    put_str(m, arr);  // Array<Tuple<Timestamp, uint64>>: uint32 byte length + elements
    ix.index_offsets.emplace_back(ch, position_);
    emit(record(kMessageIndex, m));
    msgs.clear();
  }
  ix.index_length = position_ - index_start;
  chunk_indexes_.push_back(std::move(ix));
  chunk_.clear();
}

void Writer::emit(const std::string& bytes) {
  if (file_ == nullptr) return;
  crc_ = crc(bytes, crc_);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) io_error_ = true;
  position_ += bytes.size();
}

bool Writer::close(std::string* error) {
  if (file_ == nullptr) {
    if (error) *error = "mcap: file not open";
    return false;
  }
  flush_chunk();
  // Data End: CRC of everything from the leading magic up to here.
  std::string de;
  put_u32(de, crc_);
  emit(record(kDataEnd, de));

  // Summary: each group of one opcode, with its offset for the Summary Offset section.
  crc_ = 0;
  const std::uint64_t summary_start = position_;
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Op op, const std::vector<std::string>& records) {
    const std::uint64_t start = position_;
    for (const auto& r : records) emit(r);
    if (position_ > start) groups.push_back({op, start, position_ - start});
  };
  std::vector<std::string> recs;
  for (const auto& s : schemas_) {
    std::string c;
    put_u16(c, s.id);
    put_str(c, s.name);
    put_str(c, s.encoding);
    put_str(c, s.data);
    recs.push_back(record(kSchema, c));
  }
  group(kSchema, recs);
  recs.clear();
  for (const auto& ch : channels_) {
    std::string c, map;
    put_u16(c, ch.id);
    put_u16(c, ch.schema_id);
    put_str(c, ch.topic);
    put_str(c, ch.encoding);
    for (const auto& [k, v] : ch.metadata) {
      put_str(map, k);
      put_str(map, v);
    }
    put_str(c, map);
    recs.push_back(record(kChannel, c));
  }
  group(kChannel, recs);
  recs.clear();
  {
    std::string c, counts;
    put_u64(c, message_count_);
    put_u16(c, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(c, static_cast<std::uint32_t>(channels_.size()));
    put_u32(c, 0);  // attachments
    put_u32(c, 0);  // metadata
    put_u32(c, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put_u64(c, first_time_);
    put_u64(c, last_time_);
    for (const auto& ch : channels_) {
      put_u16(counts, ch.id);
      put_u64(counts, ch.messages);
    }
    put_str(c, counts);  // Map<uint16, uint64>
    recs.push_back(record(kStatistics, c));
  }
  group(kStatistics, recs);
  recs.clear();
  for (const auto& ix : chunk_indexes_) {
    std::string c, map;
    put_u64(c, ix.start_time);
    put_u64(c, ix.end_time);
    put_u64(c, ix.offset);
    put_u64(c, ix.length);
    for (const auto& [ch, off] : ix.index_offsets) {
      put_u16(map, ch);
      put_u64(map, off);
    }
    put_str(c, map);  // Map<uint16, uint64>
    put_u64(c, ix.index_length);
    put_str(c, "");   // compression
    put_u64(c, ix.records_size);  // compressed_size
    put_u64(c, ix.records_size);  // uncompressed_size
    recs.push_back(record(kChunkIndex, c));
  }
  group(kChunkIndex, recs);
  const std::uint64_t summary_offset_start = position_;
  for (const auto& g : groups) {
    std::string c;
    put_u8(c, g.op);
    put_u64(c, g.start);
    put_u64(c, g.length);
    emit(record(kSummaryOffset, c));
  }
  // Footer: the summary CRC runs from the summary start through the footer's summary_offset_start field.
  std::string footer;
  put_u8(footer, kFooter);
  put_u64(footer, 20);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  const std::uint32_t summary_crc = crc(footer, crc_);
  put_u32(footer, summary_crc);
  emit(footer + std::string(kMagic, sizeof kMagic));

  const bool good = !io_error_ && std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!good || !closed) {
    if (error) *error = path_ + ": write failed";
    return false;
  }
  return true;
}

}  // namespace wbl::sim::run::mcap
