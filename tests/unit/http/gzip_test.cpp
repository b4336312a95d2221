#include "http/gzip.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace octosim::http {
namespace {

std::string sample_text(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s;
  while (s.size() < n) s += std::to_string(std::uniform_real_distribution<double>(-1, 1)(rng)) + ",";
  return s;
}

TEST(GzipEncoderTest, RoundTripsWhateverThePieces) {
  const std::string text = sample_text(3'000'000, 7);
  for (std::size_t piece : {1u, 1000u, 65536u, 3'000'000u}) {
    GzipEncoder enc;
    std::string z;
    std::size_t max_growth = 0;  // compressed bytes handed out by one write
    for (std::size_t i = 0; i < text.size(); i += piece) {
      const std::size_t before = z.size();
      enc.write(std::string_view(text).substr(i, piece), z);
      max_growth = std::max(max_growth, z.size() - before);
    }
    enc.finish(z);
    EXPECT_EQ(gunzip(z), text) << "pieces of " << piece;
    EXPECT_LT(z.size(), text.size() / 2);  // digits and commas compress well
    ASSERT_GE(z.size(), 18u);
    EXPECT_EQ(static_cast<unsigned char>(z[0]), 0x1f);  // gzip magic (RFC 1952)
    EXPECT_EQ(static_cast<unsigned char>(z[1]), 0x8b);
  }
}

TEST(GzipEncoderTest, EmptyBodyIsAValidStream) {
  GzipEncoder enc;
  std::string z;
  enc.finish(z);
  EXPECT_EQ(gunzip(z), "");
}

TEST(GzipEncoderTest, TruncatedStreamIsRefusedByTheDecoder) {
  GzipEncoder enc;
  std::string z;
  enc.write(sample_text(10000, 1), z);
  enc.finish(z);
  EXPECT_THROW(gunzip(std::string_view(z).substr(0, z.size() - 4)), std::runtime_error);
}

TEST(AcceptsGzipTest, ReadsCodingsAndQualities) {
  EXPECT_TRUE(accepts_gzip("gzip"));
  EXPECT_TRUE(accepts_gzip("deflate, gzip;q=0.5"));
  EXPECT_TRUE(accepts_gzip("GZIP"));
  EXPECT_TRUE(accepts_gzip("br, *"));
  EXPECT_TRUE(accepts_gzip("x-gzip"));
  EXPECT_FALSE(accepts_gzip(""));
  EXPECT_FALSE(accepts_gzip("identity"));
  EXPECT_FALSE(accepts_gzip("gzip;q=0"));
  EXPECT_FALSE(accepts_gzip("gzip; q=0.000"));
  EXPECT_FALSE(accepts_gzip("gzipx, deflate"));
  EXPECT_TRUE(accepts_gzip("gzip;q=0.001"));
}

}  // namespace
}  // namespace octosim::http
