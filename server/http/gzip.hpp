#pragma once
/// Streaming gzip (RFC 1952) with zlib, for bodies sent as `Content-Encoding: gzip`: text goes
/// in piece by piece, compressed bytes come out as they are ready, so a large body is never
/// whole in memory. Also what a client's Accept-Encoding allows.

#include <memory>
#include <string>
#include <string_view>

namespace octosim::http {

class GzipEncoder {
 public:
  /// level: zlib's 1 (fast) .. 9 (small); 6 is zlib's default. Throws std::runtime_error when
  /// zlib cannot start.
  explicit GzipEncoder(int level = 6);
  ~GzipEncoder();
  GzipEncoder(const GzipEncoder&) = delete;
  GzipEncoder& operator=(const GzipEncoder&) = delete;

  /// Compresses `in`; appends to `out` whatever compressed bytes are ready (possibly none).
  void write(std::string_view in, std::string& out);
  /// Ends the stream (trailer with CRC-32 and length) into `out`. Nothing may be written after.
  void finish(std::string& out);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Whether an Accept-Encoding header value accepts gzip (a "gzip" or "x-gzip" or "*" coding
/// without q=0).
bool accepts_gzip(std::string_view accept_encoding);

/// Decompresses a whole gzip stream (for tests); throws std::runtime_error on bad data.
std::string gunzip(std::string_view in);

}  // namespace octosim::http
