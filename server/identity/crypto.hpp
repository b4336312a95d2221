#pragma once
/// The cryptography the students' identities need, from Debian's OpenSSL (libcrypto):
/// HMAC-SHA-256, a constant-time comparison, random bytes. Nothing here knows HTTP or SQLite.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace octosim::identity {

using Sha256Digest = std::array<unsigned char, 32>;

/// HMAC-SHA-256 (RFC 2104, FIPS 180-4) of `data` under `key` (any length; bytes).
Sha256Digest hmac_sha256(std::string_view key, std::string_view data);

/// Whether a and b hold the same bytes, in a time that depends on their length only.
bool constant_time_equal(std::string_view a, std::string_view b);

/// `n` bytes from OpenSSL's CSPRNG (RAND_bytes). Throws std::runtime_error when it fails.
std::string random_bytes(std::size_t n);

/// Lower-case hexadecimal of bytes.
std::string to_hex(std::string_view bytes);

}  // namespace octosim::identity
