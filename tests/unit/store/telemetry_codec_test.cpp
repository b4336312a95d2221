#include "store/telemetry_codec.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "store/database.hpp"
#include "store_test_util.hpp"

namespace octosim::store {
namespace {

std::vector<double> special_values() {
  using L = std::numeric_limits<double>;
  return {0.0,
          -0.0,
          1e308,
          -1e308,
          L::max(),
          L::lowest(),
          L::min(),
          L::denorm_min(),
          -L::denorm_min(),
          4.9e-320,
          L::infinity(),
          -L::infinity(),
          L::epsilon(),
          0.1,
          1.0 / 3.0,
          M_PI,
          std::bit_cast<double>(0x7ff8000000000123ull),
          std::bit_cast<double>(0xfff0000000000001ull)};  // NaNs with payloads
}

TEST(TelemetryCodecTest, RoundTripIsBitExact) {
  const std::vector<double> v = special_values();
  EXPECT_TRUE(testing::bit_equal(decode_doubles(encode_doubles(v)), v));
}

TEST(TelemetryCodecTest, LayoutIsLittleEndianBinary64) {
  const std::vector<double> v = {1.0, -2.0};
  const std::vector<std::byte> b = encode_doubles(v);
  ASSERT_EQ(b.size(), 16u);
  // 1.0 = 0x3ff0000000000000, -2.0 = 0xc000000000000000, least significant byte first.
  const unsigned char want[16] = {0, 0, 0, 0, 0, 0, 0xf0, 0x3f, 0, 0, 0, 0, 0, 0, 0, 0xc0};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(static_cast<unsigned char>(b[i]), want[i]) << i;
}

TEST(TelemetryCodecTest, EmptyAndCorrupt) {
  EXPECT_TRUE(encode_doubles({}).empty());
  EXPECT_TRUE(decode_doubles({}).empty());
  const std::vector<std::byte> seven(7);
  EXPECT_THROW(decode_doubles(seven), StoreError);
}

}  // namespace
}  // namespace octosim::store
