// The MCAP writer's framing (MCAP specification: records <opcode u8><length u64><content>, little-endian), read back
// by hand on a small file with tiny chunks: magic at both ends, the data section's records up to Data End with every
// message inside a chunk followed by its message indexes, and the summary the footer points at (schemas, channels,
// statistics, one chunk index per chunk, summary offsets) with its CRC. The full files of a run are read by the
// official reader (mcap_reader_test.js).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "wbl/model/crc32.hpp"
#include "wbl/sim/run/mcap_writer.hpp"

namespace {

using wbl::sim::run::mcap::Writer;

std::uint64_t le(const std::string& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(i)));
  return v;
}

struct Record {
  int op;
  std::size_t content, length;  ///< content offset, content length
};

/// The records in [begin, end), each checked to lie inside it.
std::vector<Record> records(const std::string& b, std::size_t begin, std::size_t end) {
  std::vector<Record> out;
  std::size_t at = begin;
  while (at < end) {
    EXPECT_LE(at + 9, end);
    if (at + 9 > end) break;
    const std::size_t len = le(b, at + 1, 8);
    EXPECT_LE(at + 9 + len, end) << "record at " << at;
    if (at + 9 + len > end) break;
    out.push_back({static_cast<unsigned char>(b[at]), at + 9, len});
    at += 9 + len;
  }
  return out;
}

TEST(McapWriter, DataSectionAndSummaryAreFramedAsTheSpecificationSays) {
  const auto path = (std::filesystem::temp_directory_path() / "wbl_mcap_writer_test.mcap").string();
  std::mt19937 rng(20240612);
  Writer w(64);  // tiny chunks: several per file
  std::string error;
  ASSERT_TRUE(w.open(path, "", "test", &error)) << error;
  const auto s = w.add_schema("s", "jsonschema", "{\"type\":\"object\"}");
  const auto a = w.add_channel(s, "/a", "json", {{"k", "v"}});
  const auto c = w.add_channel(s, "/c", "json");
  std::map<int, int> sent;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    const auto ch = rng() % 3 == 0 ? c : a;
    w.write(ch, 1000000ull * static_cast<unsigned>(i), "{\"i\":" + std::to_string(i) + "}");
    ++sent[ch];
  }
  ASSERT_TRUE(w.close(&error)) << error;
  std::ifstream f(path, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);

  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(b.size(), 2 * magic.size() + 29);
  EXPECT_EQ(b.substr(0, 8), magic);
  EXPECT_EQ(b.substr(b.size() - 8), magic);
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], '\x02');
  EXPECT_EQ(le(b, footer + 1, 8), 20u);
  const std::size_t summary = le(b, footer + 9, 8), offsets = le(b, footer + 17, 8);
  ASSERT_LT(summary, offsets);
  ASSERT_LT(offsets, footer);
  EXPECT_EQ(le(b, footer + 25, 4),
            wbl::model::crc32(reinterpret_cast<const std::uint8_t*>(b.data()) + summary, footer + 25 - summary));

  // Data section: header first, Data End last (with the CRC of everything before it), messages only in chunks.
  const auto data = records(b, 8, summary);
  ASSERT_GE(data.size(), 3u);
  EXPECT_EQ(data.front().op, 0x01);
  ASSERT_EQ(data.back().op, 0x0F);
  EXPECT_EQ(le(b, data.back().content, 4),
            wbl::model::crc32(reinterpret_cast<const std::uint8_t*>(b.data()), data.back().content - 9));
  int chunks = 0, in_chunks = 0;
  std::map<int, int> received;
  for (std::size_t k = 0; k < data.size(); ++k) {
    EXPECT_NE(data[k].op, 0x05) << "message outside a chunk";
    if (data[k].op != 0x06) continue;
    ++chunks;
    const std::size_t records_at = data[k].content + 8 + 8 + 8 + 4 + 4;  // times, size, crc, compression ""
    EXPECT_EQ(le(b, data[k].content + 28, 4), 0u) << "uncompressed";
    const std::size_t size = le(b, records_at, 8);
    EXPECT_EQ(le(b, data[k].content + 24, 4),
              wbl::model::crc32(reinterpret_cast<const std::uint8_t*>(b.data()) + records_at + 8, size));
    std::map<int, int> here;
    for (const Record& r : records(b, records_at + 8, records_at + 8 + size)) {
      EXPECT_EQ(r.op, 0x05);
      ++here[static_cast<int>(le(b, r.content, 2))];
      ++in_chunks;
    }
    std::size_t next = k + 1;  // one message index per channel of this chunk, right after it
    for (; next < data.size() && data[next].op == 0x07; ++next) {
      const int ch = static_cast<int>(le(b, data[next].content, 2));
      EXPECT_EQ(le(b, data[next].content + 2, 4), 16u * static_cast<unsigned>(here[ch])) << "index of channel " << ch;
      received[ch] += here[ch];
    }
    EXPECT_EQ(next - k - 1, here.size());
  }
  EXPECT_GT(chunks, 3);
  EXPECT_EQ(in_chunks, n);
  EXPECT_EQ(received, sent);

  // Summary: grouped by opcode, one chunk index per chunk, statistics; the summary offsets name each group.
  std::map<int, int> groups;
  for (const Record& r : records(b, summary, offsets)) {
    ++groups[r.op];
    if (r.op == 0x0B) {
      EXPECT_EQ(le(b, r.content, 8), static_cast<unsigned>(n));  // message_count
    }
  }
  EXPECT_EQ(groups[0x03], 1);
  EXPECT_EQ(groups[0x04], 2);
  EXPECT_EQ(groups[0x0B], 1);
  EXPECT_EQ(groups[0x08], chunks);
  int offset_records = 0;
  for (const Record& r : records(b, offsets, footer)) {
    EXPECT_EQ(r.op, 0x0E);
    const std::size_t start = le(b, r.content + 1, 8), length = le(b, r.content + 9, 8);
    for (const Record& g : records(b, start, start + length)) {
      EXPECT_EQ(g.op, static_cast<unsigned char>(b[r.content]));
    }
    ++offset_records;
  }
  EXPECT_EQ(offset_records, 4);
}

TEST(McapWriter, RefusesAPathItCannotCreate) {
  Writer w;
  std::string error;
  EXPECT_FALSE(w.open("/nonexistent-folder-wbl/x.mcap", "", "test", &error));
  EXPECT_NE(error.find("/nonexistent-folder-wbl/x.mcap"), std::string::npos) << error;
  EXPECT_FALSE(w.close(&error));
}

}  // namespace
