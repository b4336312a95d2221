#include "http/gzip.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace octosim::http {

namespace {
constexpr int kGzipWindow = 15 + 16;  // 32 KiB window, gzip wrapper (zlib's convention)
constexpr std::size_t kOutStep = 64 * 1024;
}  // namespace

struct GzipEncoder::State {
  z_stream z{};
  bool finished = false;
};

GzipEncoder::GzipEncoder(int level) : state_(std::make_unique<State>()) {
  if (deflateInit2(&state_->z, level, Z_DEFLATED, kGzipWindow, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("gzip: zlib could not start");
}

GzipEncoder::~GzipEncoder() {
  deflateEnd(&state_->z);
}

namespace {
void pump(z_stream& z, std::string& out, int flush) {
  for (;;) {
    const std::size_t before = out.size();
    out.resize(before + kOutStep);
    z.next_out = reinterpret_cast<Bytef*>(out.data() + before);
    z.avail_out = static_cast<uInt>(kOutStep);
    const int rc = deflate(&z, flush);
    out.resize(before + (kOutStep - z.avail_out));
    if (rc == Z_STREAM_ERROR) throw std::runtime_error("gzip: deflate failed");
    if (flush == Z_FINISH ? rc == Z_STREAM_END : (z.avail_in == 0 && z.avail_out != 0)) return;
  }
}
}  // namespace

void GzipEncoder::write(std::string_view in, std::string& out) {
  if (state_->finished) throw std::logic_error("gzip: write after finish");
  z_stream& z = state_->z;
  while (!in.empty()) {
    const std::size_t n = std::min<std::size_t>(in.size(), 1u << 30);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    z.avail_in = static_cast<uInt>(n);
    pump(z, out, Z_NO_FLUSH);
    in.remove_prefix(n);
  }
}

void GzipEncoder::finish(std::string& out) {
  if (state_->finished) return;
  state_->z.next_in = nullptr;
  state_->z.avail_in = 0;
  pump(state_->z, out, Z_FINISH);
  state_->finished = true;
}

bool accepts_gzip(std::string_view header) {
  // Codings separated by commas, each optionally ";q=..." (RFC 9110 §12.5.3).
  while (!header.empty()) {
    const auto comma = header.find(',');
    std::string_view item = header.substr(0, comma);
    header = comma == std::string_view::npos ? std::string_view() : header.substr(comma + 1);
    const auto semi = item.find(';');
    std::string_view coding = item.substr(0, semi);
    std::string_view params = semi == std::string_view::npos ? std::string_view() : item.substr(semi + 1);
    auto trim = [](std::string_view s) {
      while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
      while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
      return s;
    };
    coding = trim(coding);
    std::string lower(coding);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower != "gzip" && lower != "x-gzip" && lower != "*") continue;
    params = trim(params);
    if (params.starts_with("q=") || params.starts_with("Q=")) {
      const std::string_view q = trim(params.substr(2));
      // q=0, q=0.0, q=0.000 refuse; anything else accepts.
      if (!q.empty() && q.find_first_not_of("0.") == std::string_view::npos) continue;
    }
    return true;
  }
  return false;
}

std::string gunzip(std::string_view in) {
  z_stream z{};
  if (inflateInit2(&z, kGzipWindow) != Z_OK) throw std::runtime_error("gunzip: zlib could not start");
  std::string out;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    const std::size_t before = out.size();
    out.resize(before + kOutStep);
    z.next_out = reinterpret_cast<Bytef*>(out.data() + before);
    z.avail_out = static_cast<uInt>(kOutStep);
    rc = inflate(&z, Z_NO_FLUSH);
    out.resize(before + (kOutStep - z.avail_out));
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&z);
      throw std::runtime_error("gunzip: bad data");
    }
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) {
      inflateEnd(&z);
      throw std::runtime_error("gunzip: truncated");
    }
  }
  inflateEnd(&z);
  return out;
}

}  // namespace octosim::http
