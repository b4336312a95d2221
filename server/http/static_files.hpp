#pragma once
/// The dashboard's static files (GET and HEAD only). A request path is percent-decoded, then
/// resolved against the canonical root and canonicalised (symlinks followed); the result must
/// stay under the root, be a regular file and have an extension of the MIME allow list.
/// "/" and directories serve their index.html. Without a web root, "/" is a placeholder page.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "http/http_types.hpp"

namespace octosim::http {

/// The Content-Type for a file extension (".js" → "text/javascript; charset=utf-8"), or
/// nullopt when the extension is not served.
std::optional<std::string> mime_type(std::string_view extension);

class StaticFiles {
 public:
  /// `root` may be missing: then only the placeholder page is served.
  explicit StaticFiles(const std::filesystem::path& root);

  bool has_root() const { return !root_.empty(); }
  const std::filesystem::path& root() const { return root_; }

  /// The file for a decoded request path, or nullopt (not found, outside the root, not allowed).
  std::optional<std::filesystem::path> resolve(std::string_view decoded_path) const;

  /// The response for GET/HEAD `req` (body omitted for HEAD by the caller).
  Response serve(const Request& req) const;

 private:
  std::filesystem::path root_;  // canonical, empty when missing
};

}  // namespace octosim::http
