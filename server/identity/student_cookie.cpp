#include "identity/student_cookie.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "identity/base64url.hpp"
#include "identity/crypto.hpp"

namespace octosim::identity {

namespace {

constexpr std::size_t kMaxNameChars = 40;
constexpr std::size_t kMaxTokenBytes = 1024;  // a 40-character name signs to under 400
constexpr double kClockSkewS = 60.0;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// The next code point of valid UTF-8 at s[i] (advancing i), or -1.
long next_code_point(std::string_view s, std::size_t& i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  int extra = 0;
  long cp = 0;
  if (c < 0x80) {
    ++i;
    return c;
  }
  if (c >= 0xc2 && c <= 0xdf) {
    extra = 1;
    cp = c & 0x1f;
  } else if (c >= 0xe0 && c <= 0xef) {
    extra = 2;
    cp = c & 0x0f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    extra = 3;
    cp = c & 0x07;
  } else {
    return -1;
  }
  if (i + static_cast<std::size_t>(extra) >= s.size()) return -1;
  for (int k = 1; k <= extra; ++k) {
    const unsigned char d = b(i + static_cast<std::size_t>(k));
    if ((d & 0xc0) != 0x80) return -1;
    cp = cp << 6 | (d & 0x3f);
  }
  // Overlong forms, surrogates and past U+10FFFF are not UTF-8.
  if ((extra == 2 && cp < 0x800) || (extra == 3 && (cp < 0x10000 || cp > 0x10ffff)) ||
      (cp >= 0xd800 && cp <= 0xdfff))
    return -1;
  i += static_cast<std::size_t>(extra) + 1;
  return cp;
}

}  // namespace

std::string new_student_id() {
  return to_hex(random_bytes(16));
}

bool is_student_id(std::string_view id) {
  if (id.size() != 32) return false;
  for (char c : id)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

std::optional<std::string> normalize_student_name(std::string_view name, std::string* why) {
  auto fail = [&](const char* reason) -> std::optional<std::string> {
    if (why) *why = reason;
    return std::nullopt;
  };
  while (!name.empty() && is_space(name.front())) name.remove_prefix(1);
  while (!name.empty() && is_space(name.back())) name.remove_suffix(1);
  if (name.empty()) return fail("must not be empty (1 to 40 characters)");
  std::size_t chars = 0;
  for (std::size_t i = 0; i < name.size();) {
    const long cp = next_code_point(name, i);
    if (cp < 0) return fail("must be valid UTF-8");
    if (cp < 0x20 || (cp >= 0x7f && cp <= 0x9f) || cp == 0x2028 || cp == 0x2029)
      return fail("must not hold control characters");
    ++chars;
  }
  if (chars > kMaxNameChars) return fail("must be at most 40 characters");
  return std::string(name);
}

std::string sign_student(const StudentIdentity& who, std::string_view key) {
  const nlohmann::json payload = {
      {"v", 1}, {"id", who.id}, {"name", who.name}, {"iat", std::floor(who.issued_at)}};
  const std::string text = payload.dump();
  const Sha256Digest mac = hmac_sha256(key, text);
  return base64url_encode(text) + "." +
         base64url_encode(std::string_view(reinterpret_cast<const char*>(mac.data()), mac.size()));
}

std::optional<StudentIdentity> verify_student(std::string_view token, std::string_view key, double now,
                                              double max_age_s) {
  if (token.size() > kMaxTokenBytes || key.empty()) return std::nullopt;
  const auto dot = token.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const auto payload = base64url_decode(token.substr(0, dot));
  const auto mac = base64url_decode(token.substr(dot + 1));
  if (!payload || !mac || mac->size() != 32) return std::nullopt;
  const Sha256Digest expected = hmac_sha256(key, *payload);
  if (!constant_time_equal(*mac, std::string_view(reinterpret_cast<const char*>(expected.data()), 32)))
    return std::nullopt;
  // Signed by us: well formed unless the format changed. Still checked, field by field.
  const auto doc = nlohmann::json::parse(*payload, nullptr, false);
  if (!doc.is_object() || doc.value("v", 0) != 1) return std::nullopt;
  const auto id = doc.find("id"), name = doc.find("name"), iat = doc.find("iat");
  if (id == doc.end() || !id->is_string() || name == doc.end() || !name->is_string() || iat == doc.end() ||
      !iat->is_number())
    return std::nullopt;
  StudentIdentity who{id->get<std::string>(), name->get<std::string>(), iat->get<double>()};
  if (!is_student_id(who.id) || !normalize_student_name(who.name)) return std::nullopt;
  if (!(who.issued_at <= now + kClockSkewS && now - who.issued_at <= max_age_s)) return std::nullopt;
  return who;
}

}  // namespace octosim::identity
