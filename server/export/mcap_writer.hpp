#pragma once
/// An MCAP writer of our own, from the specification at https://mcap.dev/spec (format version 0,
/// "\x89MCAP0\r\n"). The file it writes:
///
///   Magic, Header(profile, library)
///   Chunk(Schema, Channel, Message...) MessageIndex(per channel)  ...repeated...
///   DataEnd(data_section_crc)
///   Summary: Schema..., Channel..., Statistics, ChunkIndex...
///   SummaryOffset (one per group of the summary)
///   Footer(summary_start, summary_offset_start, summary_crc), Magic
///
/// Every record is <opcode u8><content length u64><content>; integers little-endian, strings and
/// byte arrays prefixed by a u32 length (a chunk's records by a u64), maps and arrays by their
/// u32 byte length. CRCs are CRC-32 (ISO-HDLC, as zlib's): of each chunk's uncompressed records,
/// of the data section (from the leading magic up to DataEnd), and of the summary (from its
/// start through the footer's summary_offset_start).
///
/// The file goes to a sink, piece by piece, as it is written: messages are buffered in the
/// current chunk only, and the chunk is written once it holds chunk_size bytes of records, so a
/// writer holds about one chunk (plus one small index entry per chunk) whatever the file's size.
/// Schemas and channels must be added before the first message that uses them.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace octosim::export_ {  // `export` is a keyword

/// CRC-32 (polynomial 0xEDB88320 reflected, initial and final XOR 0xFFFFFFFF), continued from
/// `crc` (the CRC of the bytes before): crc32(b, crc32(a)) == crc32(a + b).
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

enum class McapCompression { none, zstd };
/// Whether this build has zstd (libzstd): McapCompression::zstd is refused without it.
bool zstd_available();
/// The chunk compression a download gets when it asks for none in particular.
inline McapCompression default_compression() {
  return zstd_available() ? McapCompression::zstd : McapCompression::none;
}

/// MCAP record opcodes (the specification's table).
enum class Opcode : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  statistics = 0x0B,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

inline constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};

struct McapWriterOptions {
  std::string profile;  // "" (no profile) or e.g. "foxglove"
  std::string library;  // who wrote the file: "octosim <version>"
  McapCompression compression = McapCompression::none;
  std::size_t chunk_size = std::size_t{1} << 20;  // uncompressed record bytes that end a chunk
  int zstd_level = 3;
};

/// Receives the file in order, one piece at a time.
using ByteSink = std::function<void(std::string_view bytes)>;

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

class McapWriter {
 public:
  /// Writes the magic and the Header at once. Throws std::invalid_argument when zstd is asked
  /// for and this build has none, or chunk_size is 0.
  McapWriter(McapWriterOptions options, ByteSink sink);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Ids count from 1 (schema id 0 means "no schema").
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// Times in nanoseconds. The sequence number counts the channel's messages from 0.
  void write_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                     std::string_view data);
  /// Writes the current chunk (if it holds anything) and its message indexes.
  void flush_chunk();
  /// Flushes, then writes DataEnd, the summary, the summary offsets, the footer and the magic.
  /// Nothing may be written after it.
  void finish();

  std::uint64_t bytes_written() const { return offset_; }
  const McapStatistics& statistics() const { return stats_; }
  bool finished() const { return finished_; }

 private:
  struct Record {  // a schema or channel record, kept for the summary
    std::string bytes;
  };
  struct ChunkIndexEntry {
    std::uint64_t start_time, end_time, chunk_start, chunk_length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, compressed_size, uncompressed_size;
  };

  void emit(std::string_view bytes);  // to the sink, counting the offset and the running CRC
  void check_open() const;

  McapWriterOptions options_;
  ByteSink sink_;
  std::uint64_t offset_ = 0;
  std::uint32_t crc_ = 0;  // of the data section, then of the summary
  bool finished_ = false;

  std::vector<Record> schemas_, channels_;
  std::map<std::uint16_t, std::uint32_t> sequence_;  // next sequence number per channel

  // The open chunk: its records, and per channel (log_time, offset in the records).
  std::string chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;

  std::vector<ChunkIndexEntry> chunk_indexes_;
  McapStatistics stats_;
};

/// Appends the little-endian bytes of v (the record encoding's integers).
void put_u8(std::string& out, std::uint8_t v);
void put_u16(std::string& out, std::uint16_t v);
void put_u32(std::string& out, std::uint32_t v);
void put_u64(std::string& out, std::uint64_t v);
/// A u32 length, then the bytes.
void put_string(std::string& out, std::string_view s);
/// <opcode><u64 length of content><content>.
std::string make_record(Opcode op, std::string_view content);

}  // namespace octosim::export_
