// The MCAP writer against the specification (https://mcap.dev/spec), byte by byte for small
// files written by hand, and through a small independent parser for the indexes.
#include "export/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace octosim::export_ {
namespace {

// Hand-encoded little-endian helpers, independent of the writer's put_*.
std::string le(std::uint64_t v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
  return s;
}
std::string str(const std::string& s) {
  return le(s.size(), 4) + s;
}

std::uint64_t rd(const std::string& b, std::size_t at, int n) {
  if (at + static_cast<std::size_t>(n) > b.size()) throw std::out_of_range("read past the end");
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

struct Written {
  std::string bytes;
  std::size_t pieces = 0;
};

McapWriter make_writer(Written& w, std::size_t chunk_size = std::size_t{1} << 20) {
  McapWriterOptions o;
  o.library = "octosim test";
  o.chunk_size = chunk_size;
  return McapWriter(o, [&w](std::string_view p) {
    w.bytes.append(p);
    ++w.pieces;
  });
}

TEST(Crc32Test, KnownVectors) {
  EXPECT_EQ(crc32(""), 0u);
  EXPECT_EQ(crc32("a"), 0xE8B7BE43u);
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

TEST(Crc32Test, ContinuesAcrossPieces) {
  const std::string a = "The quick brown fox ", b = "jumps over the lazy dog";
  EXPECT_EQ(crc32(b, crc32(a)), crc32(a + b));
}

TEST(McapWriterTest, StartsWithMagicAndHeaderByteExact) {
  Written w;
  auto writer = make_writer(w);
  const std::string expected =
      std::string("\x89MCAP0\r\n", 8) + '\x01' + le(4 + 0 + 4 + 12, 8) + str("") + str("octosim test");
  EXPECT_EQ(w.bytes, expected);  // written at once, before any message
}

TEST(McapWriterTest, MessageRecordInsideAChunkByteExact) {
  Written w;
  auto writer = make_writer(w);
  const std::size_t header_end = w.bytes.size();
  const auto sid = writer.add_schema("octosim.T", "jsonschema", "{}");
  const auto cid = writer.add_channel(sid, "/t", "json");
  writer.write_message(cid, 1'000'000'123, 1'000'000'456, R"({"a":1})");
  writer.finish();

  const std::string schema = std::string(1, '\x03') + le(2 + 4 + 9 + 4 + 10 + 4 + 2, 8) + le(1, 2) +
                             str("octosim.T") + str("jsonschema") + str("{}");
  const std::string channel = std::string(1, '\x04') + le(2 + 2 + 4 + 2 + 4 + 4 + 4, 8) + le(1, 2) +
                              le(1, 2) + str("/t") + str("json") + le(0, 4);
  const std::string message = std::string(1, '\x05') + le(2 + 4 + 8 + 8 + 7, 8) + le(1, 2) + le(0, 4) +
                              le(1'000'000'123, 8) + le(1'000'000'456, 8) + R"({"a":1})";
  const std::string records = schema + channel + message;
  const std::string chunk = std::string(1, '\x06') + le(8 + 8 + 8 + 4 + 4 + 8 + records.size(), 8) +
                            le(1'000'000'123, 8) + le(1'000'000'123, 8) + le(records.size(), 8) +
                            le(crc32(records), 4) + str("") + le(records.size(), 8) + records;
  ASSERT_GE(w.bytes.size(), header_end + chunk.size());
  EXPECT_EQ(w.bytes.substr(header_end, chunk.size()), chunk);

  // Then one MessageIndex: channel 1, one (log_time, offset of the message in the records).
  const std::string index = std::string(1, '\x07') + le(2 + 4 + 16, 8) + le(1, 2) + le(16, 4) +
                            le(1'000'000'123, 8) + le(schema.size() + channel.size(), 8);
  EXPECT_EQ(w.bytes.substr(header_end + chunk.size(), index.size()), index);

  // Then DataEnd with the CRC of everything before it.
  const std::size_t data_end = header_end + chunk.size() + index.size();
  EXPECT_EQ(static_cast<unsigned char>(w.bytes[data_end]), 0x0F);
  EXPECT_EQ(rd(w.bytes, data_end + 1, 8), 4u);
  EXPECT_EQ(rd(w.bytes, data_end + 9, 4), crc32(std::string_view(w.bytes).substr(0, data_end)));
}

// A parsed file: the footer, the summary's records by opcode.
struct Summary {
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::vector<std::pair<int, std::size_t>> records;  // opcode, offset of the record
};

Summary read_summary(const std::string& b) {
  Summary s;
  const std::size_t n = b.size();
  EXPECT_EQ(b.substr(n - 8), std::string(kMcapMagic));
  const std::size_t footer = n - 8 - (1 + 8 + 20);
  EXPECT_EQ(static_cast<unsigned char>(b[footer]), 0x02);
  s.summary_start = rd(b, footer + 9, 8);
  s.summary_offset_start = rd(b, footer + 17, 8);
  // The summary CRC: from summary_start through the footer's summary_offset_start.
  EXPECT_EQ(rd(b, footer + 25, 4),
            crc32(std::string_view(b).substr(s.summary_start, footer + 25 - s.summary_start)));
  for (std::size_t at = s.summary_start; at < footer;) {
    s.records.emplace_back(static_cast<unsigned char>(b[at]), at);
    at += 9 + rd(b, at + 1, 8);
  }
  return s;
}

TEST(McapWriterTest, ChunkIndexesPointAtChunksAndMessageIndexes) {
  Written w;
  auto writer = make_writer(w, 300);  // a chunk every few messages
  const auto sid = writer.add_schema("octosim.T", "jsonschema", "{}");
  const auto a = writer.add_channel(sid, "/a", "json");
  const auto b = writer.add_channel(sid, "/b", "json");
  const std::string payload(40, 'x');
  for (int i = 0; i < 50; ++i) {
    writer.write_message(a, 1000 + static_cast<std::uint64_t>(i), 1000 + static_cast<std::uint64_t>(i),
                         payload);
    if (i % 3 == 0) writer.write_message(b, 1000 + static_cast<std::uint64_t>(i), 0, payload);
  }
  writer.finish();
  ASSERT_GT(writer.statistics().chunk_count, 5u);
  EXPECT_GT(w.pieces, 10u);  // written as it goes, not in one piece at the end

  const Summary s = read_summary(w.bytes);
  std::size_t chunk_indexes = 0, message_count_from_indexes = 0;
  bool statistics_seen = false;
  for (const auto& [op, at] : s.records) {
    if (op == 0x0B) {
      statistics_seen = true;
      EXPECT_EQ(rd(w.bytes, at + 9, 8), 50u + 17u);  // message_count
      EXPECT_EQ(rd(w.bytes, at + 9 + 8, 2), 1u);     // schemas
      EXPECT_EQ(rd(w.bytes, at + 9 + 10, 4), 2u);    // channels
      EXPECT_EQ(rd(w.bytes, at + 9 + 22, 4), writer.statistics().chunk_count);
      EXPECT_EQ(rd(w.bytes, at + 9 + 26, 8), 1000u);  // message_start_time
      EXPECT_EQ(rd(w.bytes, at + 9 + 34, 8), 1049u);  // message_end_time
    }
    if (op != 0x08) continue;
    ++chunk_indexes;
    const std::size_t c = at + 9;
    const std::uint64_t start_time = rd(w.bytes, c, 8), end_time = rd(w.bytes, c + 8, 8);
    const std::uint64_t chunk_start = rd(w.bytes, c + 16, 8), chunk_length = rd(w.bytes, c + 24, 8);
    ASSERT_EQ(static_cast<unsigned char>(w.bytes[chunk_start]), 0x06);
    EXPECT_EQ(9 + rd(w.bytes, chunk_start + 1, 8), chunk_length);
    EXPECT_EQ(rd(w.bytes, chunk_start + 9, 8), start_time);
    EXPECT_EQ(rd(w.bytes, chunk_start + 17, 8), end_time);
    const std::uint64_t uncompressed_size = rd(w.bytes, chunk_start + 25, 8);
    const std::size_t records_at = chunk_start + 9 + 8 + 8 + 8 + 4 + 4 + 8;
    const std::string records = w.bytes.substr(records_at, uncompressed_size);
    EXPECT_EQ(rd(w.bytes, chunk_start + 33, 4), crc32(records));

    const std::uint32_t map_len = static_cast<std::uint32_t>(rd(w.bytes, c + 32, 4));
    std::uint64_t index_bytes = 0;
    for (std::size_t e = c + 36; e < c + 36 + map_len; e += 10) {
      const auto channel = rd(w.bytes, e, 2);
      const std::size_t mi = rd(w.bytes, e + 2, 8);
      ASSERT_EQ(static_cast<unsigned char>(w.bytes[mi]), 0x07);
      EXPECT_EQ(rd(w.bytes, mi + 9, 2), channel);
      index_bytes += 9 + rd(w.bytes, mi + 1, 8);
      const std::size_t entries = rd(w.bytes, mi + 11, 4) / 16;
      for (std::size_t k = 0; k < entries; ++k) {
        const std::uint64_t log_time = rd(w.bytes, mi + 15 + 16 * k, 8);
        const std::size_t off = rd(w.bytes, mi + 15 + 16 * k + 8, 8);
        ASSERT_EQ(static_cast<unsigned char>(records[off]), 0x05);  // a message record
        EXPECT_EQ(rd(records, off + 9, 2), channel);
        EXPECT_EQ(rd(records, off + 9 + 6, 8), log_time);
        EXPECT_GE(log_time, start_time);
        EXPECT_LE(log_time, end_time);
        ++message_count_from_indexes;
      }
    }
    EXPECT_EQ(rd(w.bytes, c + 36 + map_len, 8), index_bytes);  // message_index_length
  }
  EXPECT_TRUE(statistics_seen);
  EXPECT_EQ(chunk_indexes, writer.statistics().chunk_count);
  EXPECT_EQ(message_count_from_indexes, 67u);

  // The summary offsets name each group of the summary, where it starts and its length.
  for (std::size_t at = s.summary_offset_start; at < w.bytes.size() - 8 - 29;) {
    ASSERT_EQ(static_cast<unsigned char>(w.bytes[at]), 0x0E);
    const auto op = static_cast<unsigned char>(w.bytes[at + 9]);
    const std::size_t start = rd(w.bytes, at + 10, 8);
    EXPECT_EQ(static_cast<unsigned char>(w.bytes[start]), op);
    at += 9 + rd(w.bytes, at + 1, 8);
  }
}

TEST(McapWriterTest, RefusesUnknownChannelAndWritesAfterFinish) {
  Written w;
  auto writer = make_writer(w);
  EXPECT_THROW(writer.write_message(7, 0, 0, "{}"), std::invalid_argument);
  EXPECT_THROW(writer.add_channel(3, "/x", "json"), std::invalid_argument);
  writer.finish();
  EXPECT_THROW(writer.write_message(1, 0, 0, "{}"), std::logic_error);
}

TEST(McapWriterTest, ZstdOnlyWhenBuiltWithIt) {
  Written w;
  McapWriterOptions o;
  o.compression = McapCompression::zstd;
  if (!zstd_available()) {
    EXPECT_THROW(McapWriter(o, [](std::string_view) {}), std::invalid_argument);
    return;
  }
  auto write = [](McapWriterOptions opts, Written& out) {
    McapWriter writer(opts, [&out](std::string_view p) { out.bytes.append(p); });
    const auto cid = writer.add_channel(writer.add_schema("s", "jsonschema", "{}"), "/a", "json");
    for (int i = 0; i < 1000; ++i)
      writer.write_message(cid, static_cast<std::uint64_t>(i), 0, R"({"same":"text"})");
    writer.finish();
  };
  Written plain;
  write(o, w);
  write(McapWriterOptions{}, plain);
  // 1000 records of 46 bytes shrink to little; the message index (16 bytes a message) stays.
  EXPECT_LT(w.bytes.size() + 40000, plain.bytes.size());
  const Summary s = read_summary(w.bytes);
  for (const auto& [op, at] : s.records)
    if (op == 0x08) {
      const std::size_t chunk_start = rd(w.bytes, at + 9 + 16, 8);
      EXPECT_EQ(w.bytes.substr(chunk_start + 9 + 28, 8), str("zstd"));
    }
}

}  // namespace
}  // namespace octosim::export_
