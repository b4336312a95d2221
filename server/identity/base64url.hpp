#pragma once
/// Base64url (RFC 4648 §5) without padding, as cookies and URLs carry it. The decoder is strict:
/// it takes only the text the encoder would write for some bytes (no padding, no whitespace, the
/// last character's unused bits zero), so each byte string has exactly one text and a changed
/// character never decodes to the same bytes.

#include <optional>
#include <string>
#include <string_view>

namespace octosim::identity {

std::string base64url_encode(std::string_view bytes);
/// nullopt for any text base64url_encode would not have written.
std::optional<std::string> base64url_decode(std::string_view text);

}  // namespace octosim::identity
