// HMAC-SHA-256 against RFC 4231's test vectors (cases 1 to 7), the constant-time comparison,
// random bytes.
#include "identity/crypto.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace octosim::identity {
namespace {

std::string bytes(std::size_t n, unsigned char b) {
  return std::string(n, static_cast<char>(b));
}

std::string hex_mac(std::string_view key, std::string_view data) {
  const Sha256Digest d = hmac_sha256(key, data);
  return to_hex(std::string_view(reinterpret_cast<const char*>(d.data()), d.size()));
}

struct Vector {
  const char* name;
  std::string key, data, mac_hex;  // mac_hex: the RFC's, 64 hex digits or fewer (truncated)
};

TEST(Hmac, Rfc4231TestVectors) {
  std::string key4;
  for (int i = 1; i <= 25; ++i) key4 += static_cast<char>(i);
  const Vector vectors[] = {
      {"case 1", bytes(20, 0x0b), "Hi There",
       "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7"},
      {"case 2", "Jefe", "what do ya want for nothing?",
       "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843"},
      {"case 3", bytes(20, 0xaa), bytes(50, 0xdd),
       "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe"},
      {"case 4", key4, bytes(50, 0xcd), "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b"},
      // Case 5 gives only the first 128 bits of the MAC.
      {"case 5", bytes(20, 0x0c), "Test With Truncation", "a3b6167473100ee06e0c796c2955552b"},
      {"case 6", bytes(131, 0xaa), "Test Using Larger Than Block-Size Key - Hash Key First",
       "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54"},
      {"case 7", bytes(131, 0xaa),
       "This is a test using a larger than block-size key and a larger than block-size data. The key needs "
       "to be hashed before being used by the HMAC algorithm.",
       "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2"},
  };
  for (const Vector& v : vectors) {
    const std::string mac = hex_mac(v.key, v.data);
    EXPECT_EQ(mac.substr(0, v.mac_hex.size()), v.mac_hex) << v.name;
    EXPECT_EQ(mac.size(), 64u) << v.name;
  }
}

TEST(Hmac, AnotherKeyOrMessageGivesAnotherMac) {
  EXPECT_NE(hex_mac("key", "message"), hex_mac("kez", "message"));
  EXPECT_NE(hex_mac("key", "message"), hex_mac("key", "messagf"));
  EXPECT_EQ(hex_mac("key", "message"), hex_mac("key", "message"));
}

TEST(ConstantTimeEqual, ComparesBytesAndLengths) {
  EXPECT_TRUE(constant_time_equal("", ""));
  EXPECT_TRUE(constant_time_equal(std::string("a\0b", 3), std::string("a\0b", 3)));
  EXPECT_FALSE(constant_time_equal(std::string("a\0b", 3), std::string("a\0c", 3)));
  EXPECT_FALSE(constant_time_equal("abc", "abcd"));
  EXPECT_FALSE(constant_time_equal("abc", "xbc"));
}

TEST(RandomBytes, AreOfTheLengthAskedAndDiffer) {
  EXPECT_EQ(random_bytes(32).size(), 32u);
  EXPECT_TRUE(random_bytes(0).empty());
  std::set<std::string> seen;
  for (int i = 0; i < 100; ++i) seen.insert(random_bytes(16));
  EXPECT_EQ(seen.size(), 100u);
}

}  // namespace
}  // namespace octosim::identity
