#include "export/mcap_writer.hpp"

#include <array>
#include <stdexcept>

#ifdef OCTOSIM_HAVE_ZSTD
#include <zstd.h>
#endif

namespace octosim::export_ {

namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

std::string compression_name(McapCompression c) {
  return c == McapCompression::zstd ? "zstd" : "";
}

std::string compress_zstd([[maybe_unused]] std::string_view in, [[maybe_unused]] int level) {
#ifdef OCTOSIM_HAVE_ZSTD
  std::string out(ZSTD_compressBound(in.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), level);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
#else
  throw std::logic_error("zstd is not in this build");
#endif
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  std::uint32_t c = ~crc;
  for (unsigned char b : bytes) c = kCrcTable[(c ^ b) & 0xFFu] ^ (c >> 8);
  return ~c;
}

bool zstd_available() {
#ifdef OCTOSIM_HAVE_ZSTD
  return true;
#else
  return false;
#endif
}

void put_u8(std::string& out, std::uint8_t v) {
  out += static_cast<char>(v);
}
void put_u16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put_string(std::string& out, std::string_view s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}

std::string make_record(Opcode op, std::string_view content) {
  std::string r;
  r.reserve(9 + content.size());
  put_u8(r, static_cast<std::uint8_t>(op));
  put_u64(r, content.size());
  r.append(content);
  return r;
}

McapWriter::McapWriter(McapWriterOptions options, ByteSink sink)
    : options_(std::move(options)), sink_(std::move(sink)) {
  if (options_.compression == McapCompression::zstd && !zstd_available())
    throw std::invalid_argument("zstd compression: this build has no libzstd");
  if (options_.chunk_size == 0) throw std::invalid_argument("chunk_size must be > 0");
  emit(kMcapMagic);
  std::string header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  emit(make_record(Opcode::header, header));
  chunk_.reserve(options_.chunk_size + 64 * 1024);
}

void McapWriter::emit(std::string_view bytes) {
  crc_ = crc32(bytes, crc_);
  offset_ += bytes.size();
  sink_(bytes);
}

void McapWriter::check_open() const {
  if (finished_) throw std::logic_error("McapWriter: written after finish()");
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  check_open();
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::string c;
  put_u16(c, id);
  put_string(c, name);
  put_string(c, encoding);
  put_string(c, data);  // data: u32 length-prefixed bytes
  schemas_.push_back({make_record(Opcode::schema, c)});
  chunk_ += schemas_.back().bytes;
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  check_open();
  if (schema_id > schemas_.size()) throw std::invalid_argument("add_channel: unknown schema id");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  std::string c;
  put_u16(c, id);
  put_u16(c, schema_id);
  put_string(c, topic);
  put_string(c, message_encoding);
  std::string map;
  for (const auto& [k, v] : metadata) {
    put_string(map, k);
    put_string(map, v);
  }
  put_string(c, map);  // a map: its u32 byte length, then the entries
  channels_.push_back({make_record(Opcode::channel, c)});
  chunk_ += channels_.back().bytes;
  sequence_[id] = 0;
  stats_.channel_message_counts[id] = 0;
  return id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                               std::string_view data) {
  check_open();
  auto seq = sequence_.find(channel_id);
  if (seq == sequence_.end()) throw std::invalid_argument("write_message: unknown channel id");
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  put_u8(chunk_, static_cast<std::uint8_t>(Opcode::message));
  put_u64(chunk_, 2 + 4 + 8 + 8 + data.size());
  put_u16(chunk_, channel_id);
  put_u32(chunk_, seq->second++);
  put_u64(chunk_, log_time);
  put_u64(chunk_, publish_time);
  chunk_.append(data);

  if (!chunk_has_messages_ || log_time < chunk_start_time_) chunk_start_time_ = log_time;
  if (!chunk_has_messages_ || log_time > chunk_end_time_) chunk_end_time_ = log_time;
  chunk_has_messages_ = true;
  if (stats_.message_count == 0 || log_time < stats_.message_start_time) stats_.message_start_time = log_time;
  if (stats_.message_count == 0 || log_time > stats_.message_end_time) stats_.message_end_time = log_time;
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  check_open();
  if (chunk_.empty()) return;
  const std::string compressed = options_.compression == McapCompression::zstd
                                     ? compress_zstd(chunk_, options_.zstd_level)
                                     : std::string();
  const std::string_view records = options_.compression == McapCompression::zstd ? compressed : chunk_;

  ChunkIndexEntry e{};
  e.start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  e.end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  e.chunk_start = offset_;
  e.uncompressed_size = chunk_.size();
  e.compressed_size = records.size();

  std::string head;  // the chunk record up to its records
  const std::string comp = compression_name(options_.compression);
  const std::uint64_t content_length = 8 + 8 + 8 + 4 + 4 + comp.size() + 8 + records.size();
  put_u8(head, static_cast<std::uint8_t>(Opcode::chunk));
  put_u64(head, content_length);
  put_u64(head, e.start_time);
  put_u64(head, e.end_time);
  put_u64(head, chunk_.size());
  put_u32(head, crc32(chunk_));
  put_string(head, comp);
  put_u64(head, records.size());  // the records: a u64 length, then the bytes
  emit(head);
  emit(records);
  e.chunk_length = offset_ - e.chunk_start;

  // One MessageIndex per channel with messages in the chunk, in channel order.
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string c;
    put_u16(c, channel);
    put_u32(c, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      put_u64(c, t);
      put_u64(c, off);
    }
    e.index_offsets[channel] = offset_;
    emit(make_record(Opcode::message_index, c));
  }
  e.index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(e));
  ++stats_.chunk_count;

  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::finish() {
  check_open();
  flush_chunk();
  {
    std::string c;
    put_u32(c, crc_);  // every byte from the leading magic up to here
    const std::string rec = make_record(Opcode::data_end, c);
    offset_ += rec.size();
    sink_(rec);
  }

  // The summary, group by group; its CRC runs from here through the footer's offsets.
  crc_ = 0;
  const std::uint64_t summary_start = offset_;
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& write) {
    const std::uint64_t start = offset_;
    write();
    if (offset_ > start) groups.push_back({op, start, offset_ - start});
  };
  group(Opcode::schema, [&] {
    for (const auto& s : schemas_) emit(s.bytes);
  });
  group(Opcode::channel, [&] {
    for (const auto& ch : channels_) emit(ch.bytes);
  });
  group(Opcode::statistics, [&] {
    std::string c;
    put_u64(c, stats_.message_count);
    put_u16(c, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(c, static_cast<std::uint32_t>(channels_.size()));
    put_u32(c, 0);  // attachments
    put_u32(c, 0);  // metadata
    put_u32(c, stats_.chunk_count);
    put_u64(c, stats_.message_start_time);
    put_u64(c, stats_.message_end_time);
    put_u32(c, static_cast<std::uint32_t>(stats_.channel_message_counts.size() * 10));
    for (const auto& [ch, n] : stats_.channel_message_counts) {
      put_u16(c, ch);
      put_u64(c, n);
    }
    emit(make_record(Opcode::statistics, c));
  });
  group(Opcode::chunk_index, [&] {
    const std::string comp = compression_name(options_.compression);
    for (const auto& e : chunk_indexes_) {
      std::string c;
      put_u64(c, e.start_time);
      put_u64(c, e.end_time);
      put_u64(c, e.chunk_start);
      put_u64(c, e.chunk_length);
      put_u32(c, static_cast<std::uint32_t>(e.index_offsets.size() * 10));
      for (const auto& [ch, off] : e.index_offsets) {
        put_u16(c, ch);
        put_u64(c, off);
      }
      put_u64(c, e.index_length);
      put_string(c, comp);
      put_u64(c, e.compressed_size);
      put_u64(c, e.uncompressed_size);
      emit(make_record(Opcode::chunk_index, c));
    }
  });

  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    std::string c;
    put_u8(c, static_cast<std::uint8_t>(g.op));
    put_u64(c, g.start);
    put_u64(c, g.length);
    emit(make_record(Opcode::summary_offset, c));
  }

  std::string footer;
  put_u8(footer, static_cast<std::uint8_t>(Opcode::footer));
  put_u64(footer, 8 + 8 + 4);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  const std::uint32_t summary_crc = crc32(footer, crc_);
  put_u32(footer, summary_crc);
  footer.append(kMcapMagic);
  offset_ += footer.size();
  sink_(footer);
  finished_ = true;
}

}  // namespace octosim::export_
