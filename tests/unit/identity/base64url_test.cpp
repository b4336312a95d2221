// Base64url without padding: RFC 4648's examples, round trips, and a strict decoder.
#include "identity/base64url.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace octosim::identity {
namespace {

TEST(Base64url, Rfc4648Examples) {
  // RFC 4648 §10, without the padding.
  EXPECT_EQ(base64url_encode(""), "");
  EXPECT_EQ(base64url_encode("f"), "Zg");
  EXPECT_EQ(base64url_encode("fo"), "Zm8");
  EXPECT_EQ(base64url_encode("foo"), "Zm9v");
  EXPECT_EQ(base64url_encode("foob"), "Zm9vYg");
  EXPECT_EQ(base64url_encode("fooba"), "Zm9vYmE");
  EXPECT_EQ(base64url_encode("foobar"), "Zm9vYmFy");
  // The URL alphabet: 62 and 63 are - and _, not + and /.
  EXPECT_EQ(base64url_encode("\xfb\xff\xbf"), "-_-_");
}

TEST(Base64url, RoundTripsEveryLengthAndByte) {
  std::mt19937 rng(42);
  for (std::size_t n = 0; n < 200; ++n) {
    std::string s(n, '\0');
    for (auto& c : s) c = static_cast<char>(rng() & 0xff);
    const std::string text = base64url_encode(s);
    EXPECT_EQ(text.find_first_of("+/="), std::string::npos);
    const auto back = base64url_decode(text);
    ASSERT_TRUE(back.has_value()) << n;
    EXPECT_EQ(*back, s) << n;
  }
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  EXPECT_EQ(base64url_decode(base64url_encode(all)), all);
}

TEST(Base64url, RefusesTextTheEncoderWouldNotWrite) {
  EXPECT_FALSE(base64url_decode("Zg=="));   // padding
  EXPECT_FALSE(base64url_decode("Zm9v+"));  // the other alphabet
  EXPECT_FALSE(base64url_decode("Zm9/"));
  EXPECT_FALSE(base64url_decode("Zm 9v"));  // white space
  EXPECT_FALSE(base64url_decode("Z"));      // a length no bytes encode to
  EXPECT_FALSE(base64url_decode("Zh"));     // "f" is Zg: the unused bits of h are set
  EXPECT_FALSE(base64url_decode("Zm9"));    // "fo" is Zm8
  EXPECT_EQ(base64url_decode("Zg"), "f");
}

}  // namespace
}  // namespace octosim::identity
