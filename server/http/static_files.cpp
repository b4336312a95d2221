#include "http/static_files.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <system_error>
#include <utility>

#include "http/problem.hpp"
#include "http/text_util.hpp"

namespace octosim::http {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxFileBytes = 64u << 20;

constexpr const char* kPlaceholder = R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>octosim</title></head>
<body><h1>octosim</h1>
<p>The server is running, but no dashboard was found (start it with <code>--web DIR</code>).</p>
<p>API: <a href="/api/health">/api/health</a>, <a href="/api/openapi.json">/api/openapi.json</a>,
<a href="/metrics">/metrics</a>.</p></body></html>
)";

bool is_under(const fs::path& p, const fs::path& root) {
  auto r = root.begin(), pi = p.begin();
  for (; r != root.end(); ++r, ++pi) {
    if (pi == p.end() || *pi != *r) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> mime_type(std::string_view ext) {
  static const std::array<std::pair<std::string_view, const char*>, 17> kTypes = {{
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/x-icon"},
      {".webp", "image/webp"},
      {".woff2", "font/woff2"},
      {".wasm", "application/wasm"},
      {".txt", "text/plain; charset=utf-8"},
  }};
  std::string lower(ext);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c); });
  for (const auto& [e, t] : kTypes)
    if (e == lower) return std::string(t);
  return std::nullopt;
}

StaticFiles::StaticFiles(const fs::path& root) {
  std::error_code ec;
  if (!root.empty() && fs::is_directory(root, ec)) {
    fs::path c = fs::canonical(root, ec);
    if (!ec) root_ = c;
  }
}

std::optional<fs::path> StaticFiles::resolve(std::string_view decoded) const {
  if (root_.empty() || decoded.empty() || decoded.front() != '/') return std::nullopt;
  if (decoded.find('\0') != std::string_view::npos || decoded.find('\\') != std::string_view::npos)
    return std::nullopt;
  // Refuse any ".." segment outright, before the file system is asked anything.
  fs::path rel;
  std::size_t start = 1;
  while (start <= decoded.size()) {
    std::size_t slash = decoded.find('/', start);
    if (slash == std::string_view::npos) slash = decoded.size();
    const std::string_view seg = decoded.substr(start, slash - start);
    if (seg == "..") return std::nullopt;
    if (!seg.empty() && seg != ".") rel /= std::string(seg);
    start = slash + 1;
  }
  std::error_code ec;
  fs::path p = fs::canonical(root_ / rel, ec);
  if (ec || !is_under(p, root_)) return std::nullopt;
  if (fs::is_directory(p, ec)) {
    p = fs::canonical(p / "index.html", ec);
    if (ec || !is_under(p, root_)) return std::nullopt;
  }
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  if (!mime_type(p.extension().string())) return std::nullopt;
  return p;
}

Response StaticFiles::serve(const Request& req) const {
  auto decoded = percent_decode(req.path, false);
  if (!decoded) return problem(400, "the path has a malformed percent-escape", "bad-path");
  if (root_.empty()) {
    if (*decoded == "/" || *decoded == "/index.html") {
      Response r;
      r.content_type = "text/html; charset=utf-8";
      r.body = kPlaceholder;
      return r;
    }
    return problem(404, "no such file", "not-found");
  }
  const auto file = resolve(*decoded);
  if (!file) return problem(404, "no such file", "not-found");
  std::error_code ec;
  const auto size = fs::file_size(*file, ec);
  if (ec || size > kMaxFileBytes) return problem(404, "no such file", "not-found");
  std::ifstream in(*file, std::ios::binary);
  if (!in) return problem(404, "no such file", "not-found");
  Response r;
  r.content_type = *mime_type(file->extension().string());
  r.body.resize(size);
  in.read(r.body.data(), static_cast<std::streamsize>(size));
  r.body.resize(static_cast<std::size_t>(in.gcount()));
  r.set_header("Cache-Control", "no-cache");
  return r;
}

}  // namespace octosim::http
