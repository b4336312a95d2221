#pragma once
/// A student's identity in a lab class, as a signed token the browser keeps in a cookie:
///
///   base64url(payload) "." base64url(HMAC-SHA-256(key, payload))
///
/// payload = the compact JSON {"v":1,"id":"<32 hex digits>","name":"Ada","iat":<unix s>}. The id
/// is 128 random bits (RAND_bytes), the name the one the student gave, iat the issue time. The
/// key is the server's (32 random bytes kept in its database), so only the server can make a
/// token that verifies, and a restart on the same database keeps every token valid. The payload
/// is parsed only once its signature checks. Nothing here knows HTTP.

#include <optional>
#include <string>
#include <string_view>

namespace octosim::identity {

struct StudentIdentity {
  std::string id;        // 32 lower-case hex digits
  std::string name;      // as normalize_student_name returned it
  double issued_at = 0;  // unix seconds
};

/// A new random student id: 16 bytes from RAND_bytes as 32 hex digits.
std::string new_student_id();
/// Whether `id` has the form new_student_id() gives.
bool is_student_id(std::string_view id);

/// The name trimmed of surrounding white space, when it is 1 to 40 characters (Unicode code
/// points) of valid UTF-8 with no control characters; nullopt otherwise with `why` set.
std::optional<std::string> normalize_student_name(std::string_view name, std::string* why = nullptr);

/// The signed token of `who` under `key`.
std::string sign_student(const StudentIdentity& who, std::string_view key);
/// The identity a token holds, when it was signed under `key`, is well formed and was issued
/// at most `max_age_s` seconds before `now` (and not more than a minute after it); else nullopt.
std::optional<StudentIdentity> verify_student(std::string_view token, std::string_view key, double now,
                                              double max_age_s);

}  // namespace octosim::identity
