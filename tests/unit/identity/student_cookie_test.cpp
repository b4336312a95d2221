// The students' signed identity tokens: what verifies and what does not.
#include "identity/student_cookie.hpp"

#include <gtest/gtest.h>

#include <string>

#include "identity/base64url.hpp"
#include "identity/crypto.hpp"

namespace octosim::identity {
namespace {

constexpr double kNow = 1'766'600'000.0;
constexpr double kDay = 86400.0;

class StudentCookieTest : public ::testing::Test {
 protected:
  std::string key_ = random_bytes(32);
  StudentIdentity ada_{new_student_id(), "Ada Lovelace", kNow};
};

TEST_F(StudentCookieTest, ASignedTokenVerifiesUnderItsKey) {
  const std::string token = sign_student(ada_, key_);
  const auto who = verify_student(token, key_, kNow + 3600, kDay);
  ASSERT_TRUE(who.has_value());
  EXPECT_EQ(who->id, ada_.id);
  EXPECT_EQ(who->name, "Ada Lovelace");
  EXPECT_EQ(who->issued_at, kNow);
  // Only cookie-safe characters: base64url and one dot.
  EXPECT_EQ(token.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_."),
            std::string::npos);
  EXPECT_EQ(token.find('.'), token.rfind('.'));
}

TEST_F(StudentCookieTest, ANameOutsideAsciiSurvives) {
  ada_.name = "Zoë 李 🚁";
  const auto who = verify_student(sign_student(ada_, key_), key_, kNow, kDay);
  ASSERT_TRUE(who.has_value());
  EXPECT_EQ(who->name, "Zoë 李 🚁");
}

TEST_F(StudentCookieTest, EveryChangedByteIsRefused) {
  const std::string token = sign_student(ada_, key_);
  ASSERT_TRUE(verify_student(token, key_, kNow, kDay));
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.";
  for (std::size_t i = 0; i < token.size(); ++i) {
    // Two replacements per position: the next character of the alphabet and a far one.
    for (std::size_t step : {1u, 31u}) {
      std::string changed = token;
      changed[i] = alphabet[(alphabet.find(token[i]) + step) % alphabet.size()];
      EXPECT_FALSE(verify_student(changed, key_, kNow, kDay)) << "position " << i << ": " << changed;
    }
  }
  // A byte removed or added anywhere.
  for (std::size_t i = 0; i < token.size(); ++i) {
    std::string shorter = token;
    shorter.erase(i, 1);
    EXPECT_FALSE(verify_student(shorter, key_, kNow, kDay)) << "without position " << i;
    std::string longer = token;
    longer.insert(i, 1, 'A');
    EXPECT_FALSE(verify_student(longer, key_, kNow, kDay)) << "A inserted at " << i;
  }
}

TEST_F(StudentCookieTest, ATokenOfAnotherKeyIsRefused) {
  const std::string other_key = random_bytes(32);
  EXPECT_FALSE(verify_student(sign_student(ada_, other_key), key_, kNow, kDay));
  EXPECT_FALSE(verify_student(sign_student(ada_, key_), other_key, kNow, kDay));
  EXPECT_FALSE(verify_student(sign_student(ada_, key_), "", kNow, kDay));
}

TEST_F(StudentCookieTest, AForgedPayloadWithAnotherTokensMacIsRefused) {
  // Bob's payload under Ada's signature: the MAC covers the payload, so it does not verify.
  const std::string ada = sign_student(ada_, key_);
  StudentIdentity bob{new_student_id(), "Bob", kNow};
  const std::string bob_token = sign_student(bob, key_);
  const std::string spliced = bob_token.substr(0, bob_token.find('.')) + ada.substr(ada.find('.'));
  EXPECT_FALSE(verify_student(spliced, key_, kNow, kDay));
}

TEST_F(StudentCookieTest, MalformedTokensAreRefused) {
  const std::string mac = base64url_encode(std::string(32, 'x'));
  for (const std::string& t :
       {std::string(), std::string("."), std::string("abc"), std::string("abc."), "." + mac,
        "e30." + mac,  // {} with a wrong MAC
        std::string(2000, 'A') + "." + mac, std::string("Zg==.") + mac, std::string("!!!.") + mac}) {
    EXPECT_FALSE(verify_student(t, key_, kNow, kDay)) << t;
  }
  // Signed by the key but not a payload of ours: the signature alone does not make it valid.
  for (const std::string& payload :
       {std::string("{}"), std::string("[1]"), std::string("not json"),
        std::string(R"({"v":1,"id":"xyz","name":"Ada","iat":1})"),
        std::string(R"({"v":2,"id":"0123456789abcdef0123456789abcdef","name":"A","iat":1})"),
        std::string(R"({"v":1,"id":"0123456789abcdef0123456789abcdef","name":"","iat":1})")}) {
    const Sha256Digest d = hmac_sha256(key_, payload);
    const std::string t =
        base64url_encode(payload) + "." +
        base64url_encode(std::string_view(reinterpret_cast<const char*>(d.data()), d.size()));
    EXPECT_FALSE(verify_student(t, key_, 1.0, kDay)) << payload;
  }
}

TEST_F(StudentCookieTest, AnOldTokenOrOneFromTheFutureIsRefused) {
  const std::string token = sign_student(ada_, key_);
  EXPECT_TRUE(verify_student(token, key_, kNow + 7 * kDay - 1, 7 * kDay));
  EXPECT_FALSE(verify_student(token, key_, kNow + 7 * kDay + 1, 7 * kDay));
  EXPECT_TRUE(verify_student(token, key_, kNow - 30, kDay));  // a little clock skew
  EXPECT_FALSE(verify_student(token, key_, kNow - 3600, kDay));
}

TEST(StudentId, IsRandom128BitsInHex) {
  const std::string a = new_student_id(), b = new_student_id();
  EXPECT_TRUE(is_student_id(a));
  EXPECT_NE(a, b);
  EXPECT_FALSE(is_student_id("0123456789ABCDEF0123456789abcdef"));
  EXPECT_FALSE(is_student_id("0123456789abcdef"));
  EXPECT_FALSE(is_student_id("me"));
}

TEST(StudentName, IsTrimmedAndHeldToFortyPrintableCharacters) {
  EXPECT_EQ(normalize_student_name("  Ada \t"), "Ada");
  EXPECT_EQ(normalize_student_name(std::string(40, 'x')), std::string(40, 'x'));
  // 40 characters of two bytes each: counted as characters, not bytes.
  std::string zoes;
  for (int i = 0; i < 40; ++i) zoes += "ë";
  EXPECT_EQ(normalize_student_name(zoes), zoes);
  std::string why;
  EXPECT_FALSE(normalize_student_name(std::string(41, 'x'), &why));
  EXPECT_NE(why.find("40"), std::string::npos) << why;
  EXPECT_FALSE(normalize_student_name("   ", &why));
  EXPECT_NE(why.find("empty"), std::string::npos) << why;
  EXPECT_FALSE(normalize_student_name("", &why));
  EXPECT_FALSE(normalize_student_name("Ada\nBob", &why));
  EXPECT_NE(why.find("control"), std::string::npos) << why;
  EXPECT_FALSE(normalize_student_name(std::string("A\0b", 3), &why));
  EXPECT_FALSE(normalize_student_name("A\x7f", &why));
  EXPECT_FALSE(normalize_student_name("\xc3", &why));  // cut UTF-8
  EXPECT_NE(why.find("UTF-8"), std::string::npos) << why;
  EXPECT_FALSE(normalize_student_name("\xc0\xaf", &why));      // overlong
  EXPECT_FALSE(normalize_student_name("\xed\xa0\x80", &why));  // a surrogate
}

}  // namespace
}  // namespace octosim::identity
